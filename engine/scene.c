/* scene: the services scene code is written against. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "diag.h"
#include "scene.h"

#ifndef HL_PLAYER
void scene_shader_path(const scene_ctx *c, const char *name, char *out, size_t n)
{
    const char *root = c->root ? c->root : "";
    snprintf(out, n, "%s%sshaders/%s", root, root[0] ? "/" : "", name);
    if (!c->engine_shaders || !c->engine_shaders[0] || !c->read)
        return;
    size_t len;
    char *text = c->read(c->read_user, out, &len);
    if (text) {
        free(text);
        return;
    }
    char own[256];
    snprintf(own, sizeof own, "%s/%s", c->engine_shaders, name); /* one of hotloop's own */
    if ((text = c->read(c->read_user, own, &len))) {
        free(text);
        snprintf(out, n, "%s", own);
    } /* else the project's path: the message names the file the user is missing */
}
#endif

program *scene_program(scene_ctx *c, const char *vs, const char *gs, const char *fs)
{
    return scene_program_flags(c, vs, gs, fs, 0);
}

program *scene_program_flags(scene_ctx *c, const char *vs, const char *gs, const char *fs, unsigned flags)
{
    if (c->nprogs >= SCENE_MAX_PROGRAMS) {
        diag_error(c->name, 0, "too many programs in one scene (max %d)", SCENE_MAX_PROGRAMS);
        return NULL;
    }
    program *p = &c->progs[c->nprogs];
    memset(p, 0, sizeof *p);
    p->flags = flags;
    const char *names[STAGE_COUNT] = { vs, gs, fs };
    for (int s = 0; s < STAGE_COUNT; s++)
        if (names[s])
#ifdef HL_PLAYER /* the frozen shaders go by the name alone */
            memcpy(p->path[s], names[s], strlen(names[s]) + 1);
#else
            scene_shader_path(c, names[s], p->path[s], sizeof p->path[s]);
    /* new code of the scene: the old code's program of the same files is this one, already
     * built (its sources are watched as they were) */
    for (int i = 0; i < c->nreuse; i++) {
        program *o = &c->reuse[i];
        if (!o->id || o->flags != flags || memcmp(o->path, p->path, sizeof p->path))
            continue;
        *p = *o;
        memset(o, 0, sizeof *o);
        program_bind_params(p, &c->params);
        c->nprogs++;
        return p;
    }
#endif
    if (program_build(p, c->read, c->read_user)) {
        program_free(p);
        return NULL;
    }
    program_bind_params(p, &c->params);
    c->nprogs++;
    return p;
}

static void set_mat4(GLint loc, const mat4 *m)
{
    if (loc >= 0)
        gl.UniformMatrix4fv(loc, 1, GL_FALSE, m->m);
}

void scene_use(scene_ctx *c, const program *p)
{
    c->cur = p;
    gl.UseProgram(p->id);
    set_mat4(p->loc[U_PROJ], &c->proj);
    set_mat4(p->loc[U_VIEW], &c->view);
    if (p->loc[U_EYE] >= 0)
        gl.Uniform3f(p->loc[U_EYE], c->eye.x, c->eye.y, c->eye.z);
    if (p->loc[U_TIME] >= 0)
        gl.Uniform1f(p->loc[U_TIME], c->t);
    if (p->loc[U_GTIME] >= 0)
        gl.Uniform1f(p->loc[U_GTIME], c->start + c->t);
    if (p->loc[U_RES] >= 0)
        gl.Uniform2f(p->loc[U_RES], (float)c->width, (float)c->height);
    if (p->loc[U_CLIP] >= 0)
        gl.Uniform4f(p->loc[U_CLIP], c->clip.x, c->clip.y, c->clip.z, c->clip.w);
    scene_model(c, m4_identity());
    program_set_params(p, &c->params, c->t);
}

