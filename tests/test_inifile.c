/* test_inifile: values and keys written back into .ini text change only those bytes
 * (every other line is kept as written) and re-parse to the values written; the
 * atomic write and the on-disk change check. */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "platform/fsio.h"
#include "live/inifile.h"
#include "text/params_ini.h"

static const char *const src =
    "; a scene\r\n"
    "[params]\r\n"
    "; light\r\n"
    "noise_amp   = 0.35 range 0 1 step 0.01      ; float is the default type\r\n"
    "rods        = int 6 range 1 64\r\n"
    "faceted     = on\r\n"
    "light_dir   = vec3 0.3   1.0 0.5 range -1 1\r\n"
    "sky         = color 0.05 0.06 0.10          ; rgb\r\n"
    "[track.noise_amp]\r\n"
    "0   = 0.0  smooth\r\n"
    "8   = 0.35 linear   ; rise\r\n"
    "20  = 0.8  step\r\n";

static void quiet(void *u, diag_level l, const char *line) { (void)u, (void)l, (void)line; }

static int parse(param_set *ps, const char *text, size_t len)
{
    memset(ps, 0, sizeof *ps);
    return params_parse_ini(ps, "t.ini", text, len);
}

/* number of lines of a that differ from the line of b at the same index */
static int lines_differ(const char *a, const char *b)
{
    int n = 0;
    while (*a || *b) {
        size_t la = strcspn(a, "\n"), lb = strcspn(b, "\n");
        n += la != lb || memcmp(a, b, la);
        a += la + (a[la] ? 1 : 0);
        b += lb + (b[lb] ? 1 : 0);
    }
    return n;
}

static void value_round_trip(void **state)
{
    (void)state;
    param_set orig, back;
    assert_int_equal(parse(&orig, src, strlen(src)), 0);
    const float vals[][3] = { { 0.123456f, 0, 0 }, { 17, 0, 0 }, { 0, 0, 0 }, { -0.25f, 0.7f, 1e-3f }, { 1, 0.5f, 0 } };
    for (int i = 0; i < orig.count; i++) {
        param p = orig.items[i];
        param_set_value(&p, vals[i]);
        size_t n;
        char *out = inifile_set_value(src, strlen(src), &p, &n);
        assert_non_null(out);
        assert_int_equal(n, strlen(out));
        assert_int_equal(lines_differ(src, out), 1);
        assert_int_equal(parse(&back, out, n), 0);
        assert_int_equal(back.count, orig.count);
        for (int j = 0; j < orig.count; j++) {
            const param *want = j == i ? &p : &orig.items[j];
            assert_string_equal(back.items[j].name, want->name);
            assert_int_equal(back.items[j].type, want->type);
            for (int k = 0; k < 3; k++)
                assert_true(back.items[j].value[k] == want->value[k]);
            assert_true(back.items[j].min == want->min && back.items[j].max == want->max);
            assert_int_equal(back.items[j].nkeys, orig.items[j].nkeys);
        }
        /* the comment and options of the line stay */
        if (i == 0) {
            assert_non_null(strstr(out, " range 0 1 step 0.01      ; float is the default type\r\n"));
            assert_non_null(strstr(out, "= 0.123456 range"));
        }
        if (i == 2)
            assert_non_null(strstr(out, "faceted     = off\r\n")); /* a bare bool word keeps its family */
        params_free(&back);
        free(out);
    }
    param missing = orig.items[0];
    strcpy(missing.name, "nope");
    assert_null(inifile_set_value(src, strlen(src), &missing, NULL));
    params_free(&orig);
}

