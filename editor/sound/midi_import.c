/* midi_import: reads a Standard MIDI File with libsmf and writes it as song text: header,
 * one instrument per channel (and per drum sound), bar patterns with repeats shared, and the
 * arrangement. The song parser then checks what was written like any hand-written song. */
#include <stdlib.h>
#include <string.h>
#include "midi_import.h"
#include "diag.h"
#include "song.h"

/* libsmf's header needs glib's include path (pkg-config smf); a build without it still
 * compiles, and says so when asked to import */
#if defined(__has_include)
#if __has_include(<glib.h>)
#define HAVE_SMF 1
#include <smf.h>
#endif
#endif

#ifdef HAVE_SMF

enum { DRUM_KICK, DRUM_SNARE, DRUM_HAT, DRUM_OHAT, DRUM_CRASH, DRUM_TOM, DRUM_COUNT };

/* Starting patches: what a General MIDI program family (program / 8) sounds like here. */
static const struct { const char *name, *text; } patches[] = {
    { "keys", "  osc square\n  pw 0.4\n  osc2 saw 0 0.4\n  amp 0.002 0.9 0.25 0.4\n  filter lp 2400 0.1\n"
              "  env 0 0.5 0 0.3\n  envcut 1\n  gain -14\n  reverb 0.3\n" },
    { "bell", "  osc sine\n  osc2 sine 17 0.22\n  fine2 58\n  amp 0.003 1.6 0 1.4\n  gain -13\n  reverb 0.5\n" },
    { "organ", "  osc square\n  osc2 saw 12 0.5\n  amp 0.01 0.1 1 0.1\n  filter lp 3000 0.1\n  gain -16\n"
               "  reverb 0.3\n" },
    { "pluck", "  osc saw\n  amp 0.002 0.5 0 0.3\n  filter lp 1500 0.3\n  env 0 0.25 0 0.2\n  envcut 1.6\n"
               "  gain -15\n  delay 0.3\n  reverb 0.3\n" },
    { "bass", "  osc saw\n  osc2 square -12 0.6\n  amp 0.002 0.3 0.6 0.08\n  filter lp 300 0.35\n"
              "  env 0 0.2 0.1 0.1\n  envcut 2.4\n  drive 0.3\n  gain -10\n" },
    { "pad", "  osc saw 3 16 0.9\n  amp 0.4 1 0.8 1.2\n  filter lp 1200 0.15\n  gain -16\n  reverb 0.6\n" },
    { "brass", "  osc saw 2 8 0.5\n  amp 0.03 0.4 0.7 0.2\n  filter lp 900 0.2\n  env 0.08 0.4 0.3 0.2\n"
               "  envcut 2\n  gain -15\n  reverb 0.3\n" },
    { "lead", "  osc saw 2 8 0.4\n  amp 0.01 0.4 0.75 0.25\n  filter lp 2000 0.25\n  lfo 5.2 12 0\n"
              "  gain -16\n  delay 0.3\n  reverb 0.3\n" },
};
static const uint8_t family_patch[16] = { 0, 1, 2, 3, 4, 5, 5, 6, 7, 7, 7, 5, 3, 3, 3, 3 };

static const struct { const char *name, *text; } drums[DRUM_COUNT] = {
    { "kick", "  osc sine\n  tune -29\n  amp 0 0.42 0 0.05\n  env 0 0.09 0 0.05\n  envpitch 40\n  drive 0.2\n"
              "  gain -3\n  poly 2\n" },
    { "snare", "  osc triangle\n  tune -5\n  osc2 noise 0 1\n  amp 0 0.2 0 0.08\n  env 0 0.05 0 0\n"
               "  envpitch 9\n  filter hp 160 0.1\n  gain -10\n  reverb 0.2\n  poly 2\n" },
    { "hat", "  osc noise\n  amp 0 0.05 0 0.03\n  filter hp 8000 0.25\n  gain -16\n  pan 0.3\n  poly 2\n" },
    { "ohat", "  osc noise\n  amp 0 0.32 0 0.1\n  filter hp 8000 0.25\n  gain -19\n  pan 0.3\n  poly 2\n" },
    { "crash", "  osc noise\n  amp 0 2.2 0 1\n  filter hp 4500 0.1\n  gain -20\n  pan -0.2\n  reverb 0.3\n" },
    { "tom", "  osc sine\n  tune -12\n  amp 0 0.3 0 0.05\n  env 0 0.08 0 0\n  envpitch 12\n  gain -8\n"
             "  poly 2\n" },
};

