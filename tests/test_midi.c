/* test_midi: MIDI import (editor/sound/midi_import.c). The test writes a small Standard MIDI File
 * byte by byte (format 1: a tempo track, a bass line, chords, drums), imports it, parses the
 * text, plays the arrangement out by hand and finds every MIDI note there, quantised to 16ths,
 * on the instrument its channel (or drum key) maps to. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "sound/midi_import.h"
#include "song.h"
#include "diag.h"
#include "text/song_text.h"

/* ---- a tiny SMF writer ---- */

typedef struct ev { int tick; uint8_t b[3]; int n; } ev;
typedef struct buf { uint8_t d[8192]; int n; } buf;

static void put(buf *b, int x) { b->d[b->n++] = (uint8_t)x; }
static void put32(buf *b, uint32_t x) { put(b, x >> 24), put(b, x >> 16 & 255), put(b, x >> 8 & 255), put(b, x & 255); }
static void vlq(buf *b, uint32_t x)
{
    uint8_t t[5];
    int n = 0;
    do
        t[n++] = x & 127;
    while (x >>= 7);
    while (n--)
        put(b, t[n] | (n ? 128 : 0));
}

static int cmp_ev(const void *a, const void *b) { return ((const ev *)a)->tick - ((const ev *)b)->tick; }

/* a track chunk: the events sorted by time (stable enough: offs are added before ons) */
static void track(buf *f, ev *e, int n, const uint8_t *meta, int nmeta)
{
    buf t = { .n = 0 };
    for (int i = 0; i < nmeta; i++)
        put(&t, meta[i]);
    if (n)
        qsort(e, (size_t)n, sizeof *e, cmp_ev);
    int now = 0;
    for (int i = 0; i < n; i++) {
        vlq(&t, (uint32_t)(e[i].tick - now));
        now = e[i].tick;
        for (int k = 0; k < e[i].n; k++)
            put(&t, e[i].b[k]);
    }
    const uint8_t eot[4] = { 0, 0xff, 0x2f, 0 };
    for (int i = 0; i < 4; i++)
        put(&t, eot[i]);
    memcpy(f->d + f->n, "MTrk", 4);
    f->n += 4;
    put32(f, (uint32_t)t.n);
    memcpy(f->d + f->n, t.d, (size_t)t.n);
    f->n += t.n;
}

typedef struct want { const char *instr; int step, pitch, len, vel; } want;

#define PPQN 96
static ev evs[256];
static int nev;
static want wants[128];
static int nwant;

/* a note: its MIDI events, and what the song should hold (16th = PPQN / 4 ticks) */
static void note(int ch, int key, int tick, int dur, int vel, const char *instr, int pitch)
{
    evs[nev++] = (ev){ tick + dur, { (uint8_t)(0x80 | ch), (uint8_t)key, 0 }, 3 };
    evs[nev++] = (ev){ tick, { (uint8_t)(0x90 | ch), (uint8_t)key, (uint8_t)vel }, 3 };
    wants[nwant++] = (want){ instr, tick / (PPQN / 4), pitch, dur / (PPQN / 4) ? dur / (PPQN / 4) : 1, vel };
}

static char mid_path[64], txt_path[64];

static void write_mid(void)
{
    buf f = { .n = 0 };
    memcpy(f.d, "MThd", 4);
    f.n = 4;
    put32(&f, 6);
    put(&f, 0), put(&f, 1), put(&f, 0), put(&f, 4), put(&f, 0), put(&f, PPQN);
    /* tempo 500000 us a quarter = 120 bpm; 4/4 */
    const uint8_t meta[] = { 0, 0xff, 0x51, 3, 0x07, 0xa1, 0x20, 0, 0xff, 0x58, 4, 4, 2, 24, 8 };
    track(&f, NULL, 0, meta, sizeof meta);
    nev = nwant = 0;
    /* channel 1, program 33 (a bass): the same bar twice */
    evs[nev++] = (ev){ 0, { 0xc0, 33, 0 }, 2 };
    for (int bar = 0; bar < 2; bar++) {
        int t = bar * 4 * PPQN;
        note(0, 45, t, 48, 100, "ch1_bass", 45);
        note(0, 48, t + 96, 96, 90, "ch1_bass", 48);
        note(0, 52, t + 192, 24, 100, "ch1_bass", 52);
        note(0, 57, t + 288, 72, 110, "ch1_bass", 57);
    }
    track(&f, evs, nev, NULL, 0);
    /* channel 2, no program (piano): a held chord in bar 2, then a note a 16th late */
    nev = 0;
    note(1, 60, 8 * PPQN, 4 * PPQN, 80, "ch2_keys", 60);
    note(1, 64, 8 * PPQN, 4 * PPQN, 80, "ch2_keys", 64);
    note(1, 67, 8 * PPQN, 4 * PPQN, 80, "ch2_keys", 67);
    note(1, 72, 8 * PPQN + 24, 48, 100, "ch2_keys", 72);
    track(&f, evs, nev, NULL, 0);
    /* channel 10: drums over three bars */
    nev = 0;
    for (int q = 0; q < 12; q++) {
        note(9, 36, q * PPQN, 24, 100, "kick", 60);
        if (q % 2)
            note(9, 38, q * PPQN, 24, 100, "snare", 60);
        note(9, 42, q * PPQN + 48, 12, 70, "hat", 60);
    }
    track(&f, evs, nev, NULL, 0);
    FILE *fp = fopen(mid_path, "wb");
    assert_non_null(fp);
    fwrite(f.d, 1, (size_t)f.n, fp);
    fclose(fp);
}

