/* test_midi: MIDI import (editor/sound/midi_import.c). Files written byte by byte (a tempo track,
 * a bass line, chords, drums; running status; a big file for the import's cost) and with libsmf, a
 * writer other than hotloop's (notes across bar lines, overlapping notes, tempo and time-signature
 * changes, many tracks on one channel, format 0, drums), each imported and parsed with no errors,
 * the notes played out by hand where their count and timing matter; broken files (a chunk longer
 * than the file, a header claiming 65,535 tracks, a few hundred random mutations of the good
 * files) refused with a message or imported into a song that parses, never a crash. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <time.h>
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

/* ---- files written with libsmf (its header needs glib's include path, which this test's build
 * does not have: the few calls used, declared as libsmf 1.3 declares them) ---- */

typedef struct smf_struct smf_t;
typedef struct smf_track_struct smf_track_t;
typedef struct smf_event_struct smf_event_t;
smf_t *smf_new(void);
void smf_delete(smf_t *smf);
int smf_set_format(smf_t *smf, int format);
int smf_set_ppqn(smf_t *smf, int ppqn);
void smf_add_track(smf_t *smf, smf_track_t *track);
smf_track_t *smf_track_new(void);
void smf_track_add_event_pulses(smf_track_t *track, smf_event_t *event, int pulses);
smf_event_t *smf_event_new_from_pointer(void *midi_data, int len);
smf_event_t *smf_event_new_from_bytes(int first_byte, int second_byte, int third_byte);
int smf_save(smf_t *smf, const char *file_name);

static smf_t *lsmf;

static smf_track_t *ltrack(void)
{
    smf_track_t *t = smf_track_new();
    assert_non_null(t);
    smf_add_track(lsmf, t);
    return t;
}

static void lnew(int ppqn) { lsmf = smf_new(), assert_non_null(lsmf), assert_int_equal(smf_set_ppqn(lsmf, ppqn), 0); }

static void lmeta(smf_track_t *t, int tick, int type, const uint8_t *d, int n)
{
    uint8_t b[16] = { 0xff, (uint8_t)type, (uint8_t)n };
    memcpy(b + 3, d, (size_t)n);
    smf_track_add_event_pulses(t, smf_event_new_from_pointer(b, n + 3), tick);
}

static void ltempo(smf_track_t *t, int tick, int bpm)
{
    uint32_t us = 60000000u / (uint32_t)bpm;
    const uint8_t d[3] = { (uint8_t)(us >> 16), (uint8_t)(us >> 8), (uint8_t)us };
    lmeta(t, tick, 0x51, d, 3);
}

static void lsig(smf_track_t *t, int tick, int num, int dexp)
{
    const uint8_t d[4] = { (uint8_t)num, (uint8_t)dexp, 24, 8 };
    lmeta(t, tick, 0x58, d, 4);
}

static void lnote(smf_track_t *t, int ch, int key, int tick, int dur, int vel)
{
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0x90 | ch, key, vel), tick);
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0x80 | ch, key, 0), tick + dur);
}

static void lsave(void)
{
    assert_int_equal(smf_save(lsmf, mid_path), 0);
    smf_delete(lsmf);
    lsmf = NULL;
}

/* imports mid_path and parses the text: the import's errors (0: the song parsed with none) */
static int import_parse(song *s)
{
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    assert_non_null(mem);
    int errors = midi_import(mid_path, mem);
    fclose(mem);
    if (!errors) {
        int perr = song_parse(s, "song.txt", text, len);
        if (perr)
            fprintf(stderr, "%s\n--- the song ---\n%.3000s\n", msgs, text);
        assert_int_equal(perr, 0);
    } else {
        assert_non_null(strstr(msgs, "error:"));
    }
    free(text);
    return errors;
}

/* the arrangement played out: notes (instrument, step, pitch, length), in no particular order */
typedef struct played { int instr, step, pitch, len; } played;
static played out_notes[SONG_MAX_EVENTS];

