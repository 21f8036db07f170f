/* test_song: the song text parser (engine/song.c) and the binary form: every construct of
 * docs/song.md read into the expected notes, places and parameter bytes; each kind of bad
 * input reported at its file and line, with the last good song kept; the binary form read back
 * to the same song, and truncated or corrupt binaries refused. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "song.h"
#include "synth.h"
#include "diag.h"
#include "hlmath.h"
#include "text/song_text.h"

#define MAX_MSGS 128
static char msgs[MAX_MSGS][600];
static int nmsgs, nwarn;

static void record(void *user, diag_level level, const char *line)
{
    (void)user;
    if (level == DIAG_WARNING)
        nwarn++;
    if (nmsgs < MAX_MSGS)
        snprintf(msgs[nmsgs], sizeof msgs[0], "%s", line);
    nmsgs++;
}

static int setup(void **state)
{
    (void)state;
    nmsgs = nwarn = 0;
    diag_set_sink(record, NULL);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    diag_set_sink(NULL, NULL);
    return 0;
}

static int has_msg(const char *a, const char *b)
{
    for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
        if (strstr(msgs[i], a) && (!b || strstr(msgs[i], b)))
            return 1;
    return 0;
}

static song s, s2;

static int parse(const char *text) { return song_parse(&s, "t.song", text, strlen(text)); }

static void test_demo_song(void **state)
{
    (void)state;
    assert_int_equal(song_load_file(&s, "scenes/song.txt"), 0);
    assert_int_equal(s.tempo, 120);
    assert_int_equal(s.bars, 96);
    assert_true(m_abs((float)song_length_seconds(&s) - 192.0f) < 1e-6f);
    assert_true(s.ninstr >= 8);
    assert_true(song_find_instr(&s, "kick") >= 0);
}

static const char *features =
    "# every construct of the format\n"
    "tempo 100\n"
    "beats 3\n"
    "steps 12\n"
    "instrument a\n"
    "  osc square 2 20 0.5   ; wave unison detune spread\n"
    "  amp 0.1 0.2 0.5 0.3\n"
    "  cutoff 900 reso 0.25\n"
    "  gain -6\n"
    "instrument b like a\n"
    "  gain off\n"
    "pattern p\n"
    "  C4 _ _ . E4:2@90 x X . . . . | F#3+A3+C4:3 Bb2\n"
    "  @1 G4:2\n"
    "pattern q 6\n"
    "  D5\n"
    "master\n"
    "  delay 4 0.5\n"
    "arrange\n"
    "  0 a p *2 +2\n"
    "  1:6 b q -12\n"
    "  2 a cutoff=400 gain=-10\n"
    "  4 a cutoff=1600\n"
    "  3 master gain=-3\n";

static void test_features(void **state)
{
    (void)state;
    assert_int_equal(parse(features), 0);
    assert_int_equal(nwarn, 0);
    assert_int_equal(s.tempo, 100);
    assert_int_equal(s.beats, 3);
    assert_int_equal(s.steps, 12);
    assert_int_equal(s.ninstr, 2);
    assert_int_equal(s.bars, 4); /* p placed twice: 2 x 2 bars */
    assert_true(m_abs((float)song_length_seconds(&s) - 7.2f) < 1e-5f);

    /* instrument a: units rounded to the nearest byte */
    const uint8_t *a = s.param[0], *b = s.param[1];
    assert_int_equal(a[SP_WAVE], SYNTH_WAVE_SQUARE);
    assert_int_equal(a[SP_UNISON], 2);
    assert_true(m_abs(synth_param_value(SP_DETUNE, a[SP_DETUNE]) - 20.0f) < 0.2f);
    assert_true(m_abs(synth_param_value(SP_SPREAD, a[SP_SPREAD]) - 0.5f) < 0.002f);
    assert_true(m_abs(synth_param_value(SP_ATTACK, a[SP_ATTACK]) / 0.1f - 1.0f) < 0.02f);
    assert_true(m_abs(synth_param_value(SP_SUSTAIN, a[SP_SUSTAIN]) - 0.5f) < 0.002f);
    assert_true(m_abs(synth_param_value(SP_CUTOFF, a[SP_CUTOFF]) / 900.0f - 1.0f) < 0.014f);
    assert_true(m_abs(synth_param_value(SP_RESO, a[SP_RESO]) - 0.25f) < 0.002f);
    assert_int_equal(a[SP_GAIN], 180); /* 0.3 dB a byte from 200 = 0 dB */
    assert_true(m_abs(synth_param_value(SP_GAIN, a[SP_GAIN]) - 0.501187f) < 1e-3f);
    /* b is a copy of a but silent */
    assert_int_equal(b[SP_GAIN], 0);
    assert_int_equal(synth_param_value(SP_GAIN, 0), 0.0f);
    assert_memory_equal(a, b, SP_GAIN);
    assert_int_equal(s.param[SONG_MASTER][SP_DELAY_TIME], 4);
    assert_true(m_abs(synth_param_value(SP_FEEDBACK, s.param[SONG_MASTER][SP_FEEDBACK]) - 0.5f) < 0.003f);

    /* pattern p: 16 steps of lane rounded up to 2 bars, notes in time order (stable) */
    const song_pattern *p = &s.pattern[song_find_pattern(&s, "p")];
    assert_int_equal(p->steps, 24);
    assert_int_equal(p->count, 9);
    static const song_note want[9] = {
        { 0, 3, 60, 100 }, { 4, 2, 64, 90 }, { 6, 1, 60, 100 }, { 7, 1, 60, 127 }, { 12, 3, 54, 100 },
        { 12, 3, 57, 100 }, { 12, 3, 60, 100 }, { 12, 2, 67, 100 }, { 15, 1, 46, 100 },
    };
    for (int i = 0; i < 9; i++) {
        const song_note *n = &s.note[p->first + i];
        assert_int_equal(n->step, want[i].step);
        assert_int_equal(n->len, want[i].len);
        assert_int_equal(n->note, want[i].note);
        assert_int_equal(n->vel, want[i].vel);
    }
    assert_int_equal(s.pattern[song_find_pattern(&s, "q")].steps, 6);

    /* places in time order, automation grouped by (instr, param) then time */
    assert_int_equal(s.nplaces, 2);
    assert_int_equal(s.place[0].step, 0);
    assert_int_equal(s.place[0].repeat, 2);
    assert_int_equal(s.place[0].transpose, 2);
    assert_int_equal(s.place[1].step, 18);
    assert_int_equal(s.place[1].instr, 1);
    assert_int_equal(s.place[1].transpose, -12);
    assert_int_equal(s.nauto, 4);
    const song_auto *k = s.autom;
    assert_true(k[0].instr == 0 && k[0].param == SP_CUTOFF && k[0].step == 24);
    assert_true(k[1].instr == 0 && k[1].param == SP_CUTOFF && k[1].step == 48);
    assert_true(k[2].instr == 0 && k[2].param == SP_GAIN && k[2].step == 24);
    assert_true(k[3].instr == SONG_MASTER && k[3].param == SP_MASTER_GAIN && k[3].step == 36);
    assert_true(m_abs(synth_param_value(SP_CUTOFF, k[1].value) / 1600.0f - 1.0f) < 0.014f);
}

