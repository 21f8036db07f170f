/* test_soundtrack: the editor's song in memory (editor/sound/soundtrack.c). A reload in the
 * background gives the samples a plain load gives; a broken save is reported at once and
 * changes nothing; the old samples stay readable while the new ones render; a second save
 * drops the first render; freeing waits for a render in flight; the waveform's level table
 * holds the loudness of every range. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "diag.h"
#include "sound/soundtrack.h"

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

/* saves text and loads it, as the editor does at start */
static void load(soundtrack *st, const char *text)
{
    save(text);
    assert_int_equal(soundtrack_load(st, path), 0);
}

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
    load(&a, song_a);
    load(&ref, song_b);
    assert_int_equal(soundtrack_reload_async(&a, path), 0);
    /* until the swap, the old song is what there is */
    assert_int_not_equal(a.frames, ref.frames);
    wait_ready(&a);
    assert_int_equal(soundtrack_swap(&a), 1);
    assert_int_equal(a.frames, ref.frames);
    assert_memory_equal(a.samples, ref.samples, sizeof(float) * 2 * (size_t)ref.frames);
    assert_int_equal(a.nlevels, ref.nlevels); /* the waveform came with it */
    assert_memory_equal(a.levels, ref.levels, (size_t)ref.nlevels);
    assert_int_equal(soundtrack_swap(&a), 0); /* nothing more to put */
    soundtrack_free(&a);
    soundtrack_free(&ref);
}

/* the timeline's waveform: each entry of the level table is the RMS of its frames in dB, and
 * a range's level the loudest entry in it */
static void test_levels(void **state)
{
    (void)state;
    soundtrack a;
    load(&a, song_a);
    assert_int_equal(a.nlevels, (a.frames + SOUNDTRACK_LEVEL_FRAMES - 1) / SOUNDTRACK_LEVEL_FRAMES);
    int loud = 0, quiet = 255;
    for (int i = 0; i < a.nlevels; i++) {
        double sum = 0;
        int n = 0;
        for (int f = i * SOUNDTRACK_LEVEL_FRAMES; f < (i + 1) * SOUNDTRACK_LEVEL_FRAMES && f < a.frames; f++, n++)
            sum += (double)a.samples[2 * f] * a.samples[2 * f] + (double)a.samples[2 * f + 1] * a.samples[2 * f + 1];
        double db = sum > 0 ? 10 * log10(sum / (2.0 * n)) : -100;
        assert_true(fabs(a.levels[i] - (db + 60) * 255 / 60) <= 0.5 + 1e-9 || (db <= -60 && a.levels[i] == 0));
        loud = a.levels[i] > loud ? a.levels[i] : loud;
        quiet = a.levels[i] < quiet ? a.levels[i] : quiet;
    }
    assert_true(loud > quiet); /* notes and the gaps between them */
    double len = soundtrack_seconds(&a);
    for (int k = 0; k < 50; k++) {
        double t0 = len * k / 50.0, t1 = t0 + len / 50.0;
        int e0 = (int)(t0 * 44100 / SOUNDTRACK_LEVEL_FRAMES), e1 = (int)(t1 * 44100 / SOUNDTRACK_LEVEL_FRAMES), m = 0;
        for (int i = e0; i < e1 && i < a.nlevels; i++)
            m = a.levels[i] > m ? a.levels[i] : m;
        assert_true(soundtrack_level(&a, t0, t1) == (float)m / 255.0f);
    }
    assert_true(soundtrack_level(&a, 0, len) == (float)loud / 255.0f);
    assert_true(soundtrack_level(&a, len + 1, len + 2) == 0.0f); /* after the song */
    assert_true(soundtrack_level(&a, -2, -1) == 0.0f);          /* before it */
    assert_true(soundtrack_level(&a, 1, 1) == 0.0f);            /* an empty range */
    assert_true(soundtrack_level(&a, 0, 1e300) == soundtrack_level(&a, 0, len));
    soundtrack empty = { 0 };
    assert_true(soundtrack_level(&empty, 0, 1) == 0.0f);
    soundtrack_free(&a);
}

static void test_broken_save_changes_nothing(void **state)
{
    (void)state;
    soundtrack a;
    load(&a, song_a);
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
    load(&a, song_a);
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
        cmocka_unit_test(test_levels),
        cmocka_unit_test(test_broken_save_changes_nothing),
        cmocka_unit_test(test_second_save_wins),
        cmocka_unit_test(test_free_with_render_in_flight),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    unlink(path);
    rmdir(dir);
    return rc;
}