static int play_out(const song *s)
{
    int n = 0;
    for (int p = 0; p < s->nplaces; p++) {
        const song_place *pl = &s->place[p];
        const song_pattern *pt = &s->pattern[pl->pattern];
        for (int r = 0; r < pl->repeat; r++)
            for (int j = 0; j < pt->count; j++) {
                const song_note *nt = &s->note[pt->first + j];
                assert_true(n < SONG_MAX_EVENTS);
                out_notes[n++] = (played){ pl->instr, pl->step + r * pt->steps + nt->step, nt->note + pl->transpose,
                                           nt->len };
            }
    }
    return n;
}

static int has_note(int n, int instr, int step, int pitch, int len)
{
    for (int i = 0; i < n; i++)
        if (out_notes[i].instr == instr && out_notes[i].step == step && out_notes[i].pitch == pitch &&
            (len < 0 || out_notes[i].len == len))
            return 1;
    return 0;
}

static song song_a;

/* a General MIDI file whose notes ring past bar lines: each keeps its whole length */
static void test_across_bars(void **state)
{
    (void)state;
    lnew(96);
    smf_track_t *t = ltrack();
    ltempo(t, 0, 120);
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0xc0, 48, -1), 0); /* strings: a pad */
    for (int bar = 0; bar < 12; bar++) /* 20 steps from step 8 of each bar: past the next bar line */
        lnote(t, 0, 60 + bar % 5, bar * 384 + 192, 480, 100);
    lnote(t, 0, 40, 0, 384 * 30, 90); /* one note of 30 bars: longer than any pattern */
    lsave();
    assert_int_equal(import_parse(&song_a), 0);
    int n = play_out(&song_a), pad = song_find_instr(&song_a, "ch1_pad");
    assert_true(pad >= 0);
    assert_int_equal(n, 13);
    for (int bar = 0; bar < 12; bar++)
        assert_true(has_note(n, pad, bar * 16 + 8, 60 + bar % 5, 20));
    assert_true(has_note(n, pad, 0, 40, -1));
    assert_true(song_a.bars >= 13);
    assert_non_null(strstr(msgs, "cut"));
}

/* overlapping notes: chords over each other, one key struck again while it sounds, doubles */
static void test_overlaps(void **state)
{
    (void)state;
    lnew(96);
    smf_track_t *t = ltrack();
    lnote(t, 0, 60, 0, 384, 100);  /* a bar of C4 */
    lnote(t, 0, 64, 96, 384, 100); /* E4 over it, into bar 2 */
    lnote(t, 0, 67, 192, 96, 100);
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0x90, 72, 100), 384); /* C5 ... */
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0x90, 72, 90), 480);  /* ... again */
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0x80, 72, 0), 576);
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0x80, 72, 0), 672);
    lnote(t, 0, 48, 768, 96, 100);
    lnote(t, 0, 48, 770, 96, 80); /* the same key a tick later: one note */
    lsave();
    assert_int_equal(import_parse(&song_a), 0);
    int n = play_out(&song_a), k = song_find_instr(&song_a, "ch1_keys");
    assert_int_equal(n, 6);
    assert_true(has_note(n, k, 0, 60, 16));
    assert_true(has_note(n, k, 4, 64, 16));
    assert_true(has_note(n, k, 8, 67, 4));
    assert_true(has_note(n, k, 16, 72, 4)); /* ended where it was struck again */
    assert_true(has_note(n, k, 20, 72, 4));
    assert_true(has_note(n, k, 32, 48, 4));
    assert_true(song_a.param[k][SP_POLY] >= 2);
    assert_non_null(strstr(msgs, "struck while the same key sounded"));
}