/* General MIDI drum keys to the drum sounds above */
static int drum_of(int key)
{
    if (key == 35 || key == 36)
        return DRUM_KICK;
    if (key >= 37 && key <= 40)
        return DRUM_SNARE;
    if (key == 46 || key == 51 || key == 53 || key == 59)
        return DRUM_OHAT;
    if (key == 49 || key == 52 || key == 55 || key == 57)
        return DRUM_CRASH;
    if (key == 41 || key == 43 || key == 45 || key == 47 || key == 48 || key == 50)
        return DRUM_TOM;
    return DRUM_HAT;
}

typedef struct mnote {
    int instr, pitch, vel, start, len; /* start and len in steps */
} mnote;

typedef struct instr {
    int used, patch, poly;             /* patch: index in patches, or -1 - drum */
    char name[SONG_NAME_MAX];
} instr;

static int cmp_note(const void *a, const void *b)
{
    const mnote *x = a, *y = b;
    if (x->instr != y->instr)
        return x->instr - y->instr;
    if (x->start != y->start)
        return x->start - y->start;
    return x->pitch - y->pitch;
}

/* one chunk of an instrument's notes, as a pattern key: notes relative to the chunk's start */
typedef struct chunk {
    int instr, first, count, pattern; /* notes[first..first+count-1] */
} chunk;

static int same_chunk(const mnote *n, const chunk *a, const chunk *b, int base_a, int base_b)
{
    if (a->count != b->count)
        return 0;
    for (int i = 0; i < a->count; i++) {
        const mnote *x = &n[a->first + i], *y = &n[b->first + i];
        if (x->pitch != y->pitch || x->vel != y->vel || x->len != y->len || x->start - base_a != y->start - base_b)
            return 0;
    }
    return 1;
}

static void note_name(int n, char *out, size_t cap)
{
    static const char *const names[12] = { "C", "C#", "D", "D#", "E", "F", "F#", "G", "G#", "A", "A#", "B" };
    snprintf(out, cap, "%s%d", names[(n & 127) % 12], (n & 127) / 12 - 1);
}

/* Writes one pattern: lanes filled greedily so that notes in a lane do not overlap. */
static void write_pattern(FILE *out, const mnote *n, const chunk *c, int base, int steps, int bar, int drum)
{
    int lane_end[64] = { 0 }, lanes = 0, *lane_of = malloc(sizeof(int) * (size_t)(c->count ? c->count : 1));
    for (int i = 0; i < c->count; i++) {
        int s = n[c->first + i].start - base, l = 0;
        while (l < lanes && lane_end[l] > s)
            l++;
        if (l == lanes && lanes < 64)
            lanes++;
        if (l == 64)
            l = 63; /* more than 64 notes at once: overlap in the last lane (cut short below) */
        lane_of[i] = l;
        lane_end[l] = s + n[c->first + i].len;
    }
    fprintf(out, "pattern p%d %d\n", c->pattern, steps);
    for (int l = 0; l < lanes; l++) {
        fputs(" ", out);
        int pos = 0;
        for (int i = 0; i < c->count; i++) {
            const mnote *x = &n[c->first + i];
            int s = x->start - base;
            if (lane_of[i] != l || s < pos)
                continue;
            for (; pos < s; pos++)
                fprintf(out, "%s .", pos && pos % bar == 0 ? " |" : "");
            int len = x->len;
            for (int k = i + 1; k < c->count; k++) /* cut short what would overlap in this lane */
                if (lane_of[k] == l && n[c->first + k].start - base < s + len) {
                    len = n[c->first + k].start - base - s;
                    break;
                }
            char name[16];
            if (drum)
                snprintf(name, sizeof name, "x");
            else
                note_name(x->pitch, name, sizeof name);
            fprintf(out, "%s %s", pos && pos % bar == 0 ? " |" : "", name);
            if (len > 1)
                fprintf(out, ":%d", len);
            if (x->vel != 100)
                fprintf(out, "@%d", x->vel);
            pos = s + len;
        }
        fputs("\n", out);
    }
    fputs("\n", out);
    free(lane_of);
}

/* libsmf speaks through glib's log: its words become notes on the file being read */
static void smf_log(const gchar *domain, GLogLevelFlags level, const gchar *message, gpointer path)
{
    (void)domain;
    (void)level;
    diag_report(DIAG_NOTE, path, 0, 0, "libsmf: %s", message);
}

