/* test_project: the project file parser (engine/project.c): keys, scene order and
 * timing, every error at its line (tests/data/project_errors.ini marks them), bad input,
 * and the demo-time to scene-time lookup at and around scene boundaries. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "project.h"

#include "tests/lib/diag_msgs.h"
#include "text/project_ini.h"

static int parse_str(project *p, const char *path, const char *text)
{
    return project_parse(p, path, text, strlen(text));
}

static void test_parse(void **state)
{
    (void)state;
    size_t len;
    const char *text = read_data(DATA "project.ini", &len);
    project p;
    assert_int_equal(project_parse(&p, "project.ini", text, len), 0);
    if (nmsgs)
        dump_msgs();
    assert_int_equal(nmsgs, 0);
    assert_string_equal(p.name, "Lumen");
    assert_true(p.tempo == 120.0f && p.fade == 1.5f);
    assert_int_equal(p.count, 3);
    const char *names[] = { "intro", "displace", "outro" };
    const float lengths[] = { 48.0f, 30.5f, 0.1f };
    float sum = 0.0f;
    for (int i = 0; i < 3; i++) {
        assert_string_equal(p.scenes[i].name, names[i]);
        assert_true(p.scenes[i].length == lengths[i]);
        assert_true(p.scenes[i].start == sum);
        assert_int_equal(p.scenes[i].line, 8 + i);
        sum += lengths[i];
    }
    assert_true(p.length == sum);
    /* each scene ends where the next starts */
    for (int i = 0; i + 1 < p.count; i++)
        assert_true(p.scenes[i].start + p.scenes[i].length == p.scenes[i + 1].start);
    project_free(&p);
    assert_int_equal(p.count, 0);

    /* tempo and fade are optional: 0 means none */
    assert_int_equal(parse_str(&p, "min.ini", "[scenes]\nonly = 5\n"), 0);
    assert_true(p.tempo == 0.0f && p.fade == 0.0f && p.name[0] == '\0' && p.length == 5.0f);
    project_free(&p);
}

static void test_scene_at(void **state)
{
    (void)state;
    project p;
    assert_int_equal(parse_str(&p, "t.ini", "[scenes]\na = 10\nb = 2.5\nc = 7\n"), 0);
    float local;
    for (int i = 0; i < p.count; i++) {
        const project_scene *s = &p.scenes[i];
        /* the first instant of a scene is its own, at local time 0 */
        assert_int_equal(project_scene_at(&p, s->start, &local), i);
        assert_true(local == 0.0f);
        /* just before its end it is still playing */
        float before = s->start + s->length * 0.999f;
        assert_int_equal(project_scene_at(&p, before, &local), i);
        assert_float_equal(local, s->length * 0.999f, 1e-4f);
        /* the middle */
        assert_int_equal(project_scene_at(&p, s->start + s->length * 0.5f, &local), i);
        assert_float_equal(local, s->length * 0.5f, 1e-5f);
    }
    /* clamped outside the demo */
    assert_int_equal(project_scene_at(&p, -3.0f, &local), 0);
    assert_true(local == 0.0f);
    assert_int_equal(project_scene_at(&p, p.length, &local), 2);
    assert_true(local == p.scenes[2].length);
    assert_int_equal(project_scene_at(&p, 1e9f, &local), 2);
    assert_true(local == p.scenes[2].length);
    assert_int_equal(project_scene_at(&p, 0.0f / 0.0f, &local), 0);
    assert_true(local == 0.0f);
    assert_int_equal(project_scene_at(&p, 11.0f, NULL), 1);
    /* every sample lands in the scene whose [start, start + length) holds it */
    for (int k = 0; k < 1950; k++) {
        float t = (float)k * 0.01f;
        int i = project_scene_at(&p, t, &local);
        assert_true(t >= p.scenes[i].start && t < p.scenes[i].start + p.scenes[i].length);
        assert_true(local == t - p.scenes[i].start);
    }
    project_free(&p);

    project none = { 0 };
    assert_int_equal(project_scene_at(&none, 1.0f, &local), -1);
}

