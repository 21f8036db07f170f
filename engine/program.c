/* program: compile, link, swap on success, and bind parameters to uniforms. */
#include <stdlib.h>
#include <string.h>
#include "clock.h"
#include "diag.h"
#include "names.h"
#include "program.h"
#ifdef HL_PLAYER
#include "frozen.h"
#endif

const char *const program_prelude[STAGE_COUNT] = {
    "#version 330 core\n#define VERTEX_SHADER 1\n",
    "#version 330 core\n#define GEOMETRY_SHADER 1\n",
    "#version 330 core\n#define FRAGMENT_SHADER 1\n",
};
#ifndef HL_PLAYER
static const char *const stage_name[STAGE_COUNT] = { "vertex", "geometry", "fragment" };
#endif
static const GLenum stage_type[STAGE_COUNT] = { GL_VERTEX_SHADER, GL_GEOMETRY_SHADER, GL_FRAGMENT_SHADER };
static const char *const std_names[U_COUNT] = {
#define HL_U_NAME(e, s) HL_NAME(s),
    HL_STD_UNIFORMS(HL_U_NAME)
#undef HL_U_NAME
};
static const char *const attrs[] = {
#define HL_A_NAME(s) HL_NAME(s),
    HL_ATTRIBUTES(HL_A_NAME)
#undef HL_A_NAME
};

#ifndef HL_PLAYER
static const char *(*name_map)(void *user, const char *name);
static void *name_user;

void hl_name_map(const char *(*map)(void *user, const char *name), void *user)
{
    name_map = map;
    name_user = user;
}

const char *hl_name(const char *name)
{
    const char *n = name_map ? name_map(name_user, name) : NULL;
    return n ? n : name;
}
#endif

#ifdef HL_PLAYER
/* The release: sources come from the frozen table by the names the scene passed; a
 * failure has no message to give, only the result. */
static const frozen_shader *frozen_find(int stage, const char *name)
{
    for (int i = 0; i < frozen.nshaders; i++)
        if (frozen.shaders[i].stage == stage && !strcmp(frozen.shaders[i].name, name))
            return &frozen.shaders[i];
    return NULL;
}

int program_build(program *p, hl_read_fn read, void *user)
{
    (void)read, (void)user;
    GLuint prog = gl.CreateProgram();
    GLint ok = 1, status = 0;
    for (int s = 0; s < STAGE_COUNT; s++) {
        if (!p->path[s][0])
            continue;
        const frozen_shader *f = frozen_find(s, p->path[s]);
        if (!f)
            return -1;
        const char *text[256];
        text[0] = program_prelude[s];
        for (int i = 0; i < f->npieces; i++)
            text[i + 1] = frozen.pieces[f->pieces[i]];
        GLuint sh = gl.CreateShader(stage_type[s]);
        gl.ShaderSource(sh, f->npieces + 1, text, NULL);
        gl.CompileShader(sh);
        gl.GetShaderiv(sh, GL_COMPILE_STATUS, &status);
        ok &= status;
        gl.AttachShader(prog, sh);
        gl.DeleteShader(sh);
    }
    for (int a = 0; a < (int)(sizeof attrs / sizeof attrs[0]); a++)
        gl.BindAttribLocation(prog, (GLuint)a, attrs[a]);
    gl.LinkProgram(prog);
    gl.GetProgramiv(prog, GL_LINK_STATUS, &status);
    if (!ok || !status) {
        gl.DeleteProgram(prog);
        return -1;
    }
    p->id = prog;
    for (int u = 0; u < U_COUNT; u++)
        p->loc[u] = gl.GetUniformLocation(prog, std_names[u]);
    return 0;
}
#else
static char *info_log(GLuint obj, int is_program)
{
    GLint len = 0;
    if (is_program)
        gl.GetProgramiv(obj, GL_INFO_LOG_LENGTH, &len);
    else
        gl.GetShaderiv(obj, GL_INFO_LOG_LENGTH, &len);
    char *log = malloc((size_t)(len > 1 ? len : 1) + 1);
    if (!log)
        return NULL;
    log[0] = 0;
    if (len > 1) {
        if (is_program)
            gl.GetProgramInfoLog(obj, len, NULL, log);
        else
            gl.GetShaderInfoLog(obj, len, NULL, log);
    }
    return log;
}