int midi_import(const char *path, FILE *out)
{
    guint handler = g_log_set_handler("libsmf", G_LOG_LEVEL_MASK, smf_log, (gpointer)path);
    smf_t *smf = smf_load(path);
    g_log_remove_handler("libsmf", handler);
    if (!smf) {
        diag_error(path, 0, "not a Standard MIDI File that libsmf can read");
        return 1;
    }
    int ppqn = smf->ppqn > 0 ? smf->ppqn : 96;
    smf_tempo_t *t0 = smf_get_tempo_by_pulses(smf, 0);
    double qbpm = t0 && t0->microseconds_per_quarter_note > 0 ? 60e6 / t0->microseconds_per_quarter_note : 120.0;
    int num = t0 && t0->numerator > 0 ? t0->numerator : 4, den = t0 && t0->denominator > 0 ? t0->denominator : 4;
    if (den > 16 || num > 16) {
        diag_report(DIAG_WARNING, path, 0, 0, "time signature %d/%d is not kept: using 4/4", num, den);
        num = den = 4;
    }
    if (smf_get_tempo_by_number(smf, 1))
        diag_report(DIAG_WARNING, path, 0, 0, "tempo changes are not kept: the song plays at its first tempo");
    /* a step is a 16th; bars of num/den; beats counted in quarters, or in den-ths when
     * the bar is no whole number of quarters */
    int steps = num * 16 / den, beats = num * 4 % den ? num : num * 4 / den;
    double bpm = num * 4 % den ? qbpm * den / 4 : qbpm;
    int tempo = (int)(bpm + 0.5);
    if (tempo < 30 || tempo > 255) {
        diag_error(path, 0, "tempo %.1f bpm is outside 30..255", bpm);
        smf_delete(smf);
        return 1;
    }

    /* notes: on/off pairs per channel and key; programs per channel */
    instr ins[16 + DRUM_COUNT] = { { 0 } };
    int program[16], on_start[16][128], on_vel[16][128], held[16] = { 0 };
    for (int c = 0; c < 16; c++) {
        program[c] = -1;
        for (int k = 0; k < 128; k++)
            on_start[c][k] = -1;
    }
    mnote *notes = NULL;
    int count = 0, cap = 0, ignored = 0;
    smf_event_t *e;
    smf_rewind(smf);
    while ((e = smf_get_next_event(smf)) != NULL) {
        if (smf_event_is_metadata(e) || e->midi_buffer_length < 2)
            continue;
        int st = e->midi_buffer[0] & 0xf0, ch = e->midi_buffer[0] & 15, key = e->midi_buffer[1] & 127;
        int vel = e->midi_buffer_length > 2 ? e->midi_buffer[2] & 127 : 0;
        if (st == 0xc0 && program[ch] < 0)
            program[ch] = key;
        if (st == 0xe0 || st == 0xb0)
            ignored++;
        if (st != 0x80 && st != 0x90)
            continue;
        if (on_start[ch][key] >= 0) { /* a note ends: by its off, or by the same key again */
            int s = (int)((double)on_start[ch][key] * 4 / ppqn + 0.5);
            int end = (int)((double)e->time_pulses * 4 / ppqn + 0.5), in = ch == 9 ? 16 + drum_of(key) : ch;
            if (count == cap) {
                mnote *m = realloc(notes, sizeof *m * (size_t)(cap = cap ? 2 * cap : 1024));
                if (!m)
                    break;
                notes = m;
            }
            notes[count++] = (mnote){ in, ch == 9 ? 60 : key, on_vel[ch][key] ? on_vel[ch][key] : 1, s,
                                      end - s < 1 ? 1 : end - s > SONG_MAX_STEPS ? SONG_MAX_STEPS : end - s };
            on_start[ch][key] = -1;
            held[ch]--;
        }
        if (st == 0x90 && vel > 0) {
            on_start[ch][key] = e->time_pulses;
            on_vel[ch][key] = vel;
            held[ch]++;
            int in = ch == 9 ? 16 + drum_of(key) : ch;
            ins[in].used = 1;
            ins[in].poly = held[ch] > ins[in].poly ? held[ch] : ins[in].poly;
        }
    }
    smf_delete(smf);
    if (ignored)
        diag_report(DIAG_WARNING, path, 0, 0, "%d pitch bend and controller events are not kept", ignored);

    int ninstr = 0;
    for (int i = 0; i < 16 + DRUM_COUNT; i++)
        if (ins[i].used) {
            ninstr++;
            if (i >= 16) {
                ins[i].patch = -1 - (i - 16);
                snprintf(ins[i].name, sizeof ins[i].name, "%s", drums[i - 16].name);
            } else {
                ins[i].patch = family_patch[program[i] < 0 ? 0 : program[i] / 8];
                snprintf(ins[i].name, sizeof ins[i].name, "ch%d_%s", i + 1, patches[ins[i].patch].name);
            }
        }
    if (!count || ninstr > SONG_MAX_INSTR) {
        if (!count)
            diag_error(path, 0, "no notes in the file");
        else
            diag_error(path, 0, "%d instruments (channels and drum sounds), more than the %d a song holds", ninstr,
                       SONG_MAX_INSTR);
        free(notes);
        return 1;
    }
    qsort(notes, (size_t)count, sizeof *notes, cmp_note);
    int last = 0;
    for (int i = 0; i < count; i++)
        last = notes[i].start + notes[i].len > last ? notes[i].start + notes[i].len : last;
    int bars = (last + steps - 1) / steps;

    /* the shortest chunk (1, 2, 4... bars) with which the song fits a song's limits */
    chunk *ch = malloc(sizeof *ch * (size_t)(count + 1));
    int nch = 0, npat = 0, nplaces = 0, nnotes = 0, cbars = 1;
    for (; ch && cbars <= 16; cbars *= 2) {
        int len = cbars * steps, fits = len <= SONG_MAX_STEPS;
        nch = npat = nplaces = nnotes = 0;
        for (int i = 0; i < count && fits;) {
            chunk c = { notes[i].instr, i, 0, -1 };
            int k = notes[i].start / len;
            while (i < count && notes[i].instr == c.instr && notes[i].start / len == k)
                i++, c.count++;
            for (int j = 0; j < nch && c.pattern < 0; j++)
                if (same_chunk(notes, &ch[j], &c, notes[ch[j].first].start / len * len, k * len))
                    c.pattern = ch[j].pattern;
            if (c.pattern < 0) {
                c.pattern = npat++;
                nnotes += c.count;
            }
            /* a new place unless it repeats the chunk just before it */
            int prev = nch ? notes[ch[nch - 1].first].start / len : -2;
            if (!nch || ch[nch - 1].instr != c.instr || ch[nch - 1].pattern != c.pattern || prev != k - 1)
                nplaces++;
            fits = c.count <= 255;
            ch[nch++] = c;
        }
        if (fits && npat <= SONG_MAX_PATTERNS && nplaces <= SONG_MAX_PLACES && nnotes <= SONG_MAX_NOTES &&
            count <= SONG_MAX_EVENTS)
            break;
    }
    if (!ch || cbars > 16) {
        diag_error(path, 0, "%d notes over %d bars do not fit a song (at most %d patterns, %d placed, %d notes)", count,
                   bars, SONG_MAX_PATTERNS, SONG_MAX_PLACES, SONG_MAX_EVENTS);
        free(ch);
        free(notes);
        return 1;
    }

    int len = cbars * steps;
    fprintf(out, "# imported from %s: %d notes, %d-bar patterns\n", path, count, cbars);
    fprintf(out, "tempo %d\nbeats %d\nsteps %d\nlength %d\n\n", tempo, beats, steps, bars);
    for (int i = 0; i < 16 + DRUM_COUNT; i++)
        if (ins[i].used) {
            if (i < 16)
                fprintf(out, "instrument %s   # channel %d, program %d\n%s", ins[i].name, i + 1,
                        program[i] < 0 ? 0 : program[i], patches[ins[i].patch].text);
            else
                fprintf(out, "instrument %s\n%s", ins[i].name, drums[i - 16].text);
            if (i < 16)
                fprintf(out, "  poly %d\n", ins[i].poly < 1 ? 1 : ins[i].poly > 16 ? 16 : ins[i].poly);
            fputs("\n", out);
        }
    for (int j = 0, written = 0; j < nch; j++)
        if (ch[j].pattern == written) {
            write_pattern(out, notes, &ch[j], notes[ch[j].first].start / len * len, len, steps, ch[j].instr >= 16);
            written++;
        }
    fputs("arrange\n", out);
    for (int j = 0; j < nch;) {
        int k = notes[ch[j].first].start / len, r = 1;
        while (j + r < nch && r < 255 && ch[j + r].instr == ch[j].instr && ch[j + r].pattern == ch[j].pattern &&
               notes[ch[j + r].first].start / len == k + r)
            r++;
        fprintf(out, "  %d %s p%d", k * cbars, ins[ch[j].instr].name, ch[j].pattern);
        if (r > 1)
            fprintf(out, " *%d", r);
        fputs("\n", out);
        j += r;
    }
    free(ch);
    free(notes);
    return 0;
}

#else

int midi_import(const char *path, FILE *out)
{
    (void)out;
    diag_error(path, 0, "MIDI import needs libsmf: this hotloop was built without it");
    return 1;
}

#endif
