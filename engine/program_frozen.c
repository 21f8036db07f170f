/* program_frozen: the release builds its programs from the frozen shader pieces
 * (engine/frozen.h) by the names the scene passed; a failure has no message to give,
 * only the result. */
#include <string.h>
#include "frozen.h"
#include "names.h"
#include "program_internal.h"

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
        GLuint sh = gl.CreateShader(program_stage_type[s]);
        gl.ShaderSource(sh, f->npieces + 1, text, NULL);
        gl.CompileShader(sh);
        gl.GetShaderiv(sh, GL_COMPILE_STATUS, &status);
        ok &= status;
        gl.AttachShader(prog, sh);
        gl.DeleteShader(sh);
    }
    for (int a = 0; a < PROGRAM_ATTR_COUNT; a++)
        gl.BindAttribLocation(prog, (GLuint)a, program_attrs[a]);
    gl.LinkProgram(prog);
    gl.GetProgramiv(prog, GL_LINK_STATUS, &status);
    if (!ok || !status) {
        gl.DeleteProgram(prog);
        return -1;
    }
    p->id = prog;
    for (int u = 0; u < U_COUNT; u++)
        p->loc[u] = gl.GetUniformLocation(prog, program_std_names[u]);
    return 0;
}

void program_drop_sources(program *p) { (void)p; }