/* tempo and time-signature changes: the first of each is kept, the rest said */
static void test_tempo_changes(void **state)
{
    (void)state;
    lnew(480);
    smf_track_t *t = ltrack(), *u = ltrack();
    ltempo(t, 0, 100);
    lsig(t, 0, 3, 2);
    ltempo(t, 1440 * 4, 140);
    lsig(t, 1440 * 8, 4, 2);
    ltempo(t, 1440 * 8 + 7, 31);
    for (int q = 0; q < 48; q++)
        lnote(u, 1, 50 + q % 12, q * 480, 470, 100); /* quarters, a little short: quantised */
    lsave();
    assert_int_equal(import_parse(&song_a), 0);
    assert_int_equal(song_a.tempo, 100);
    assert_int_equal(song_a.beats, 3);
    assert_int_equal(song_a.steps, 12);
    int n = play_out(&song_a), in = song_find_instr(&song_a, "ch2_keys");
    assert_int_equal(n, 48);
    for (int q = 0; q < 48; q++)
        assert_true(has_note(n, in, q * 4, 50 + q % 12, 4));
    assert_non_null(strstr(msgs, "tempo changes are not kept"));
    assert_non_null(strstr(msgs, "time signature change is not kept"));
    assert_non_null(strstr(msgs, "grid"));
}

/* running status: note-ons and offs (as velocity 0) with one status byte for all */
static void test_running_status(void **state)
{
    (void)state;
    buf f = { .n = 0 }, t = { .n = 0 };
    memcpy(f.d, "MThd", 4);
    f.n = 4;
    put32(&f, 6);
    put(&f, 0), put(&f, 0), put(&f, 0), put(&f, 1), put(&f, 0), put(&f, PPQN);
    put(&t, 0), put(&t, 0x92);
    for (int i = 0; i < 32; i++) {
        if (i)
            vlq(&t, 0);
        put(&t, 40 + i), put(&t, 100); /* on */
        vlq(&t, PPQN / 2);
        put(&t, 40 + i), put(&t, 0); /* off: velocity 0, same status */
    }
    put(&t, 0), put(&t, 0xff), put(&t, 0x2f), put(&t, 0);
    memcpy(f.d + f.n, "MTrk", 4);
    f.n += 4;
    put32(&f, (uint32_t)t.n);
    memcpy(f.d + f.n, t.d, (size_t)t.n);
    f.n += t.n;
    FILE *fp = fopen(mid_path, "wb");
    assert_non_null(fp);
    fwrite(f.d, 1, (size_t)f.n, fp);
    fclose(fp);
    assert_int_equal(import_parse(&song_a), 0);
    int n = play_out(&song_a), in = song_find_instr(&song_a, "ch3_keys");
    assert_int_equal(n, 32);
    for (int i = 0; i < 32; i++)
        assert_true(has_note(n, in, i * 2, 40 + i, 2));
}

/* eight tracks on one channel, each its own voice in unison and apart: all notes kept */
static void test_one_channel_many_tracks(void **state)
{
    (void)state;
    lnew(96);
    for (int k = 0; k < 8; k++) {
        smf_track_t *t = ltrack();
        for (int i = 0; i < 16; i++)
            lnote(t, 4, 48 + k * 3, i * 96 + (k % 2) * 24, k < 4 ? 96 : 48, 100);
    }
    lsave();
    assert_int_equal(import_parse(&song_a), 0);
    int n = play_out(&song_a), in = song_find_instr(&song_a, "ch5_keys");
    assert_int_equal(song_a.ninstr, 1);
    assert_int_equal(n, 8 * 16);
    for (int k = 0; k < 8; k++)
        for (int i = 0; i < 16; i++)
            assert_true(has_note(n, in, i * 4 + (k % 2), 48 + k * 3, k < 4 ? 4 : 2));
}

/* format 0: one track with every channel, drums on channel 10 among them */
static void test_format0_drums(void **state)
{
    (void)state;
    lnew(192);
    assert_int_equal(smf_set_format(lsmf, 0), 0);
    smf_track_t *t = ltrack();
    ltempo(t, 0, 128);
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0xc1, 38, -1), 0); /* synth bass */
    smf_track_add_event_pulses(t, smf_event_new_from_bytes(0xb0, 7, 100), 0);  /* a controller */
    static const int keys[] = { 36, 38, 42, 46, 49, 45, 35, 40 };
    for (int i = 0; i < 64; i++) {
        lnote(t, 9, keys[i % 8], i * 96, 48, 100);
        if (i % 4 == 0)
            lnote(t, 1, 36 + i % 7, i * 96, 180, 110);
    }
    lsave();
    assert_int_equal(import_parse(&song_a), 0);
    assert_int_equal(song_a.tempo, 128);
    const char *names[] = { "kick", "snare", "hat", "ohat", "crash", "tom", "ch2_bass" };
    for (int i = 0; i < 7; i++)
        assert_true(song_find_instr(&song_a, names[i]) >= 0);
    int n = play_out(&song_a);
    assert_int_equal(n, 64 + 16);
    int kick = song_find_instr(&song_a, "kick"), bass = song_find_instr(&song_a, "ch2_bass");
    for (int i = 0; i < 64; i += 8)
        assert_true(has_note(n, kick, i * 2, 60, 1));
    for (int i = 0; i < 64; i += 4)
        assert_true(has_note(n, bass, i * 2, 36 + i % 7, 4));
    assert_non_null(strstr(msgs, "controller"));
}

