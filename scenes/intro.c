/* intro: placeholder while the scene is written. */
#include "scene.h"

typedef struct intro_state { gpu_mesh ball; program *lit; } intro_state;

static int init(scene_ctx *c)
{
    intro_state *s = c->state;
    mesh_data m = mesh_sphere(&(mesh_desc){ .slices = 48, .stacks = 24 });
    s->ball = mesh_upload(&m);
    mesh_free(&m);
    s->lit = scene_program(c, "lit.vert", NULL, "lit.frag");
    return s->lit ? 0 : -1;
}

static void draw(scene_ctx *c, float t)
{
    intro_state *s = c->state;
    gl.ClearColor(0.05f, 0.06f, 0.1f, 1);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    scene_camera(c, v3(m_sin(t * 0.3f) * 4, 1.5f, m_cos(t * 0.3f) * 4), v3(0, 0, 0), v3(0, 1, 0), 50, 0.1f, 100);
    scene_use(c, s->lit);
    scene_u3f(c, "u_color", v3(0.8f, 0.3f, 0.2f));
    scene_u3f(c, "u_spec", v3(1, 1, 1));
    scene_u1f(c, "u_shininess", 40);
    mesh_draw(&s->ball);
}

static void release(scene_ctx *c)
{
    intro_state *s = c->state;
    mesh_release(&s->ball);
}

const scene_def scene_intro = { "intro", sizeof(intro_state), init, draw, release };
