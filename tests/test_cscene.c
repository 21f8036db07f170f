/* test_cscene: a project's C scenes built by hotloop and loaded (editor/live/cscene.c): a
 * scene draws; a compile error is named at its file and line; a file without a scene, or
 * built for another API, is refused with a message; a crash in draw stops that scene alone
 * and the process goes on; a save builds again in the background and swaps the new code in
 * (demo_swap_code), with the same parameters; a project header is followed too. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <cmocka.h>
#include <EGL/egl.h>
#include "tests/lib/diag_msgs.h"
#include "clock.h"
#include "gl.h"
#include "live/cscene.h"
#include "platform/fsio.h"
#include "platform/offscreen.h"
#include "text/demo_files.h"

#define W 16
#define H 8

static offscreen *off;
static char root[64], src[128];

static void put(const char *rel, const char *fmt, ...)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", root, rel);
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    assert_non_null(f);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(f, fmt, ap);
    va_end(ap);
    fclose(f);
    assert_int_equal(rename(tmp, path), 0); /* as editors save */
}

/* a scene that clears the picture to a grey of `level` (0..255), read from parameter "gain" */
static void put_scene(int level, const char *extra)
{
    put("scenes/t.c",
        "#include \"scene.h\"\n"
        "#include \"t_helper.h\"\n"
        "typedef struct { int h; gpu_mesh m; } st;\n"
        "static int init(scene_ctx *c)\n"
        "{\n"
        "    st *s = c->state;\n"
        "    mesh_data m = mesh_sphere(&(mesh_desc){ .slices = 8, .stacks = 4 });\n"
        "    s->m = mesh_upload(&m);\n"
        "    mesh_free(&m);\n"
        "    s->h = scene_param(c, \"gain\");\n"
        "    return scene_program(c, \"fullscreen.vert\", NULL, \"fade.frag\") ? 0 : -1;\n"
        "}\n"
        "static void release(scene_ctx *c) { mesh_release(&((st *)c->state)->m); }\n"
        "static void draw(scene_ctx *c, float t)\n"
        "{\n"
        "    float g = scene_f(c, ((st *)c->state)->h) * %d.0f / 255.0f * HELPER;\n"
        "    %s\n"
        "    gl.ClearColor(g, g, g, 1);\n"
        "    gl.Clear(GL_COLOR_BUFFER_BIT);\n"
        "}\n"
        "const scene_def scene_t = { .state_size = sizeof(st), .init = init, .draw = draw, .release = release };\n",
        level, extra ? extra : "");
}

static int group_setup(void **state)
{
    (void)state;
    snprintf(root, sizeof root, "/tmp/hl_cscene_XXXXXX");
    assert_non_null(mkdtemp(root));
    char d[128];
    snprintf(d, sizeof d, "%s/scenes", root);
    mkdir(d, 0755);
    snprintf(src, sizeof src, "%s/scenes/t.c", root);
    put("project.ini", "[project]\nname = t\n[scenes]\nt = 10\n");
    put("scenes/t.ini", "[params]\ngain = 1 range 0 1\n");
    put("scenes/t_helper.h", "#define HELPER 1.0f\n");
    off = offscreen_create(W, H, 0);
    return off ? 0 : -1;
}

static int group_teardown(void **state)
{
    (void)state;
    offscreen_destroy(off);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    return system(cmd) == 0 ? 0 : -1;
}

static int grey(demo *dm)
{
    uint8_t px[W * H * 4];
    offscreen_bind(off);
    demo_frame(dm, 1.0f);
    offscreen_read(off, px);
    return px[(H / 2 * W + W / 2) * 4];
}

typedef struct swaps { demo *dm; int n; double ms; } swaps;
static void on_swap(void *user, const char *code, const scene_def *def, double ms)
{
    swaps *s = user;
    if (def)
        s->n += demo_swap_code(s->dm, code, def);
    s->ms = ms;
}

/* waits for the background build the change started; 1 when one finished */
static int wait_build(cscene_lib *l, swaps *s)
{
    double t0 = clock_ms();
    while (clock_ms() - t0 < 60000) {
        if (cscene_poll(l, on_swap, s))
            return 1;
        nanosleep(&(struct timespec){ .tv_nsec = 20000000 }, NULL);
    }
    return 0;
}

