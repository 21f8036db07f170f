/* demo: opens a project, dispatches frame(t) to the scene playing at t and fades
 * between scenes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "diag.h"
#include "demo.h"

struct demo {
    project proj;
    scene_ctx *scenes;
    int count;
    int width, height;
    char root[256];
    hl_read_fn read;
    void *read_user;
    GLuint empty_vao;
    program fade;
};

static char *read_text(demo *dm, const char *path, size_t *len)
{
    char *text = dm->read(dm->read_user, path, len);
    if (!text)
        diag_error(path, 0, "cannot read file");
    return text;
}

static void join(char *out, size_t n, const char *root, const char *rel)
{
    /* paths are bounded by the 256-byte fields they land in; a longer one is cut */
    int k = snprintf(out, n, "%s%s", root, root[0] ? "/" : "");
    if (k >= 0 && (size_t)k < n)
        snprintf(out + k, n - (size_t)k, "%s", rel);
}

static int open_scene(demo *dm, scene_ctx *c, const project_scene *ps)
{
    c->def = scene_find(ps->name);
    c->name = c->def ? c->def->name : ps->name;
    c->start = ps->start;
    c->length = ps->length;
    c->width = dm->width;
    c->height = dm->height;
    c->root = dm->root;
    c->read = dm->read;
    c->read_user = dm->read_user;
    c->empty_vao = dm->empty_vao;
    char rel[128];
    snprintf(rel, sizeof rel, "scenes/%s.ini", ps->name);
    join(c->ini_path, sizeof c->ini_path, dm->root, rel);
    if (!c->def) {
        char project_path[256];
        join(project_path, sizeof project_path, dm->root, "project.ini");
        diag_error(project_path, ps->line, "no scene named '%s' is compiled into this build", ps->name);
        return -1;
    }
    size_t len;
    char *text = read_text(dm, c->ini_path, &len);
    if (!text)
        return -1;
    int errors = params_parse_ini(&c->params, c->ini_path, text, len);
    free(text);
    if (errors)
        return -1;
    c->state = calloc(1, c->def->state_size ? c->def->state_size : 1);
    if (!c->state)
        return -1;
    return c->def->init ? c->def->init(c) : 0;
}

static void close_scene(scene_ctx *c)
{
    if (c->def && c->def->release && c->state)
        c->def->release(c);
    for (int i = 0; i < c->nprogs; i++)
        program_free(&c->progs[i]);
    params_free(&c->params);
    free(c->state);
    memset(c, 0, sizeof *c);
}

demo *demo_open(const demo_desc *d)
{
    demo *dm = calloc(1, sizeof *dm);
    if (!dm)
        return NULL;
    snprintf(dm->root, sizeof dm->root, "%s", d->root && strcmp(d->root, ".") ? d->root : "");
    dm->read = d->read;
    dm->read_user = d->read_user;
    dm->width = d->width > 0 ? d->width : 640;
    dm->height = d->height > 0 ? d->height : 360;

    char path[256];
    join(path, sizeof path, dm->root, "project.ini");
    size_t len;
    char *text = read_text(dm, path, &len);
    if (!text)
        goto fail;
    int errors = project_parse(&dm->proj, path, text, len);
    free(text);
    if (errors)
        goto fail;

    gl.GenVertexArrays(1, &dm->empty_vao);
    join(dm->fade.path[STAGE_VERTEX], sizeof dm->fade.path[0], dm->root, "shaders/fullscreen.vert");
    join(dm->fade.path[STAGE_FRAGMENT], sizeof dm->fade.path[0], dm->root, "shaders/fade.frag");
    int failed = program_build(&dm->fade, dm->read, dm->read_user) != 0;

    dm->scenes = calloc((size_t)dm->proj.count, sizeof *dm->scenes);
    if (!dm->scenes)
        goto fail;
    dm->count = dm->proj.count;
    /* open every scene even after a failure, so one run reports every problem */
    for (int i = 0; i < dm->count; i++)
        failed |= open_scene(dm, &dm->scenes[i], &dm->proj.scenes[i]) != 0;
    if (failed)
        goto fail;
    return dm;
fail:
    demo_close(dm);
    return NULL;
}

void demo_resize(demo *dm, int width, int height)
{
    dm->width = width;
    dm->height = height;
    for (int i = 0; i < dm->count; i++) {
        dm->scenes[i].width = width;
        dm->scenes[i].height = height;
    }
}

/* black at scene boundaries: fade out over the last `fade` seconds, in over the first */
static float fade_amount(const demo *dm, const scene_ctx *c, float local)
{
    float f = dm->proj.fade;
    if (f <= 0.0f)
        return 0.0f;
    float in = m_clamp(1.0f - local / f, 0.0f, 1.0f);
    float out = m_clamp(1.0f - (c->length - local) / f, 0.0f, 1.0f);
    float a = m_max(in, out);
    return a * a * (3.0f - 2.0f * a);
}

void demo_frame(demo *dm, float t)
{
    if (dm->count == 0)
        return;
    float local;
    int i = project_scene_at(&dm->proj, t, &local);
    scene_ctx *c = &dm->scenes[i];
    c->t = local;
    c->cur = NULL;
    c->clip = (vec4){ 0, 0, 0, 0 };

    /* a known GL state at the start of every frame: no state leaks between frames or scenes */
    gl.Viewport(0, 0, dm->width, dm->height);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_STENCIL_TEST);
    gl.Disable(GL_CLIP_DISTANCE0);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.DepthMask(GL_TRUE);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.StencilMask(0xFF);
    gl.Enable(GL_CULL_FACE);
    gl.CullFace(GL_BACK);
    gl.FrontFace(GL_CCW);
    gl.Enable(GL_PROGRAM_POINT_SIZE);
    gl.ClearColor(0, 0, 0, 1);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

    if (c->def->draw)
        c->def->draw(c, local);

    float fade = fade_amount(dm, c, local);
    if (fade > 0.0f && dm->fade.id) {
        gl.Disable(GL_DEPTH_TEST);
        gl.Disable(GL_STENCIL_TEST);
        gl.Disable(GL_CLIP_DISTANCE0);
        gl.Enable(GL_BLEND);
        gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        gl.UseProgram(dm->fade.id);
        if (dm->fade.loc[U_FADE] >= 0)
            gl.Uniform1f(dm->fade.loc[U_FADE], fade);
        gl.BindVertexArray(dm->empty_vao);
        gl.DrawArrays(GL_TRIANGLES, 0, 3);
        gl.Disable(GL_BLEND);
    }
    gl.BindVertexArray(0);
    gl.UseProgram(0);
}

const project *demo_project(const demo *dm) { return &dm->proj; }
scene_ctx *demo_scene(demo *dm, int i) { return i >= 0 && i < dm->count ? &dm->scenes[i] : NULL; }
int demo_scene_count(const demo *dm) { return dm->count; }
float demo_length(const demo *dm) { return dm->proj.length; }

void demo_close(demo *dm)
{
    if (!dm)
        return;
    for (int i = 0; i < dm->count; i++)
        close_scene(&dm->scenes[i]);
    free(dm->scenes);
    program_free(&dm->fade);
    if (dm->empty_vao)
        gl.DeleteVertexArrays(1, &dm->empty_vao);
    project_free(&dm->proj);
    free(dm);
}
