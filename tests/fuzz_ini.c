/* fuzz_ini: libFuzzer entry for the INI readers: any bytes through the scene
 * parameter parser and the project parser, and a value written back into them. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "live/inifile.h"
#include "params.h"
#include "project.h"
#include "text/params_ini.h"
#include "text/project_ini.h"

static void quiet(void *user, diag_level level, const char *line) { (void)user, (void)level, (void)line; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    diag_set_sink(quiet, NULL);
    const char *text = (const char *)data;
    param_set ps = { 0 };
    params_parse_ini(&ps, "fuzz.ini", text, size);
    /* every parameter read back must be writable into the same text, and re-parse */
    for (int i = 0; i < ps.count && i < 8; i++) {
        size_t n;
        char *out = inifile_set_value(text, size, &ps.items[i], &n);
        if (out) {
            param_set back = { 0 };
            params_parse_ini(&back, "fuzz.ini", out, n);
            params_free(&back);
            free(out);
        }
        float v[3] = { ps.items[i].max, ps.items[i].min, 0 };
        out = inifile_set_key(text, size, &ps.items[i], 1.5f, v, INTERP_SMOOTH, &n);
        free(out);
    }
    params_free(&ps);
    project pr = { 0 };
    project_parse(&pr, "project.ini", text, size);
    float local;
    project_scene_at(&pr, 3.0f, &local);
    project_free(&pr);
    inifile_hash(text, size);
    return 0;
}