static void test_errors_fixture(void **state)
{
    (void)state;
    size_t len;
    const char *text = read_data(DATA "project_errors.ini", &len);
    const char *path = "project.ini";
    project p;
    int errors = project_parse(&p, path, text, len);
    int want = 0, line = 1, missing = 0;
    for (const char *s = text; *s; line++) {
        const char *nl = strchr(s, '\n');
        size_t n = nl ? (size_t)(nl - s) : strlen(s);
        char row[512];
        snprintf(row, sizeof row, "%.*s", (int)n, s);
        const char *m = line > 1 ? strstr(row, "; E: ") : NULL;
        if (m) {
            want++;
            if (!has_msg(DIAG_ERROR, path, line, m + 5)) {
                print_message("line %d: no error holding '%s'\n", line, m + 5);
                missing++;
            }
        } else {
            for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
                if (msg_line(i, path) == line && msgs[i].level == DIAG_ERROR) {
                    print_message("unexpected: %s\n", msgs[i].text);
                    missing++;
                }
        }
        if (!nl)
            break;
        s = nl + 1;
    }
    if (missing)
        dump_msgs();
    assert_int_equal(missing, 0);
    assert_int_equal(errors, want);
    /* the good lines still count */
    assert_string_equal(p.name, "Test");
    assert_true(p.tempo == 0.0f);
    assert_int_equal(p.count, 3);
    assert_string_equal(p.scenes[0].name, "intro");
    assert_string_equal(p.scenes[0].code, "intro"); /* no CODE: the scene's own name */
    assert_true(p.scenes[0].length == 48.0f); /* the duplicate did not replace it */
    assert_string_equal(p.scenes[1].name, "outro");
    assert_true(p.scenes[1].start == 48.0f);
    /* NAME = SECONDS CODE: another scene's code under this name */
    assert_string_equal(p.scenes[2].name, "coda");
    assert_string_equal(p.scenes[2].code, "outro");
    assert_true(p.scenes[2].length == 2.0f && p.length == 56.0f);
    project_free(&p);
}

static void test_no_scenes(void **state)
{
    (void)state;
    project p;
    assert_int_equal(parse_str(&p, "a.ini", "[project]\nname = x\n[scenes]\n; none yet\n"), 1);
    assert_true(has_msg(DIAG_ERROR, "a.ini", 3, "no scenes"));
    project_free(&p);
    nmsgs = 0;
    assert_int_equal(parse_str(&p, "b.ini", "[project]\nname = x\n"), 1);
    assert_true(has_msg(DIAG_ERROR, "b.ini", 1, "no scenes"));
    project_free(&p);
    nmsgs = 0;
    assert_int_equal(parse_str(&p, "c.ini", "[scenes]\nbad = 0\n"), 2);
    assert_true(has_msg(DIAG_ERROR, "c.ini", 2, "positive"));
    assert_true(has_msg(DIAG_ERROR, "c.ini", 1, "no scenes"));
    project_free(&p);
    /* an empty file says so, once */
    nmsgs = 0;
    assert_int_equal(project_parse(&p, "d.ini", "", 0), 1);
    assert_true(has_msg(DIAG_ERROR, "d.ini", 1, "empty"));
    assert_int_equal(nmsgs, 1);
    project_free(&p);
}

static void test_bad_input(void **state)
{
    (void)state;
    project p;
    static const char nul[] = "[scenes]\na = 1\nb\0 = 2\nc = 3\n";
    assert_int_equal(project_parse(&p, "n.ini", nul, sizeof nul - 1), 1);
    assert_true(has_msg(DIAG_ERROR, "n.ini", 3, "NUL"));
    assert_int_equal(p.count, 2);
    assert_int_equal(p.scenes[1].line, 4);
    project_free(&p);

    char text[6000];
    int n = sprintf(text, "[project]\nname = ");
    memset(text + n, 'x', 5000);
    n += 5000;
    n += sprintf(text + n, "\n[scenes]\na = 1\n");
    nmsgs = 0;
    assert_int_equal(project_parse(&p, "l.ini", text, (size_t)n), 1);
    assert_true(has_msg(DIAG_ERROR, "l.ini", 2, "too long"));
    assert_int_equal(p.count, 1);
    project_free(&p);

    /* a name longer than the field: kept in part, with a warning */
    nmsgs = 0;
    assert_int_equal(parse_str(&p, "w.ini", "[project]\nname = 0123456789012345678901234567890123456789"
                                            "0123456789012345678901234567890123456789\n[scenes]\na = 1\n"), 0);
    assert_true(has_msg(DIAG_WARNING, "w.ini", 2, "cut"));
    assert_int_equal((int)strlen(p.name), PROJECT_NAME_MAX - 1);
    project_free(&p);

    uint32_t r = 3;
    static char buf[4096];
    for (int round = 0; round < 200; round++) {
        size_t len = 1 + (size_t)(round * 53) % sizeof buf;
        for (size_t i = 0; i < len; i++) {
            r = r * 1664525u + 1013904223u;
            buf[i] = round & 1 ? (char)(r >> 24) : "[]=;#\n abc0123scenes"[(r >> 24) % 20];
        }
        nmsgs = 0;
        int e = project_parse(&p, "g.ini", buf, len);
        assert_true(e >= 0);
        for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
            assert_true(strncmp(msgs[i].text, "g.ini:", 6) == 0);
        for (int i = 0; i < p.count; i++)
            assert_true(p.scenes[i].length > 0.0f);
        project_free(&p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_parse, setup, teardown),
        cmocka_unit_test_setup_teardown(test_scene_at, setup, teardown),
        cmocka_unit_test_setup_teardown(test_errors_fixture, setup, teardown),
        cmocka_unit_test_setup_teardown(test_no_scenes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_bad_input, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
