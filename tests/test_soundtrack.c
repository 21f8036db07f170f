/* test_soundtrack: the editor's song in memory (editor/soundtrack.c). A reload in the
 * background gives the samples a plain load gives; a broken save is reported at once and
 * changes nothing; the old samples stay readable while the new ones render; a second save
 * drops the first render; freeing waits for a render in flight. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "diag.h"
#include "soundtrack.h"

static char dir[64], path[96];
static int errors;

static void sink(void *user, diag_level level, const char *line)
{
    (void)user;
    (void)line;
    errors += level == DIAG_ERROR;
}

static void save(const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static const char *song_a = "tempo 120\nlength 2\ninstrument lead\n  osc saw\n  amp 0 0.2 0.5 0.1\n"
                            "pattern p\n  A3 C4 E4 A4 . . E4 .\narrange\n  0 lead p *4\n";
static const char *song_b = "tempo 120\nlength 3\ninstrument pad\n  osc triangle\n  amp 0.1 0.4 0.6 0.2\n"
                            "pattern p\n  E3:8 G3:8\narrange\n  0 pad p *6\n";

/* polls until the background render is done (a render of seconds of music takes a
 * fraction of one; the limit only keeps a broken build from hanging) */
static void wait_ready(soundtrack *st)
{
    struct timespec tick = { 0, 10000000 };
    for (int i = 0; i < 3000 && !soundtrack_ready(st); i++)
        nanosleep(&tick, NULL);
    assert_true(soundtrack_ready(st));
}

static void test_async_equals_load(void **state)
{
    (void)state;
    soundtrack a, ref;
    save(song_a);
    assert_int_equal(soundtrack_load(&a, path), 0);
    save(song_b);
    assert_int_equal(soundtrack_load(&ref, path), 0);
    assert_int_equal(soundtrack_reload_async(&a, path), 0);
    /* until the swap, the old song is what there is */
    assert_int_not_equal(a.frames, ref.frames);
    wait_ready(&a);
    assert_int_equal(soundtrack_swap(&a), 1);
    assert_int_equal(a.frames, ref.frames);
    assert_memory_equal(a.samples, ref.samples, sizeof(float) * 2 * (size_t)ref.frames);
    assert_int_equal(soundtrack_swap(&a), 0); /* nothing more to put */
    soundtrack_free(&a);
    soundtrack_free(&ref);
}

static void test_broken_save_changes_nothing(void **state)
{
    (void)state;
    soundtrack a;
    save(song_a);
    assert_int_equal(soundtrack_load(&a, path), 0);
    int frames = a.frames;
    float first = a.samples[2 * 1000];
    errors = 0;
    save("tempo 120\nlength 2\npattern p\n  A3 C4\narrange\n  0 nosuch p\n");
    assert_true(soundtrack_reload_async(&a, path) > 0);
    assert_true(errors > 0);
    assert_false(soundtrack_ready(&a));
    assert_int_equal(soundtrack_swap(&a), 0);
    assert_int_equal(a.frames, frames);
    assert_true(a.samples[2 * 1000] == first);
    soundtrack_free(&a);
}

static void test_second_save_wins(void **state)
{
    (void)state;
    soundtrack a, ref;
    save(song_a);
    assert_int_equal(soundtrack_load(&ref, path), 0);
    assert_int_equal(soundtrack_load(&a, path), 0);
    save(song_b);
    assert_int_equal(soundtrack_reload_async(&a, path), 0);
    save(song_a); /* saved again before the first render is done: that one is dropped */
    assert_int_equal(soundtrack_reload_async(&a, path), 0);
    wait_ready(&a);
    assert_int_equal(soundtrack_swap(&a), 1);
    assert_int_equal(a.frames, ref.frames);
    assert_memory_equal(a.samples, ref.samples, sizeof(float) * 2 * (size_t)ref.frames);
    soundtrack_free(&a);
    soundtrack_free(&ref);
}

static void test_free_with_render_in_flight(void **state)
{
    (void)state;
    soundtrack a;
    save(song_a);
    assert_int_equal(soundtrack_load(&a, path), 0);
    save(song_b);
    assert_int_equal(soundtrack_reload_async(&a, path), 0);
    soundtrack_free(&a); /* waits for the thread and frees its buffers (ASan: no leak) */
    assert_null(a.samples);
    assert_null(a.job);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/hl_soundtrack_XXXXXX");
    if (!mkdtemp(dir))
        return 1;
    snprintf(path, sizeof path, "%s/song.txt", dir);
    diag_set_sink(sink, NULL);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_async_equals_load),
        cmocka_unit_test(test_broken_save_changes_nothing),
        cmocka_unit_test(test_second_save_wins),
        cmocka_unit_test(test_free_with_render_in_flight),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    unlink(path);
    rmdir(dir);
    return rc;
}