void scene_model(scene_ctx *c, mat4 model)
{
    const program *p = c->cur;
    if (!p)
        return;
    set_mat4(p->loc[U_MODEL], &model);
    if (p->loc[U_NORMAL] >= 0) {
        mat4 n = m4_transpose(m4_inverse(model));
        float m3[9] = { n.m[0], n.m[1], n.m[2], n.m[4], n.m[5], n.m[6], n.m[8], n.m[9], n.m[10] };
        gl.UniformMatrix3fv(p->loc[U_NORMAL], 1, GL_FALSE, m3);
    }
}

void scene_camera(scene_ctx *c, vec3 eye, vec3 target, vec3 up, float fovy_deg, float znear, float zfar)
{
    float aspect = c->height > 0 ? (float)c->width / (float)c->height : 1.0f;
    c->proj = m4_perspective(fovy_deg * (M_PI_F / 180.0f), aspect, znear, zfar);
    c->view = m4_lookat(eye, target, up);
    c->eye = eye;
}

void scene_clip(scene_ctx *c, vec4 plane)
{
    c->clip = plane;
    if (plane.x != 0.0f || plane.y != 0.0f || plane.z != 0.0f)
        gl.Enable(GL_CLIP_DISTANCE0);
    else
        gl.Disable(GL_CLIP_DISTANCE0);
}

int scene_param(scene_ctx *c, const char *name)
{
    int h = params_find(&c->params, name);
    if (h < 0)
        diag_error(c->ini_path, 0, "missing parameter '%s' (scene %s needs it)", name, c->name);
    return h;
}

HL_FLOATCALL float scene_f_at(const scene_ctx *c, int h, float t)
{
    if (h < 0 || h >= c->params.count)
        return 0.0f;
    float v[3];
    param_eval(&c->params.items[h], t, v);
    return v[0];
}

HL_FLOATCALL float scene_f(const scene_ctx *c, int h) { return scene_f_at(c, h, c->t); }

vec3 scene_v3(const scene_ctx *c, int h)
{
    if (h < 0 || h >= c->params.count)
        return v3(0, 0, 0);
    float v[3];
    param_eval(&c->params.items[h], c->t, v);
    return v3(v[0], v[1], v[2]);
}

GLint scene_uniform(GLuint id, const char *name) { return gl.GetUniformLocation(id, hl_name(name)); }

static GLint cur_loc(scene_ctx *c, const char *name) { return c->cur ? scene_uniform(c->cur->id, name) : -1; }

void scene_u1f(scene_ctx *c, const char *name, float v)
{
    GLint l = cur_loc(c, name);
    if (l >= 0)
        gl.Uniform1f(l, v);
}

void scene_u1i(scene_ctx *c, const char *name, int v)
{
    GLint l = cur_loc(c, name);
    if (l >= 0)
        gl.Uniform1i(l, v);
}

void scene_u3f(scene_ctx *c, const char *name, vec3 v)
{
    GLint l = cur_loc(c, name);
    if (l >= 0)
        gl.Uniform3f(l, v.x, v.y, v.z);
}

void scene_u4f(scene_ctx *c, const char *name, vec4 v)
{
    GLint l = cur_loc(c, name);
    if (l >= 0)
        gl.Uniform4f(l, v.x, v.y, v.z, v.w);
}

void scene_umat4(scene_ctx *c, const char *name, mat4 m) { set_mat4(cur_loc(c, name), &m); }

void scene_fullscreen(const scene_ctx *c)
{
    gl.BindVertexArray(c->empty_vao);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
}

HL_FLOATCALL float scene_hash(unsigned i, unsigned salt)
{
    unsigned x = i * 0x9E3779B1u ^ (salt + 0x7F4A7C15u);
    x ^= x >> 16;
    x *= 0x21F0AAADu;
    x ^= x >> 15;
    x *= 0x735A2D97u;
    x ^= x >> 15;
    return (float)(x >> 8) * (1.0f / 16777216.0f);
}