int program_build(program *p, hl_read_fn read, void *user)
{
    double t0 = clock_ms();
    shader_src src[STAGE_COUNT];
    GLuint sh[STAGE_COUNT] = { 0 };
    GLuint prog = 0;
    int ok = 1;
    memset(src, 0, sizeof src);

    for (int s = 0; s < STAGE_COUNT && ok; s++) {
        if (!p->path[s][0])
            continue;
        if (shader_expand(&src[s], p->path[s], program_prelude[s], read, user)) {
            ok = 0;
            break;
        }
        sh[s] = gl.CreateShader(stage_type[s]);
        const char *text = src[s].text;
        gl.ShaderSource(sh[s], 1, &text, NULL);
        gl.CompileShader(sh[s]);
        GLint status = 0;
        gl.GetShaderiv(sh[s], GL_COMPILE_STATUS, &status);
        if (!status) {
            char *log = info_log(sh[s], 0);
            shader_report_log(&src[s], log ? log : "", stage_name[s]);
            free(log);
            ok = 0;
        }
    }
    if (ok) {
        prog = gl.CreateProgram();
        for (int a = 0; a < (int)(sizeof attrs / sizeof attrs[0]); a++)
            gl.BindAttribLocation(prog, (GLuint)a, hl_name(attrs[a]));
        for (int s = 0; s < STAGE_COUNT; s++)
            if (sh[s])
                gl.AttachShader(prog, sh[s]);
        gl.LinkProgram(prog);
        GLint status = 0;
        gl.GetProgramiv(prog, GL_LINK_STATUS, &status);
        if (!status) {
            char *log = info_log(prog, 1);
            diag_report(DIAG_ERROR, p->path[STAGE_FRAGMENT][0] ? p->path[STAGE_FRAGMENT] : p->path[STAGE_VERTEX],
                        0, 0, "link failed: %s", log ? log : "");
            free(log);
            gl.DeleteProgram(prog);
            prog = 0;
            ok = 0;
        }
    }
    for (int s = 0; s < STAGE_COUNT; s++)
        if (sh[s])
            gl.DeleteShader(sh[s]);
    p->build_ms = clock_ms() - t0;
    if (!ok) {
        for (int s = 0; s < STAGE_COUNT; s++)
            shader_src_free(&src[s]);
        return -1;
    }
    /* swap: the new program replaces the last good one */
    if (p->id)
        gl.DeleteProgram(p->id);
    p->id = prog;
    for (int s = 0; s < STAGE_COUNT; s++) {
        shader_src_free(&p->src[s]);
        p->src[s] = src[s];
    }
    for (int u = 0; u < U_COUNT; u++)
        p->loc[u] = gl.GetUniformLocation(prog, hl_name(std_names[u]));
    free(p->param_loc);
    p->param_loc = NULL;
    p->nparam = 0;
    return 0;
}

#endif /* HL_PLAYER */

void program_bind_params(program *p, const param_set *ps)
{
    free(p->param_loc);
    p->param_loc = NULL;
    p->nparam = 0;
    if (!p->id || ps->count == 0)
        return;
    p->param_loc = malloc(sizeof(GLint) * 2 * (size_t)ps->count);
    if (!p->param_loc)
        return;
    p->nparam = ps->count;
    GLint *gltype = p->param_loc + ps->count;
    for (int i = 0; i < ps->count; i++) {
        p->param_loc[i] = gl.GetUniformLocation(p->id, hl_name(ps->items[i].name));
        gltype[i] = GL_FLOAT;
    }
    /* ints and bools may be declared int, bool or float in GLSL: set them the way the shader declares them */
    GLint count = 0;
    gl.GetProgramiv(p->id, GL_ACTIVE_UNIFORMS, &count);
    for (GLint u = 0; u < count; u++) {
        char name[64];
        GLint size;
        GLenum type;
        gl.GetActiveUniform(p->id, (GLuint)u, sizeof name, NULL, &size, &type, name);
        GLint loc = gl.GetUniformLocation(p->id, name); /* by location: the names may be renamed */
        for (int i = 0; i < ps->count; i++)
            if (loc >= 0 && p->param_loc[i] == loc)
                gltype[i] = (GLint)type;
    }
}

void program_set_params(const program *p, const param_set *ps, float t)
{
    int n = p->nparam < ps->count ? p->nparam : ps->count;
    const GLint *gltype = p->param_loc + p->nparam;
    for (int i = 0; i < n; i++) {
        GLint loc = p->param_loc[i];
        if (loc < 0)
            continue;
        float v[3];
        param_eval(&ps->items[i], t, v);
        switch (gltype[i]) {
        case GL_INT:
        case GL_BOOL:
            gl.Uniform1i(loc, (GLint)(v[0] + (v[0] < 0 ? -0.5f : 0.5f)));
            break;
        case GL_FLOAT_VEC3:
            gl.Uniform3f(loc, v[0], v[1], v[2]);
            break;
        default:
            gl.Uniform1f(loc, v[0]);
            break;
        }
    }
}

#ifndef HL_PLAYER
int program_uses_file(const program *p, const char *path)
{
    for (int s = 0; s < STAGE_COUNT; s++)
        if (p->path[s][0] && shader_src_uses(&p->src[s], path))
            return 1;
    return 0;
}
#endif

void program_free(program *p)
{
    if (p->id)
        gl.DeleteProgram(p->id);
#ifndef HL_PLAYER
    for (int s = 0; s < STAGE_COUNT; s++)
        shader_src_free(&p->src[s]);
#endif
    free(p->param_loc);
    memset(p, 0, sizeof *p);
}