/* Each bad line alone in an otherwise good song: one error, at that line, saying what. */
static void test_errors(void **state)
{
    (void)state;
    static const struct { const char *line; const char *what; } cases[] = {
        { "  0 nope p", "unknown instrument 'nope'" },
        { "  0 a nope", "unknown pattern 'nope'" },
        { "  0 a p +70", "neither a repeat" },
        { "  0 a high +40", "out of range" },
        { "  0 a poly=3", "cannot be automated" },
        { "  0 a wobble=3", "unknown instrument parameter" },
        { "  0 master p", "plays no patterns" },
        { "  x a p", "is not a bar" },
        { "pattern bad 4\n  C4 D4 E4 F4 G4", "longer than its pattern" },
        { "pattern bad\n  C4 H4", "is not a note" },
        { "pattern bad\n  C10", "out of range" },
        { "pattern bad\n  G#9", "out of range" },
        { "pattern bad\n  _ C4", "holds a note" },
        { "pattern bad\n  C4@200", "bad velocity" },
        { "pattern bad\n  C4:0", "bad length" },
        { "pattern bad\n  C4+", "not a note" },
        { "pattern bad\n  @99 C4", "no start inside a pattern" },
        { "instrument c\n  wobble 3", "unknown instrument parameter 'wobble'" },
        { "instrument c\n  cutoff fast", "not a number" },
        { "instrument c\n  wave flute", "not a wave" },
        { "instrument c\n  unison 2.5", "whole number" },
        { "instrument c\n  cutoff", "needs a value" },
        { "instrument a", "defined twice" },
        { "pattern p", "defined twice" },
        { "instrument c like nobody", "unknown instrument 'nobody'" },
        { "instrument 9c", "bad name" },
        { "tempo 90", "belongs at the top" },
        { "master\n  wobble 1", "unknown master parameter" },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char text[512];
        /* the bad line goes last into its block: a new block for headers, arrange otherwise */
        int header = strncmp(cases[c].line, "  ", 2) != 0;
        snprintf(text, sizeof text,
                 "instrument a\n  osc saw\npattern p\n  C4 E4 G4\npattern high\n  C8\n%s%s\n",
                 header ? "arrange\n  0 a p\n" : "arrange\n  0 a p\n", cases[c].line);
        int line = 9; /* the case's first line */
        if (header && strchr(cases[c].line, '\n'))
            line = 10;
        nmsgs = 0;
        int errors = parse(text);
        char at[32];
        snprintf(at, sizeof at, "t.song:%d: error:", line);
        if (errors != 1 || !has_msg(at, cases[c].what))
            fail_msg("case '%s': %d errors, first message '%s', expected '%s ... %s'", cases[c].line, errors,
                     nmsgs ? msgs[0] : "", at, cases[c].what);
    }
}