static void test_draws_swaps_and_survives(void **state)
{
    (void)state;
    put_scene(128, NULL);
    demo_desc d = { .root = root, .read = fsio_read, .width = W, .height = H };
    demo *dm = cscene_demo_open(&d);
    if (!dm)
        dump_msgs();
    assert_non_null(dm);
    assert_int_equal(grey(dm), 128);
    cscene_lib *l = cscene_for(root);
    swaps s = { .dm = dm };

    /* a save: built in the background, swapped in, the parameter kept */
    put_scene(64, NULL);
    assert_int_equal(cscene_file_changed(l, src), 1);
    assert_true(cscene_busy(l) > 0);
    assert_true(wait_build(l, &s));
    assert_int_equal(s.n, 1);
    assert_true(s.ms > 0.0);
    assert_int_equal(grey(dm), 64);

    /* a project header the scene includes is one of its sources */
    char hdr[160];
    snprintf(hdr, sizeof hdr, "%s/scenes/t_helper.h", root);
    put("scenes/t_helper.h", "#define HELPER 0.5f\n");
    assert_int_equal(cscene_file_changed(l, hdr), 1);
    assert_true(wait_build(l, &s));
    assert_int_equal(grey(dm), 32);
    char other[160];
    snprintf(other, sizeof other, "%s/shaders/x.frag", root);
    assert_int_equal(cscene_file_changed(l, other), 0);

    /* a compile error: named at its line, the last good code keeps drawing */
    nmsgs = 0;
    put_scene(200, "int broken = ;");
    cscene_file_changed(l, src);
    assert_true(wait_build(l, &s));
    if (!has_msg(DIAG_ERROR, src, 17, "expected expression"))
        dump_msgs();
    assert_true(has_msg(DIAG_ERROR, src, 17, "expected expression"));
    assert_int_equal(grey(dm), 32);

    /* a crash in draw: the scene stops, said with its name and the function, the process goes on */
    nmsgs = 0;
    put_scene(100, "if (t > 0.5f) *(volatile int *)0 = 1;");
    cscene_file_changed(l, src);
    assert_true(wait_build(l, &s));
    int g = grey(dm);
    assert_int_equal(g, 0); /* nothing drawn over the cleared frame */
    const char *why = cscene_crashed(demo_scene(dm, 0)->def);
    assert_non_null(why);
    assert_non_null(strstr(why, "scene t crashed in draw"));
    assert_true(count_level(DIAG_ERROR) >= 1);
    assert_int_equal(grey(dm), 0); /* stays stopped, no second crash */

    /* the next good save brings it back */
    put_scene(128, NULL);
    cscene_file_changed(l, src);
    assert_true(wait_build(l, &s));
    assert_null(cscene_crashed(demo_scene(dm, 0)->def));
    assert_int_equal(grey(dm), 64); /* 128 * HELPER 0.5 */
    demo_close(dm);
}

