/* registry: the scenes compiled into this build, found by the names the project
 * file uses. A new scene adds its scene_def here. */
#include <string.h>
#include "scene.h"

extern const scene_def scene_intro, scene_displace, scene_physics, scene_spline;

static const scene_def *const all[] = { &scene_intro, &scene_displace, &scene_physics, &scene_spline };

int scene_count(void) { return (int)(sizeof all / sizeof all[0]); }
const scene_def *scene_at(int i) { return i >= 0 && i < scene_count() ? all[i] : NULL; }

const scene_def *scene_find(const char *name)
{
    for (int i = 0; i < scene_count(); i++)
        if (!strcmp(all[i]->name, name))
            return all[i];
    return NULL;
}