static void test_bad_files(void **state)
{
    (void)state;
    assert_int_equal(song_parse(&s, "t.song", "", 0), 2); /* empty, and so nothing to play */
    assert_true(has_msg("t.song", "empty file"));

    /* binary garbage: errors on its lines, and after three such lines the rest is skipped */
    static const char garbage[] = "tempo 120\n\x01\x02\x03\n\x7f\x00\x10\n\x05\n\x06\npattern p\n";
    nmsgs = 0;
    int errors = song_parse(&s, "bin.song", garbage, sizeof garbage - 1);
    assert_true(errors >= 3);
    assert_true(has_msg("bin.song:2: error:", "binary"));
    assert_true(has_msg("bin.song:4: note:", "skipping"));
    assert_false(has_msg("bin.song:5:", NULL));

    /* the user's bytes quoted in a message are escaped, not echoed raw */
    nmsgs = 0;
    assert_true(parse("instrument a\n  osc w\xc3\xa9ird\xff\npattern p\n  C4\narrange\n  0 a p\n") >= 1);
    assert_true(has_msg("t.song:2: error:", "'w\\xc3\\xa9ird\\xff' is not a wave"));
    for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
        for (const unsigned char *c = (const unsigned char *)msgs[i]; *c; c++)
            assert_true(*c >= 32 && *c < 127);

    /* a flood of errors stops at 50 messages */
    char *flood = malloc(100 * 16);
    flood[0] = 0;
    strcat(flood, "instrument a\n");
    for (int i = 0; i < 90; i++)
        strcat(flood, "  wobble 1\n");
    nmsgs = 0;
    errors = parse(flood);
    free(flood);
    assert_true(errors > 50);
    assert_int_equal(nmsgs, 51);
    assert_true(has_msg("too many errors", NULL));

    /* nothing placed */
    nmsgs = 0;
    assert_int_equal(parse("instrument a\npattern p\n  C4\narrange\n"), 1);
    assert_true(has_msg("t.song:4: error:", "empty"));

    /* warnings are not errors: a clamped value, a bar line off the bar */
    nmsgs = nwarn = 0;
    assert_int_equal(parse("instrument a\n  gain 40\npattern p\n  C4 . | D4\narrange\n  0 a p\n"), 0);
    assert_int_equal(nwarn, 2);
    assert_true(has_msg("t.song:2: warning:", "clamped"));
    assert_true(has_msg("t.song:4: warning:", "bar line"));
}

static void test_reload_keeps_last_good(void **state)
{
    (void)state;
    static const char good[] = "instrument a\npattern p\n  C4 E4\narrange\n  0 a p\n";
    static const char good2[] = "instrument a\npattern p\n  D4\narrange\n  0 a p *3\n";
    static const char bad[] = "instrument a\npattern p\n  C4 E4\narrange\n  0 a nope\n";
    assert_int_equal(song_reload(&s, "t.song", good, sizeof good - 1), 0);
    s2 = s;
    assert_true(song_reload(&s, "t.song", bad, sizeof bad - 1) > 0);
    assert_memory_equal(&s, &s2, sizeof s);
    assert_true(song_reload(&s, "t.song", "\x01\x02", 2) > 0);
    assert_memory_equal(&s, &s2, sizeof s);
    assert_int_equal(song_reload(&s, "t.song", good2, sizeof good2 - 1), 0);
    assert_int_equal(s.place[0].repeat, 3);
    assert_int_equal(s.note[0].note, 62);
}