static long rss_kb(void)
{
    long pages = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (f) {
        if (fscanf(f, "%ld %ld", &pages, &resident) != 2)
            resident = 0;
        fclose(f);
    }
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

/* the GL name the driver hands out next (Mesa does not hand out deleted names again) */
static GLuint next_buffer(void)
{
    GLuint b = 0;
    gl.GenBuffers(1, &b);
    gl.DeleteBuffers(1, &b);
    return b;
}

/* of the buffer and vertex array names handed out in [a, b), those still alive (the
 * engine's GL table has no glIs*: the test asks EGL for them) */
static int alive(GLuint a, GLuint b)
{
    typedef unsigned char (*is_fn)(GLuint);
    is_fn is_buffer = (is_fn)eglGetProcAddress("glIsBuffer");
    is_fn is_vao = (is_fn)eglGetProcAddress("glIsVertexArray");
    assert_non_null(is_buffer);
    assert_non_null(is_vao);
    int n = 0;
    for (GLuint i = a; i < b; i++)
        n += (is_buffer(i) == 1) + (is_vao(i) == 1);
    return n;
}

/* 10,000 swaps of new code, each releasing the old code's meshes, programs and state, and
 * 100 loads of a built scene (dlopen, swap, dlclose): memory and GL objects stay flat */
static void test_reloads_stay_flat(void **state)
{
    (void)state;
    put_scene(128, NULL);
    demo_desc d = { .root = root, .read = fsio_read, .width = W, .height = H };
    demo *dm = cscene_demo_open(&d);
    assert_non_null(dm);
    const scene_def *def = demo_scene(dm, 0)->def;
    for (int i = 0; i < 100; i++) /* warm: the allocator's and the driver's pools */
        assert_int_equal(demo_swap_code(dm, "t", def), 1);
    long rss0 = rss_kb();
    GLuint name0 = next_buffer();
    for (int i = 0; i < 10000; i++)
        assert_int_equal(demo_swap_code(dm, "t", def), 1);
    long grew = rss_kb() - rss0;
    GLuint name1 = next_buffer();
    int live = alive(name0, name1);
    print_message("  10,000 swaps: RSS %+ld kB, %u GL names handed out, %d of them alive\n", grew, name1 - name0, live);
#ifdef __SANITIZE_ADDRESS__
    print_message("  (memory not checked here: ASan's quarantine keeps what is freed; the plain build checks it)\n");
#else
    assert_true(grew < 2048);
#endif
    assert_true(name1 > name0 + 10000); /* each swap made its mesh */
    assert_true(live <= 3);             /* and only the last one's lives */
    assert_int_equal(grey(dm), 64);     /* 128 * HELPER (0.5 since the test before) */

    /* full reloads, alternating two builds that the cache holds */
    cscene_lib *l = cscene_for(root);
    swaps s = { .dm = dm };
    for (int v = 0; v < 2; v++) {
        put_scene(v ? 64 : 128, NULL);
        cscene_file_changed(l, src);
        assert_true(wait_build(l, &s));
    }
    rss0 = rss_kb();
    name0 = next_buffer();
    for (int i = 0; i < 100; i++) {
        put_scene(i % 2 ? 64 : 128, NULL);
        cscene_file_changed(l, src);
        assert_true(wait_build(l, &s));
    }
    grew = rss_kb() - rss0;
    name1 = next_buffer();
    live = alive(name0, name1);
    print_message("  100 loads: RSS %+ld kB, %u GL names handed out, %d of them alive\n", grew, name1 - name0, live);
#ifndef __SANITIZE_ADDRESS__
    assert_true(grew < 4096);
#endif
    assert_true(live <= 3);
    assert_int_equal(grey(dm), 32);
    demo_close(dm);
}

static void test_refusals(void **state)
{
    (void)state;
    char api[256];
    snprintf(api, sizeof api, "%s/engine", fsio_hotloop_dir());
    cscene_lib *l = cscene_open(&(cscene_desc){ .root = root, .api_dir = api });
    assert_non_null(l);
    int missing = 0;
    /* no file: missing, nothing said */
    nmsgs = 0;
    assert_null(cscene_get(l, "nothing", &missing));
    assert_int_equal(missing, 1);
    assert_int_equal(nmsgs, 0);

    /* a file that defines no scene */
    char path[160];
    put("scenes/empty.c", "#include \"scene.h\"\nint unrelated;\n");
    snprintf(path, sizeof path, "%s/scenes/empty.c", root);
    assert_null(cscene_get(l, "empty", &missing));
    assert_int_equal(missing, 0);
    assert_true(has_msg(DIAG_ERROR, path, 0, "no scene definition"));
    assert_true(has_msg(DIAG_ERROR, path, 0, "scene_empty"));

    /* built against another API */
    put("scenes/old.c", "const int hotloop_scene_api = 999;\nconst struct { int x; } scene_old = { 1 };\n");
    snprintf(path, sizeof path, "%s/scenes/old.c", root);
    assert_null(cscene_get(l, "old", &missing));
    assert_true(has_msg(DIAG_ERROR, path, 0, "built for scene API 999"));

    /* a crash in init: opened, stopped, said */
    put("scenes/boom.c", "#include \"scene.h\"\n#include <stdlib.h>\n"
                         "static int init(scene_ctx *c) { abort(); }\n"
                         "const scene_def scene_boom = { .init = init };\n");
    const scene_def *def = cscene_get(l, "boom", &missing);
    assert_non_null(def);
    scene_ctx c = { .name = "boom", .def = def };
    nmsgs = 0;
    assert_int_equal(def->init(&c), 0);
    assert_non_null(cscene_crashed(def));
    assert_non_null(strstr(cscene_crashed(def), "crashed in init (Aborted)"));
    def->draw(&c, 0.0f); /* stopped: does nothing */
    cscene_close(l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_draws_swaps_and_survives, setup, teardown),
        cmocka_unit_test_setup_teardown(test_reloads_stay_flat, setup, teardown),
        cmocka_unit_test_setup_teardown(test_refusals, setup, teardown),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
