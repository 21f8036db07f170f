/* project: maps demo time to a scene and its local time. The project file's parser is
 * editor/text/project_ini.c (the release has its scenes frozen, engine/frozen.h). */
#include <stdlib.h>
#include <string.h>
#include "project.h"

int project_scene_at(const project *p, float t, float *local_t)
{
    if (p->count == 0)
        return -1;
    int i = 0;
    if (t > 0.0f) /* NaN and negative times go to the start */
        while (i + 1 < p->count && t >= p->scenes[i + 1].start)
            i++;
    float local = t > 0.0f ? t - p->scenes[i].start : 0.0f;
    if (local > p->scenes[i].length)
        local = p->scenes[i].length;
    if (local_t)
        *local_t = local;
    return i;
}

void project_free(project *p)
{
    free(p->scenes);
    memset(p, 0, sizeof *p);
}