static void same_song(const song *a, const song *b)
{
    assert_int_equal(a->tempo, b->tempo);
    assert_int_equal(a->beats, b->beats);
    assert_int_equal(a->steps, b->steps);
    assert_int_equal(a->bars, b->bars);
    assert_int_equal(a->ninstr, b->ninstr);
    assert_int_equal(a->npatterns, b->npatterns);
    assert_int_equal(a->nnotes, b->nnotes);
    assert_int_equal(a->nplaces, b->nplaces);
    assert_int_equal(a->nauto, b->nauto);
    assert_memory_equal(a->param, b->param, sizeof a->param);
    assert_memory_equal(a->pattern, b->pattern, sizeof a->pattern[0] * (size_t)a->npatterns);
    assert_memory_equal(a->note, b->note, sizeof a->note[0] * (size_t)a->nnotes);
    assert_memory_equal(a->place, b->place, sizeof a->place[0] * (size_t)a->nplaces);
    assert_memory_equal(a->autom, b->autom, sizeof a->autom[0] * (size_t)a->nauto);
}

static void test_binary(void **state)
{
    (void)state;
    static uint8_t bin[16384];
    const char *texts[2] = { NULL, features };
    for (int t = 0; t < 2; t++) {
        if (t == 0)
            assert_int_equal(song_load_file(&s, "scenes/song.txt"), 0);
        else
            assert_int_equal(parse(texts[t]), 0);
        size_t n = song_to_binary(&s, bin, sizeof bin);
        assert_true(n > 11 && n < sizeof bin);
        /* too small a buffer: the size needed, nothing written */
        memset(bin + 4000, 0xaa, 16);
        uint8_t small[8] = { 0 };
        assert_int_equal(song_to_binary(&s, small, sizeof small), n);
        assert_int_equal(small[0], 0);
        assert_int_equal(song_from_binary(&s2, bin, n), 0);
        same_song(&s, &s2);
        /* every truncation is refused, and so is a byte too many */
        for (size_t k = 0; k < n; k++)
            assert_int_equal(song_from_binary(&s2, bin, k), -1);
        bin[n] = 0;
        assert_int_equal(song_from_binary(&s2, bin, n + 1), -1);
        /* counts past the limits, indices past the counts */
        uint8_t save = bin[5];
        bin[5] = SONG_MAX_INSTR + 1;
        assert_int_equal(song_from_binary(&s2, bin, n), -1);
        bin[5] = save;
        bin[0] = 0; /* tempo 0 */
        assert_int_equal(song_from_binary(&s2, bin, n), -1);
    }
    /* random bytes never crash the reader (the sanitizer build watches) */
    uint32_t x = 1;
    for (int i = 0; i < 2000; i++) {
        for (int k = 0; k < 256; k++) {
            x = x * 1664525u + 1013904223u;
            bin[k] = (uint8_t)(x >> 24);
        }
        (void)song_from_binary(&s2, bin, 1 + i % 256);
    }
}

/* The nearest byte: no other byte's value is closer to what was written. */
static void test_nearest_byte(void **state)
{
    (void)state;
    static const struct { const char *name; song_param p; float x; } cases[] = {
        { "cutoff", SP_CUTOFF, 333.0f }, { "cutoff", SP_CUTOFF, 12345.0f }, { "decay", SP_DECAY, 0.37f },
        { "release", SP_RELEASE, 4.2f }, { "detune", SP_DETUNE, 13.0f },   { "pan", SP_PAN, -0.3f },
        { "envcut", SP_ENVCUT, 2.3f },   { "lforate", SP_LFORATE, 5.5f },  { "envpitch", SP_ENVPITCH, -7.0f },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char text[256];
        snprintf(text, sizeof text, "instrument a\n  %s %g\npattern p\n  C4\narrange\n  0 a p\n", cases[c].name,
                 (double)cases[c].x);
        assert_int_equal(parse(text), 0);
        int b = s.param[0][cases[c].p];
        float d = m_abs(synth_param_value(cases[c].p, (float)b) - cases[c].x);
        for (int o = 0; o < 256; o++)
            assert_true(m_abs(synth_param_value(cases[c].p, (float)o) - cases[c].x) >= d);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_demo_song, setup, teardown),
        cmocka_unit_test_setup_teardown(test_features, setup, teardown),
        cmocka_unit_test_setup_teardown(test_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_bad_files, setup, teardown),
        cmocka_unit_test_setup_teardown(test_reload_keeps_last_good, setup, teardown),
        cmocka_unit_test_setup_teardown(test_binary, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nearest_byte, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
