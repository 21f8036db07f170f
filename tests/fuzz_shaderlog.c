/* fuzz_shaderlog: libFuzzer entry for the compiler-log parser: any bytes as an info
 * log, each entry mapped through a small expanded source with an include. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "text/shader.h"

static const char *const files[][2] = {
    { "fz/a.frag", "#version 330 core\n#include \"b.glsl\"\nout vec4 o;\nvoid main() { o = vec4(f()); }\n" },
    { "fz/b.glsl", "float f()\n{\n    return 1.0;\n}\n" },
};

static char *mem_read(void *user, const char *path, size_t *len)
{
    (void)user;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        if (!strcmp(path, files[i][0])) {
            size_t n = strlen(files[i][1]);
            char *s = malloc(n + 1);
            if (!s)
                return NULL;
            memcpy(s, files[i][1], n + 1);
            if (len)
                *len = n;
            return s;
        }
    return NULL;
}

static void quiet(void *user, diag_level level, const char *line) { (void)user, (void)level, (void)line; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static shader_src src;
    static int ready;
    diag_set_sink(quiet, NULL);
    if (!ready) {
        if (shader_expand(&src, "fz/a.frag", "precision highp float;\n", mem_read, NULL))
            abort();
        ready = 1;
    }
    char *log = malloc(size + 1);
    if (!log)
        return 0;
    memcpy(log, data, size);
    log[size] = '\0';
    shader_log_entry e[16];
    int n = shader_log_parse(log, e, 16);
    if (n < 0)
        abort();
    for (int i = 0; i < n && i < 16; i++) {
        int line = 0;
        const char *path = shader_src_map(&src, e[i].string, e[i].line, &line);
        if (path && line < 0)
            abort();
        if (strlen(e[i].message) >= sizeof e[i].message)
            abort();
    }
    shader_report_log(&src, log, "fragment");
    free(log);
    return 0;
}