/* a track chunk claiming 0x7fffffff bytes: refused, naming the file and the chunk */
static void test_chunk_past_end(void **state)
{
    (void)state;
    write_mid();
    FILE *fp = fopen(mid_path, "r+b");
    assert_non_null(fp);
    fseek(fp, 14 + 4, SEEK_SET); /* the first MTrk's length */
    const uint8_t len[4] = { 0x7f, 0xff, 0xff, 0xff };
    fwrite(len, 1, 4, fp);
    fclose(fp);
    assert_int_equal(import_parse(&song_a), 1);
    assert_non_null(strstr(msgs, mid_path));
    assert_non_null(strstr(msgs, "chunk 1 (MTrk)"));
    assert_non_null(strstr(msgs, "2147483647"));
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

/* a header that claims 65,535 tracks for a file of 3: one line says so */
static void test_many_tracks_claimed(void **state)
{
    (void)state;
    write_mid();
    FILE *fp = fopen(mid_path, "r+b");
    assert_non_null(fp);
    fseek(fp, 10, SEEK_SET);
    fputc(0xff, fp), fputc(0xff, fp);
    fclose(fp);
    assert_int_equal(import_parse(&song_a), 0);
    assert_non_null(strstr(msgs, "65535 tracks"));
    assert_true(count_lines(msgs) <= 3);
}

static uint32_t rng;
static uint32_t RAND(void) { return (rng = rng * 1103515245u + 12345u) >> 8; }

/* a few hundred mutations of the good files: each refused with a message or imported into a
 * song that parses (import_parse checks both); never a crash */
static void test_fuzzed(void **state)
{
    (void)state;
    static uint8_t seeds[3][8192], d[16384];
    size_t seed_len[3];
    for (int k = 0; k < 3; k++) {
        if (k == 0)
            write_mid();
        else if (k == 1) {
            lnew(96);
            smf_track_t *t = ltrack();
            ltempo(t, 0, 90);
            lsig(t, 0, 7, 3);
            for (int i = 0; i < 40; i++)
                lnote(t, i % 3 == 0 ? 9 : i % 16, 30 + i * 2, i * 50, 200, 20 + i);
            lsave();
        } else {
            lnew(120);
            for (int j = 0; j < 4; j++) {
                smf_track_t *t = ltrack();
                for (int i = 0; i < 20; i++)
                    lnote(t, j, 60 + i, i * 120 + j, 500, 100);
            }
            lsave();
        }
        FILE *fp = fopen(mid_path, "rb");
        assert_non_null(fp);
        seed_len[k] = fread(seeds[k], 1, sizeof seeds[k], fp);
        fclose(fp);
    }
    rng = 12345;
    int imported = 0, refused = 0;
    for (int it = 0; it < 400; it++) {
        int k = it % 3;
        size_t n = seed_len[k];
        memcpy(d, seeds[k], n);
        int muts = 1 + (int)(RAND() % 4);
        for (int m = 0; m < muts; m++) {
            uint32_t r = RAND(), at = n ? (uint32_t)(RAND() % n) : 0;
            switch (r % 6) {
            case 0: d[at] = (uint8_t)RAND(); break;                         /* any byte */
            case 1: d[at] ^= (uint8_t)(1 << (RAND() % 8)); break;           /* a bit */
            case 2: n = at; break;                                          /* truncated */
            case 3: d[at] = (uint8_t)(RAND() % 2 ? 0xff : 0x80 | RAND() % 128); break; /* a status */
            case 4:                                                         /* bytes inserted */
                if (n + 8 < sizeof d) {
                    memmove(d + at + 4, d + at, n - at);
                    for (int i = 0; i < 4; i++)
                        d[at + i] = (uint8_t)RAND();
                    n += 4;
                }
                break;
            default: /* a chunk length changed */
                if (n >= 22)
                    d[18 + RAND() % 4] = (uint8_t)RAND();
                break;
            }
        }
        FILE *fp = fopen(mid_path, "wb");
        assert_non_null(fp);
        fwrite(d, 1, n, fp);
        fclose(fp);
        msgs[0] = 0;
        if (import_parse(&song_a))
            refused++;
        else
            imported++;
    }
    printf("fuzzed: %d imported into songs that parse, %d refused with a message\n", imported, refused);
    assert_true(imported > 0 && refused > 0);
}

/* a big file: 64 tracks of 4,000 notes (3 MB). A quadratic import (events merged across tracks
 * one at a time, events deleted one by one) takes seconds here; the figure is printed only */
static void test_large(void **state)
{
    (void)state;
    enum { TRACKS = 64, NOTES = 4000 };
    size_t cap = 14 + (size_t)TRACKS * (12 + NOTES * 8), n = 0;
    uint8_t *d = malloc(cap);
    assert_non_null(d);
    const uint8_t head[14] = { 'M', 'T', 'h', 'd', 0, 0, 0, 6, 0, 1, TRACKS >> 8, TRACKS & 255, 0, PPQN };
    memcpy(d, head, 14);
    n = 14;
    for (int k = 0; k < TRACKS; k++) {
        size_t len_at = n + 4, start;
        memcpy(d + n, "MTrk\0\0\0\0", 8);
        n += 8;
        start = n;
        for (int i = 0; i < NOTES; i++) {
            int key = 36 + (i * 7 + k) % 48, ch = k % 16;
            d[n++] = 0, d[n++] = (uint8_t)(0x90 | ch), d[n++] = (uint8_t)key, d[n++] = 100;
            d[n++] = PPQN / 4, d[n++] = (uint8_t)(0x80 | ch), d[n++] = (uint8_t)key, d[n++] = 0;
        }
        d[n++] = 0, d[n++] = 0xff, d[n++] = 0x2f, d[n++] = 0;
        uint32_t len = (uint32_t)(n - start);
        d[len_at] = (uint8_t)(len >> 24), d[len_at + 1] = (uint8_t)(len >> 16), d[len_at + 2] = (uint8_t)(len >> 8);
        d[len_at + 3] = (uint8_t)len;
    }
    FILE *fp = fopen(mid_path, "wb");
    assert_non_null(fp);
    fwrite(d, 1, n, fp);
    fclose(fp);
    free(d);
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    assert_int_equal(import_parse(&song_a), 0);
    clock_gettime(CLOCK_MONOTONIC, &b);
    printf("large: %d tracks of %d notes (%zu bytes) imported and parsed in %.3f s\n", TRACKS, NOTES, n,
           (double)(b.tv_sec - a.tv_sec) + (double)(b.tv_nsec - a.tv_nsec) * 1e-9);
    assert_true(play_out(&song_a) > 1000);
    assert_non_null(strstr(msgs, "dropped"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_import, setup, teardown),
        cmocka_unit_test_setup_teardown(test_not_midi, setup, teardown),
        cmocka_unit_test_setup_teardown(test_across_bars, setup, teardown),
        cmocka_unit_test_setup_teardown(test_overlaps, setup, teardown),
        cmocka_unit_test_setup_teardown(test_tempo_changes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_running_status, setup, teardown),
        cmocka_unit_test_setup_teardown(test_one_channel_many_tracks, setup, teardown),
        cmocka_unit_test_setup_teardown(test_format0_drums, setup, teardown),
        cmocka_unit_test_setup_teardown(test_chunk_past_end, setup, teardown),
        cmocka_unit_test_setup_teardown(test_many_tracks_claimed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fuzzed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_large, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
