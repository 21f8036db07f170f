/* fuzz_minify: libFuzzer entry for the GLSL minifier: any bytes as a shader (the
 * first byte picks the options), through the map and alone; whatever minifies must
 * minify again to itself when nothing is renamed. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "diag.h"
#include "export/minify.h"

static void quiet(void *user, diag_level level, const char *line)
{
    (void)user;
    (void)level;
    (void)line;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    diag_set_sink(quiet, NULL);
    if (size < 1)
        return 0;
    uint8_t flags = data[0];
    const char *src = (const char *)data + 1;
    size_t len = size - 1;
    minify_stage stage = (minify_stage)(flags >> 5 & 3);

    minify_names *map = minify_names_new();
    if (!map)
        return 0;
    if (minify_names_scan(map, src, len, stage, flags >> 4 & 1 ? MINIFY_UNIFORM : 0, "fuzz") == 0)
        minify_names_assign(map);
    minify_opts o = { .rename_locals = flags & 1, .rename_functions = flags >> 1 & 1,
                      .rename_uniforms = flags >> 2 & 1, .rename_varyings = flags >> 3 & 1,
                      .strip_line_directives = flags >> 7, .stage = stage, .names = map, .path = "fuzz" };
    size_t n = 0;
    char *r = minify_glsl(src, len, &o, &n);
    if (r) {
        if (strlen(r) != n)
            __builtin_trap();
        /* the output is minimal already: plain minification leaves it as it is */
        minify_opts plain = { .stage = stage };
        size_t n2 = 0;
        char *r2 = minify_glsl(r, n, &plain, &n2);
        if (!r2 || n2 != n || memcmp(r, r2, n) != 0)
            __builtin_trap();
        free(r2);
        const char *name, *sh;
        for (int i = 0; minify_names_entry(map, i, &name, &sh); i++)
            if (sh && strcmp(sh, minify_names_get(map, name)) != 0)
                __builtin_trap();
    }
    free(r);
    /* and once through minify_program, as both stages of a pair */
    const char *srcs[2] = { src, src };
    size_t lens[2] = { len, len };
    minify_stage st[2] = { MINIFY_STAGE_VERTEX, MINIFY_STAGE_FRAGMENT };
    char *out[2];
    size_t olen[2];
    minify_opts po = { .rename_locals = 1, .rename_functions = 1, .rename_varyings = 1 };
    if (minify_program(srcs, lens, st, 2, &po, out, olen) == 0) {
        free(out[0]);
        free(out[1]);
    }
    minify_names_free(map);
    return 0;
}