static void keys_round_trip(void **state)
{
    (void)state;
    param_set orig, back;
    assert_int_equal(parse(&orig, src, strlen(src)), 0);
    const param *amp = &orig.items[0];
    const float v[3] = { 0.5f, 0, 0 };
    struct { float time; interp mode; int keys; } cases[] = {
        { 8.0f, INTERP_NONE, 3 },    /* replace, keeping "linear" */
        { 8.0f, INTERP_RAMP, 3 },    /* replace and change the word */
        { 12.5f, INTERP_SMOOTH, 4 }, /* insert between 8 and 20 */
        { -1.0f, INTERP_LINEAR, 4 }, /* insert first */
        { 30.0f, INTERP_STEP, 4 },   /* insert last */
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        size_t n;
        char *out = inifile_set_key(src, strlen(src), amp, cases[c].time, v, cases[c].mode, &n);
        assert_non_null(out);
        int warnings_free = parse(&back, out, n) == 0;
        assert_true(warnings_free);
        const param *p = &back.items[params_find(&back, "noise_amp")];
        assert_int_equal(p->nkeys, cases[c].keys);
        int found = 0;
        for (int k = 0; k < p->nkeys; k++) {
            if (k)
                assert_true(p->keys[k - 1].time < p->keys[k].time);
            if (p->keys[k].time == cases[c].time) {
                found = 1;
                assert_true(p->keys[k].value[0] == 0.5f);
                /* a key written without a word is linear, whether stored as NONE or LINEAR */
                interp want = cases[c].mode == INTERP_NONE ? INTERP_LINEAR : cases[c].mode;
                interp got = p->keys[k].mode == INTERP_NONE ? INTERP_LINEAR : p->keys[k].mode;
                assert_int_equal(got, want);
            }
        }
        assert_true(found);
        /* in order in the text too: no "keys out of order" sorting needed */
        for (int k = 1; k < p->nkeys; k++)
            assert_true(p->keys[k - 1].line < p->keys[k].line);
        assert_int_equal(lines_differ(src, out) >= 1, 1);
        if (c == 0)
            assert_non_null(strstr(out, "8   = 0.5 linear   ; rise\r\n"));
        params_free(&back);
        free(out);
    }
    /* a parameter without a track gets its section after [params] */
    const param *rods = &orig.items[1];
    const float r[3] = { 9, 0, 0 };
    size_t n;
    char *out = inifile_set_key(src, strlen(src), rods, 2.0f, r, INTERP_STEP, &n);
    assert_non_null(out);
    assert_int_equal(parse(&back, out, n), 0);
    const param *p = &back.items[params_find(&back, "rods")];
    assert_int_equal(p->nkeys, 1);
    assert_true(p->keys[0].time == 2.0f && p->keys[0].value[0] == 9.0f && p->keys[0].mode == INTERP_STEP);
    assert_true(strstr(out, "[track.rods]") < strstr(out, "[track.noise_amp]"));
    assert_int_equal(back.items[params_find(&back, "noise_amp")].nkeys, 3);
    params_free(&back);
    free(out);
    params_free(&orig);
}

static void atomic_write_and_stamp(void **state)
{
    (void)state;
    char dir[] = "/tmp/hl-inifile-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[128];
    snprintf(path, sizeof path, "%s/a.ini", dir);
    assert_int_equal(inifile_write_atomic(path, src, strlen(src)), 0);
    size_t len;
    char *back = fsio_read(NULL, path, &len);
    assert_non_null(back);
    assert_int_equal(len, strlen(src));
    assert_memory_equal(back, src, len);
    inifile_stamp st = inifile_stamp_text(back, len);
    assert_false(inifile_changed_on_disk(path, &st));
    assert_true(inifile_hash("a", 1) != inifile_hash("b", 1));
    FILE *f = fopen(path, "ab");
    fputs("; more\n", f);
    fclose(f);
    assert_true(inifile_changed_on_disk(path, &st));
    /* nothing but the file is left in the directory (no temp files) */
    char cmd[200];
    snprintf(cmd, sizeof cmd, "test $(ls -A %s | wc -l) -eq 1", dir);
    assert_int_equal(system(cmd), 0);
    /* a write into a missing directory fails and says so */
    char bad[160];
    snprintf(bad, sizeof bad, "%s/no/such.ini", dir);
    diag_set_sink(quiet, NULL);
    assert_int_equal(inifile_write_atomic(bad, "x", 1), -1);
    diag_set_sink(NULL, NULL);
    unlink(path);
    assert_true(inifile_changed_on_disk(path, &st));
    rmdir(dir);
    free(back);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(value_round_trip), cmocka_unit_test(keys_round_trip),
        cmocka_unit_test(atomic_write_and_stamp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
