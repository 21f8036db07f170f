/* scene_shader: what a scene with no C is: shaders/CODE.frag drawn over the whole picture,
 * with its .ini parameters as uniforms, the standard ones (u_time, u_resolution, ...), and
 * Shadertoy's, so that a fragment written there (mainImage) runs unchanged. */
#include "project.h"
#include "scene.h"

typedef struct shader_scene {
    program *p;
} shader_scene;

static int shader_init(scene_ctx *c)
{
    shader_scene *s = c->state;
    char frag[PROJECT_SCENE_NAME_MAX + 8];
    int n = 0;
    for (const char *q = c->code; *q && n < PROJECT_SCENE_NAME_MAX; q++)
        frag[n++] = *q;
    for (const char *q = ".frag"; *q; q++)
        frag[n++] = *q;
    frag[n] = 0;
    s->p = scene_program_flags(c, "fullscreen.vert", NULL, frag, PROGRAM_SHADERTOY);
    return s->p ? 0 : -1;
}

static void shader_draw(scene_ctx *c, float t)
{
    shader_scene *s = c->state;
    gl.Disable(GL_DEPTH_TEST);
    scene_use(c, s->p);
    /* Shadertoy's inputs, as pure functions of t: frames at 60 per second, no mouse */
    scene_u1f(c, HL_NAME(iTime), t);
    scene_u1f(c, HL_NAME(iTimeDelta), 1.0f / 60.0f);
    scene_u1i(c, HL_NAME(iFrame), (int)(t * 60.0f));
    scene_u3f(c, HL_NAME(iResolution), v3((float)c->width, (float)c->height, 1.0f));
    scene_u4f(c, HL_NAME(iMouse), (vec4){ 0, 0, 0, 0 });
    scene_fullscreen(c);
}

const scene_def scene_shader = {
    .name = "shader",
    .state_size = sizeof(shader_scene),
    .init = shader_init,
    .draw = shader_draw,
};