static char msgs[4096];
static void record(void *user, diag_level level, const char *line)
{
    (void)user;
    (void)level;
    strncat(msgs, line, sizeof msgs - strlen(msgs) - 2);
    strcat(msgs, "\n");
}

static int setup(void **state)
{
    (void)state;
    snprintf(mid_path, sizeof mid_path, "/tmp/hl_test_midi_%d.mid", (int)getpid());
    snprintf(txt_path, sizeof txt_path, "/tmp/hl_test_midi_%d.txt", (int)getpid());
    msgs[0] = 0;
    diag_set_sink(record, NULL);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    remove(mid_path);
    remove(txt_path);
    diag_set_sink(NULL, NULL);
    return 0;
}

static void test_import(void **state)
{
    (void)state;
    write_mid();
    FILE *out = fopen(txt_path, "w");
    assert_non_null(out);
    assert_int_equal(midi_import(mid_path, out), 0);
    fclose(out);
    static song s;
    int errors = song_load_file(&s, txt_path);
    if (errors)
        fprintf(stderr, "%s", msgs);
    assert_int_equal(errors, 0);
    assert_int_equal(s.tempo, 120);
    assert_int_equal(s.beats, 4);
    assert_int_equal(s.steps, 16);
    assert_int_equal(s.bars, 3);
    const char *names[] = { "ch1_bass", "ch2_keys", "kick", "snare", "hat" };
    for (int i = 0; i < 5; i++)
        assert_true(song_find_instr(&s, names[i]) >= 0);
    assert_int_equal(s.ninstr, 5);

    /* play the arrangement out and find each wanted note exactly once */
    int found[128] = { 0 }, played = 0;
    for (int p = 0; p < s.nplaces; p++) {
        const song_place *pl = &s.place[p];
        const song_pattern *pt = &s.pattern[pl->pattern];
        for (int r = 0; r < pl->repeat; r++)
            for (int j = 0; j < pt->count; j++) {
                const song_note *n = &s.note[pt->first + j];
                int step = pl->step + r * pt->steps + n->step, hit = 0;
                played++;
                for (int w = 0; w < nwant && !hit; w++)
                    if (!found[w] && !strcmp(wants[w].instr, s.instr_name[pl->instr]) && wants[w].step == step &&
                        wants[w].pitch == n->note + pl->transpose && wants[w].len == n->len &&
                        wants[w].vel == n->vel)
                        found[w] = hit = 1;
                if (!hit)
                    fail_msg("unexpected note %d at step %d on %s", n->note, step, s.instr_name[pl->instr]);
            }
    }
    assert_int_equal(played, nwant);
    for (int w = 0; w < nwant; w++)
        assert_true(found[w]);

    /* the bass bar repeats: one pattern placed twice */
    int bass = song_find_instr(&s, "ch1_bass"), bass_places = 0;
    for (int p = 0; p < s.nplaces; p++)
        if (s.place[p].instr == bass) {
            bass_places++;
            assert_int_equal(s.place[p].repeat, 2);
        }
    assert_int_equal(bass_places, 1);
    /* the chord needs three voices */
    int keys = song_find_instr(&s, "ch2_keys");
    assert_true(s.param[keys][SP_POLY] >= 3);
}

static void test_not_midi(void **state)
{
    (void)state;
    FILE *fp = fopen(mid_path, "wb");
    assert_non_null(fp);
    fputs("MThd but not really a MIDI file", fp);
    fclose(fp);
    FILE *out = fopen(txt_path, "w");
    assert_int_equal(midi_import(mid_path, out), 1);
    fclose(out);
    assert_non_null(strstr(msgs, mid_path));
    assert_non_null(strstr(msgs, "error:"));
    msgs[0] = 0;
    out = fopen(txt_path, "w");
    assert_int_equal(midi_import("/nonexistent/song.mid", out), 1);
    fclose(out);
    assert_non_null(strstr(msgs, "/nonexistent/song.mid"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_import, setup, teardown),
        cmocka_unit_test_setup_teardown(test_not_midi, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
