/* midi_import: reads a Standard MIDI File and writes it as song text: header, one instrument
 * per channel (and per drum sound), bar patterns with repeats shared, and the arrangement.
 * The file is read once into memory, every chunk checked against its size and every event
 * decoded in one pass; the song parser then checks what was written like any hand-written song. */
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "midi_import.h"
#include "diag.h"
#include "song.h"

/* a file larger than this is refused before it is read (a long song is well under 1 MB) */
#define MIDI_MAX_BYTES (256u << 20)
/* lanes a pattern is written with: notes beyond this many at once on one instrument are dropped */
#define MIDI_MAX_LANES 64
/* malformed tracks named one by one; the rest are counted on one line */
#define MIDI_TRACK_WARNINGS 3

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
    int32_t start, len;                /* in steps (16ths) */
    uint8_t instr, pitch, vel, pad;
} mnote;

typedef struct mtime {
    uint64_t tick;
    uint32_t value;                    /* tempo: us a quarter; time signature: num << 8 | den exponent */
} mtime;

typedef struct instr {
    int used, patch, poly, notes;      /* patch: index in patches, or -1 - drum */
    char name[SONG_NAME_MAX];
} instr;

/* what one import has read and what it had to change, counted for one line of warning each */
typedef struct importer {
    const char *path;
    int ppqn, track;                   /* the track being read, from 1 */
    mnote *notes;
    int count, cap, oom;
    mtime *tempo, *sig;
    int ntempo, nsig, tempo_cap, sig_cap;
    int program[16];
    uint64_t program_tick[16];
    /* the notes sounding in the track being read: valid where gen is the track's number */
    uint64_t on_tick[16][128];
    uint8_t on_vel[16][128];
    int on_gen[16][128], held;
    int smpte;                         /* time in frames: tempo events do not apply */
    int bad_tracks, ignored, quantised, retriggered, merged, unreleased;
} importer;

static uint32_t be32(const uint8_t *p) { return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]; }

/* a variable-length quantity of at most 4 bytes inside p[0..n) */
static int vlq(const uint8_t *p, size_t n, size_t *at, uint32_t *v)
{
    uint32_t x = 0;
    for (int i = 0; i < 4 && *at < n; i++) {
        uint8_t b = p[(*at)++];
        x = x << 7 | (b & 127);
        if (!(b & 128)) {
            *v = x;
            return 1;
        }
    }
    return 0;
}

static void *grow(void *p, int *cap, size_t size)
{
    int c = *cap ? 2 * *cap : 256;
    void *q = c > 0 ? realloc(p, size * (size_t)c) : NULL;
    if (q)
        *cap = c;
    return q;
}

static void add_time(importer *im, mtime **a, int *n, int *cap, uint64_t tick, uint32_t value)
{
    if (*n == *cap) {
        mtime *m = grow(*a, cap, sizeof *m);
        if (!m) {
            im->oom = 1;
            return;
        }
        *a = m;
    }
    (*a)[(*n)++] = (mtime){ tick, value };
}

/* a tick as a step: the nearest 16th, kept well inside int (steps past 65535 are dropped later) */
static int32_t step_of(const importer *im, uint64_t tick)
{
    uint64_t s = (tick * 4 + (uint64_t)im->ppqn / 2) / (uint64_t)im->ppqn;
    return s > (1u << 30) ? 1 << 30 : (int32_t)s;
}

static void add_note(importer *im, int ch, int key, uint64_t on, uint64_t off, int vel)
{
    int32_t s = step_of(im, on), e = step_of(im, off);
    if (on * 4 % (uint64_t)im->ppqn || off * 4 % (uint64_t)im->ppqn || e <= s)
        im->quantised++;
    if (im->count == im->cap) {
        mnote *m = grow(im->notes, &im->cap, sizeof *m);
        if (!m) {
            im->oom = 1;
            return;
        }
        im->notes = m;
    }
    int32_t len = e - s < 1 ? 1 : e - s > 65535 ? 65535 : e - s;
    im->notes[im->count++] = (mnote){ s, len, (uint8_t)(ch == 9 ? 16 + drum_of(key) : ch), (uint8_t)(ch == 9 ? 60 : key),
                                      (uint8_t)vel, 0 };
}

static void channel_event(importer *im, uint64_t tick, int status, int a, int b)
{
    int st = status & 0xf0, ch = status & 15;
    if (st == 0xc0) {
        if (im->program[ch] < 0 || tick < im->program_tick[ch])
            im->program[ch] = a, im->program_tick[ch] = tick;
        return;
    }
    if (st != 0x80 && st != 0x90) {
        im->ignored++;
        return;
    }
    int sounding = im->on_gen[ch][a] == im->track;
    if (st == 0x90 && b > 0) {
        if (sounding) {
            if (step_of(im, im->on_tick[ch][a]) == step_of(im, tick)) { /* the same note again: one note */
                im->merged++;
                return;
            }
            im->retriggered++; /* a key struck again while it sounds: the first note ends there */
            add_note(im, ch, a, im->on_tick[ch][a], tick, im->on_vel[ch][a]);
            im->held--;
        }
        im->on_gen[ch][a] = im->track;
        im->on_tick[ch][a] = tick;
        im->on_vel[ch][a] = (uint8_t)b;
        im->held++;
    } else if (sounding) { /* a note off, or a note on at velocity 0 */
        add_note(im, ch, a, im->on_tick[ch][a], tick, im->on_vel[ch][a]);
        im->on_gen[ch][a] = 0;
        im->held--;
    }
}

static void track_warning(importer *im, size_t at, const char *what)
{
    if (im->bad_tracks++ < MIDI_TRACK_WARNINGS)
        diag_warning(im->path, 0, "track %d, byte %zu: %s: the rest of the track is skipped", im->track, at, what);
}

/* one MTrk chunk's events, p[0..n) at byte off of the file: notes paired within the track
 * (so tracks sharing a channel keep their own notes), tempo and time signatures kept aside */
static void read_track(importer *im, const uint8_t *p, size_t n, size_t off)
{
    uint64_t tick = 0;
    size_t at = 0, ev = 0;
    int status = 0;
    const char *bad = NULL;
    while (at < n && !bad && !im->oom) {
        uint32_t d, len;
        ev = at;
        if (!vlq(p, n, &at, &d)) {
            bad = "a delta time longer than 4 bytes or past the track's end";
            break;
        }
        tick += d;
        ev = at;
        if (at >= n) {
            bad = "the track ends after a delta time";
            break;
        }
        uint8_t b = p[at];
        if (b == 0xff) { /* meta event: type, length, data */
            at += 2;
            if (at > n || !vlq(p, n, &at, &len) || len > n - at) {
                bad = "a meta event runs past the track's end";
                break;
            }
            const uint8_t *m = p + at;
            at += len;
            if (p[ev + 1] == 0x2f)
                break; /* end of track: what follows is not read */
            if (p[ev + 1] == 0x51 && len >= 3 && !im->smpte)
                add_time(im, &im->tempo, &im->ntempo, &im->tempo_cap, tick, (uint32_t)m[0] << 16 | m[1] << 8 | m[2]);
            if (p[ev + 1] == 0x58 && len >= 2)
                add_time(im, &im->sig, &im->nsig, &im->sig_cap, tick, (uint32_t)m[0] << 8 | m[1]);
            continue;
        }
        if (b == 0xf0 || b == 0xf7) { /* system exclusive: length, data */
            at++;
            if (!vlq(p, n, &at, &len) || len > n - at) {
                bad = "a system exclusive message runs past the track's end";
                break;
            }
            at += len;
            continue;
        }
        if (b > 0xf0) {
            bad = "a system message (0xF1..0xFE), which a file does not hold";
            break;
        }
        if (b & 0x80)
            status = b, at++;
        else if (!status) {
            bad = "a data byte with no status before it";
            break;
        }
        size_t nd = (status & 0xe0) == 0xc0 ? 1 : 2; /* program change, channel pressure: one byte */
        if (n - at < nd) {
            bad = "an event runs past the track's end";
            break;
        }
        int x = p[at], y = nd > 1 ? p[at + 1] : 0;
        if ((x | y) & 0x80) {
            bad = "a status byte inside an event's data";
            break;
        }
        at += nd;
        channel_event(im, tick, status, x, y);
    }
    if (bad)
        track_warning(im, off + ev, bad);
    if (im->held) /* notes still sounding when the track ends end with it */
        for (int c = 0; c < 16; c++)
            for (int k = 0; k < 128; k++)
                if (im->on_gen[c][k] == im->track) {
                    add_note(im, c, k, im->on_tick[c][k], tick, im->on_vel[c][k]);
                    im->on_gen[c][k] = 0;
                    im->unreleased++;
                }
    im->held = 0;
}

/* the value at the earliest tick (the first in the file among equals), and how many differ from it */
static int first_time(const mtime *a, int n, uint32_t *value)
{
    int best = 0, differ = 0;
    for (int i = 1; i < n; i++)
        if (a[i].tick < a[best].tick)
            best = i;
    for (int i = 0; i < n; i++)
        differ += a[i].value != a[best].value;
    *value = a[best].value;
    return differ;
}

static int cmp_note(const void *a, const void *b)
{
    const mnote *x = a, *y = b;
    if (x->instr != y->instr)
        return x->instr - y->instr;
    if (x->start != y->start)
        return x->start < y->start ? -1 : 1;
    if (x->pitch != y->pitch)
        return x->pitch - y->pitch;
    return y->len - x->len; /* the longest first: it is the one kept of doubles */
}

static int cmp_count_desc(const void *a, const void *b, const instr *ins)
{
    return ins[*(const int *)b].notes - ins[*(const int *)a].notes;
}
static const instr *sort_ins;
static int cmp_instr(const void *a, const void *b)
{
    int d = cmp_count_desc(a, b, sort_ins);
    return d ? d : *(const int *)a - *(const int *)b;
}

/* one chunk of an instrument's notes, as a pattern key: notes relative to the chunk's start */
typedef struct chunk {
    int first, count, pattern, bar; /* notes[first..first+count-1]; bar: the chunk's index in time */
    int steps;                      /* of its pattern: the chunk's length, or longer for notes ringing past it */
} chunk;

static int same_chunk(const mnote *n, const chunk *a, const chunk *b, int base_a, int base_b)
{
    if (a->count != b->count || n[a->first].instr != n[b->first].instr)
        return 0;
    for (int i = 0; i < a->count; i++) {
        const mnote *x = &n[a->first + i], *y = &n[b->first + i];
        if (x->pitch != y->pitch || x->vel != y->vel || x->len != y->len || x->start - base_a != y->start - base_b)
            return 0;
    }
    return 1;
}

static uint32_t hash_chunk(const mnote *n, const chunk *c, int base)
{
    uint32_t h = 2166136261u ^ n[c->first].instr;
    for (int i = 0; i < c->count; i++) {
        const mnote *x = &n[c->first + i];
        h = (h ^ (uint32_t)(x->start - base)) * 16777619u;
        h = (h ^ (uint32_t)(x->pitch << 8 | x->vel)) * 16777619u;
        h = (h ^ (uint32_t)x->len) * 16777619u;
    }
    return h;
}

/* a placement plays a run of repeats of one pattern in consecutive chunks (*N), when the
 * pattern is exactly as long as a chunk; returns the run's length from chunk j */
static int run_of(const mnote *n, const chunk *ch, int nch, int j, int len)
{
    int r = 1;
    while (j + r < nch && r < 255 && ch[j].steps == len && n[ch[j + r].first].instr == n[ch[j].first].instr &&
           ch[j + r].pattern == ch[j].pattern && ch[j + r].bar == ch[j].bar + r)
        r++;
    return r;
}

enum { HASH_SIZE = 2 * SONG_MAX_PATTERNS };

/* Cuts the notes that start before step cut into chunks of len steps and finds the patterns
 * they share. Returns 1 when the result fits a song's limits; it stops counting as soon as it
 * does not (so a file of a million notes costs no more than the song it could become). */
static int plan(const mnote *n, int count, int len, int bar, int cut, chunk *ch, int *nch_out, int *npat_out)
{
    int table[HASH_SIZE], nch = 0, npat = 0, nplaces = 0, nnotes = 0, events = 0;
    for (int i = 0; i < HASH_SIZE; i++)
        table[i] = -1;
    for (int i = 0; i < count;) {
        if (n[i].start >= cut) {
            i++;
            continue;
        }
        chunk c = { i, 0, -1, n[i].start / len, len };
        int base = c.bar * len;
        while (i < count && n[i].instr == n[c.first].instr && n[i].start / len == c.bar && n[i].start < cut) {
            int end = n[i].start - base + n[i].len; /* notes ring on: the pattern grows to hold them */
            if (end > c.steps) /* up to a pattern's longest: what rings on past that is cut */
                c.steps = end > SONG_MAX_STEPS - bar ? SONG_MAX_STEPS : (end + bar - 1) / bar * bar;
            i++, c.count++;
        }
        if (c.count > 255 || c.steps > SONG_MAX_STEPS || base + c.steps > 65535)
            return 0;
        uint32_t h = hash_chunk(n, &c, base);
        for (int k = (int)(h % HASH_SIZE);; k = (k + 1) % HASH_SIZE) {
            if (table[k] < 0) {
                if (npat == SONG_MAX_PATTERNS)
                    return 0;
                table[k] = nch;
                c.pattern = npat++;
                nnotes += c.count;
                break;
            }
            const chunk *o = &ch[table[k]];
            if (same_chunk(n, o, &c, o->bar * len, base)) {
                c.pattern = o->pattern;
                break;
            }
        }
        ch[nch++] = c;
        events += c.count;
        if (nnotes > SONG_MAX_NOTES || events > SONG_MAX_EVENTS)
            return 0;
    }
    for (int j = 0; j < nch; j += run_of(n, ch, nch, j, len))
        nplaces++;
    *nch_out = nch;
    *npat_out = npat;
    return nplaces <= SONG_MAX_PLACES;
}

/* the shortest chunk, in bars (1, 2, 4...), with which the notes before step cut fit a song */
static int fits(const mnote *n, int count, int bar, int cut, chunk *ch, int *nch, int *npat, int *cbars)
{
    for (int c = 1; c <= 16 && c * bar <= SONG_MAX_STEPS; c *= 2)
        if (plan(n, count, c * bar, bar, cut, ch, nch, npat)) {
            *cbars = c;
            return 1;
        }
    return 0;
}

static void note_name(int n, char *out, size_t cap)
{
    static const char *const names[12] = { "C", "C#", "D", "D#", "E", "F", "F#", "G", "G#", "A", "A#", "B" };
    snprintf(out, cap, "%s%d", names[(n & 127) % 12], (n & 127) / 12 - 1);
}

/* rests from *pos up to step to, split at bar lines so that each '|' stands on a bar */
static void rest_to(FILE *out, int *pos, int to, int bar)
{
    while (*pos < to) {
        int next = (*pos / bar + 1) * bar;
        next = next > to ? to : next;
        if (*pos && *pos % bar == 0)
            fputs(" |", out);
        if (next - *pos > 1)
            fprintf(out, " .:%d", next - *pos);
        else
            fputs(" .", out);
        *pos = next;
    }
}

/* Writes one pattern: lanes filled first-fit, so that notes in a lane do not overlap (as many
 * lanes as notes sound at once: at most MIDI_MAX_LANES, which the import made sure of). */
static int write_pattern(FILE *out, const mnote *n, const chunk *c, int base, int bar, int drum)
{
    int lane_end[MIDI_MAX_LANES] = { 0 }, lanes = 0, cut = 0;
    uint8_t lane_of[255];
    for (int i = 0; i < c->count; i++) {
        int s = n[c->first + i].start - base, l = 0;
        while (l < lanes && lane_end[l] > s)
            l++;
        if (l == MIDI_MAX_LANES) {
            lane_of[i] = 255; /* not reached: the import keeps at most that many notes at once */
            continue;
        }
        lanes += l == lanes;
        lane_of[i] = (uint8_t)l;
        lane_end[l] = s + n[c->first + i].len;
    }
    fprintf(out, "pattern p%d %d\n", c->pattern, c->steps);
    for (int l = 0; l < lanes; l++) {
        fputs(" ", out);
        int pos = 0;
        for (int i = 0; i < c->count; i++) {
            const mnote *x = &n[c->first + i];
            int s = x->start - base, len = x->len < c->steps - s ? x->len : c->steps - s;
            if (lane_of[i] != l || s < pos)
                continue;
            cut += len < x->len;
            rest_to(out, &pos, s, bar);
            char name[16];
            if (drum)
                snprintf(name, sizeof name, "x");
            else
                note_name(x->pitch, name, sizeof name);
            fprintf(out, "%s %s", s && s % bar == 0 ? " |" : "", name);
            if (len > 1)
                fprintf(out, ":%d", len);
            if (x->vel != 100)
                fprintf(out, "@%d", x->vel);
            pos = s + len;
        }
        fputs("\n", out);
    }
    fputs("\n", out);
    return cut;
}

/* the file in memory, or NULL with an error said; its size is checked before it is read */
static uint8_t *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    struct stat st;
    if (!f || fstat(fileno(f), &st) || !S_ISREG(st.st_mode)) {
        diag_error(path, 0, "cannot read: %s", f ? "not a regular file" : "no such file, or no permission");
        if (f)
            fclose(f);
        return NULL;
    }
    if ((uintmax_t)st.st_size > MIDI_MAX_BYTES) {
        diag_error(path, 0, "%jd bytes: larger than the %u MiB a MIDI file is read up to", (intmax_t)st.st_size,
                   MIDI_MAX_BYTES >> 20);
        fclose(f);
        return NULL;
    }
    *size = (size_t)st.st_size;
    uint8_t *d = malloc(*size ? *size : 1);
    if (!d || fread(d, 1, *size, f) != *size) {
        diag_error(path, 0, d ? "cannot read the whole file" : "out of memory for %zu bytes", *size);
        free(d);
        d = NULL;
    }
    fclose(f);
    return d;
}

/* Walks the chunks: every length is checked against the file before anything is read from
 * it, tracks are decoded, other chunks skipped. Returns 0, or 1 with the error said. */
static int read_chunks(importer *im, const uint8_t *d, size_t size)
{
    const char *path = im->path;
    if (size < 14 || memcmp(d, "MThd", 4)) {
        diag_error(path, 0, "not a Standard MIDI File (it does not start with an MThd header)");
        return 1;
    }
    uint32_t hlen = be32(d + 4);
    if (hlen < 6 || hlen > size - 8) {
        diag_error(path, 0, "chunk 0 (MThd) at byte 0: its length %u is %s", hlen,
                   hlen < 6 ? "less than the 6 a header needs" : "more than the file holds");
        return 1;
    }
    int format = d[8] << 8 | d[9], ntracks = d[10] << 8 | d[11], division = d[12] << 8 | d[13];
    if (format > 2)
        diag_warning(path, 0, "format %d is unknown: read as format 1", format);
    if (format == 2)
        diag_warning(path, 0, "format 2 (independent sequences): its tracks are read as if played together");
    if (division & 0x8000) { /* SMPTE frames: ticks a second, read as a quarter at 120 bpm */
        int fps = -(int8_t)(d[12]), res = d[13], tps = fps * res;
        diag_warning(path, 0, "time in SMPTE frames (%d x %d a second): read as 120 bpm", fps, res);
        im->ppqn = tps / 2 > 0 ? tps / 2 : 1;
        im->smpte = 1;
    } else {
        im->ppqn = division;
        if (!division) {
            diag_warning(path, 0, "the header gives 0 ticks a quarter note: read as 96");
            im->ppqn = 96;
        }
    }
    size_t at = 8 + hlen;
    int chunks = 0, tracks = 0, other = 0;
    char other_id[5] = "";
    while (size - at >= 8) {
        const uint8_t *c = d + at;
        uint32_t len = be32(c + 4);
        chunks++;
        for (int i = 0; i < 4; i++)
            if (c[i] < 0x20 || c[i] > 0x7e) {
                diag_error(path, 0, "chunk %d at byte %zu: no chunk starts there (its name is not 4 letters)", chunks,
                           at);
                return 1;
            }
        if (len > size - at - 8) {
            diag_error(path, 0, "chunk %d (%.4s) at byte %zu claims %u bytes, but the file has %zu after its header",
                       chunks, (const char *)c, at, len, size - at - 8);
            return 1;
        }
        if (!memcmp(c, "MTrk", 4)) {
            im->track = ++tracks;
            read_track(im, c + 8, len, at + 8);
            if (im->oom) {
                diag_error(path, 0, "out of memory after %d notes", im->count);
                return 1;
            }
        } else if (!other++) {
            memcpy(other_id, c, 4);
        }
        at += 8 + (size_t)len;
    }
    if (at < size)
        diag_warning(path, 0, "%zu bytes after the last chunk are ignored", size - at);
    if (other)
        diag_warning(path, 0, "%d chunk%s that are no track (%s) skipped", other, other > 1 ? "s" : "", other_id);
    if (tracks != ntracks)
        diag_warning(path, 0, "the header says %d tracks, the file holds %d", ntracks, tracks);
    if (im->bad_tracks > MIDI_TRACK_WARNINGS)
        diag_warning(path, 0, "%d more tracks cut short the same way", im->bad_tracks - MIDI_TRACK_WARNINGS);
    return 0;
}

/* the path in a comment: control characters (a newline would end the comment) as '?' */
static void write_comment_path(FILE *out, const char *path)
{
    for (const char *p = path; *p; p++)
        fputc((unsigned char)*p < 0x20 || *p == 0x7f ? '?' : *p, out);
}

static int import(importer *im, FILE *out)
{
    const char *path = im->path;
    instr ins[16 + DRUM_COUNT] = { { 0 } };

    /* tempo and time signature: the first of each, the others said */
    uint32_t uspq = 500000, sig = 4 << 8 | 2;
    if (im->ntempo > 0) {
        int differ = first_time(im->tempo, im->ntempo, &uspq);
        if (differ)
            diag_warning(path, 0, "%d tempo change%s not kept: the song plays at its first tempo throughout", differ,
                         differ > 1 ? "s are" : " is");
    }
    if (im->nsig > 0) {
        int differ = first_time(im->sig, im->nsig, &sig);
        if (differ)
            diag_warning(path, 0, "%d time signature change%s not kept: bars of %u/%d throughout", differ,
                         differ > 1 ? "s are" : " is", sig >> 8, (sig & 255) < 8 ? 1 << (sig & 255) : 0);
    }
    double qbpm = uspq ? 60e6 / uspq : 120.0;
    int num = (int)(sig >> 8), dexp = (int)(sig & 255), den = dexp <= 4 ? 1 << dexp : 0;
    /* a step is a 16th; bars of num/den; beats counted in quarters, or in den-ths when the bar is
     * no whole number of quarters */
    if (!den || num < 1 || num > 16 || num * 16 / den > 64) {
        diag_warning(path, 0, "time signature %d/%d%s is not kept: using 4/4", num, den ? den : 1 << (dexp & 15),
                     den ? "" : " (or finer)");
        num = den = 4;
    }
    int steps = num * 16 / den, beats = num * 4 % den ? num : num * 4 / den;
    double bpm = num * 4 % den ? qbpm * den / 4 : qbpm;
    int tempo = bpm < 30 ? 30 : bpm > 255 ? 255 : (int)(bpm + 0.5);
    if (bpm < 29.5 || bpm >= 255.5)
        diag_warning(path, 0, "tempo %.1f bpm is outside 30..255: the song plays at %d bpm", bpm, tempo);
    if (im->ignored)
        diag_warning(path, 0, "%d pitch bend, controller and aftertouch events are not kept", im->ignored);
    if (im->quantised)
        diag_warning(path, 0, "%d of %d notes moved onto the grid of 16th notes (or lengthened to one)",
                     im->quantised, im->count);
    if (im->retriggered)
        diag_warning(path, 0, "%d notes struck while the same key sounded: the note before each ends there",
                     im->retriggered);
    if (im->unreleased)
        diag_warning(path, 0, "%d notes never released: they end with their track", im->unreleased);

    /* the song's limits: 4095 bars, 65535 steps, SONG_MAX_SECONDS */
    int max_bars = 4095;
    if (65535 / steps < max_bars)
        max_bars = 65535 / steps;
    if ((int)(SONG_MAX_SECONDS * (double)tempo / (beats * 60.0)) < max_bars)
        max_bars = (int)(SONG_MAX_SECONDS * (double)tempo / (beats * 60.0));
    int max_steps = max_bars * steps, late = 0, cut_long = 0, kept = 0;
    mnote *n = im->notes;
    for (int i = 0; i < im->count; i++) {
        mnote x = n[i];
        if (x.start >= max_steps) {
            late++;
            continue;
        }
        int lim = max_steps - x.start < SONG_MAX_STEPS ? max_steps - x.start : SONG_MAX_STEPS;
        if (x.len > lim)
            x.len = lim, cut_long++;
        ins[x.instr].notes++;
        n[kept++] = x;
    }
    if (late)
        diag_warning(path, 0, "%d notes after bar %d are dropped: a song is at most %d bars here (65535 steps, %d s)",
                     late, max_bars, max_bars, SONG_MAX_SECONDS);
    if (cut_long)
        diag_warning(path, 0, "%d notes longer than %d steps (or past the song's end) are cut short", cut_long,
                     SONG_MAX_STEPS);

    /* at most SONG_MAX_INSTR instruments: those with the fewest notes go */
    int order[16 + DRUM_COUNT], nused = 0;
    for (int i = 0; i < 16 + DRUM_COUNT; i++)
        if (ins[i].notes)
            order[nused++] = i;
    sort_ins = ins;
    qsort(order, (size_t)nused, sizeof *order, cmp_instr);
    if (nused > SONG_MAX_INSTR) {
        int dropped = 0;
        for (int k = SONG_MAX_INSTR; k < nused; k++)
            dropped += ins[order[k]].notes, ins[order[k]].notes = 0;
        diag_warning(path, 0, "%d channels and drum sounds, more than the %d instruments a song holds: the %d "
                     "quietest are dropped (%d notes)", nused, SONG_MAX_INSTR, nused - SONG_MAX_INSTR, dropped);
        int k = 0;
        for (int i = 0; i < kept; i++)
            if (ins[n[i].instr].notes)
                n[k++] = n[i];
        kept = k;
    }

    /* sorted by instrument and time; doubles merged; at most MIDI_MAX_LANES at once and 255 in
     * a bar on an instrument (a pattern's own limit) */
    if (kept)
        qsort(n, (size_t)kept, sizeof *n, cmp_note);
    int count = 0, crowded = 0, last = 0;
    int ends[MIDI_MAX_LANES], nends = 0, bar_idx = -1, in_bar = 0, prev_instr = -1;
    for (int i = 0; i < kept; i++) {
        mnote x = n[i];
        if (count && n[count - 1].instr == x.instr && n[count - 1].start == x.start && n[count - 1].pitch == x.pitch) {
            im->merged++;
            continue;
        }
        if (x.instr != prev_instr)
            prev_instr = x.instr, nends = 0, bar_idx = -1;
        for (int k = 0; k < nends;)
            if (ends[k] <= x.start)
                ends[k] = ends[--nends];
            else
                k++;
        if (x.start / steps != bar_idx)
            bar_idx = x.start / steps, in_bar = 0;
        if (nends == MIDI_MAX_LANES || in_bar == 255) {
            crowded++;
            continue;
        }
        ends[nends++] = x.start + x.len;
        in_bar++;
        if (nends > ins[x.instr].poly)
            ins[x.instr].poly = nends;
        ins[x.instr].used = 1;
        last = x.start + x.len > last ? x.start + x.len : last;
        n[count++] = x;
    }
    if (im->merged)
        diag_warning(path, 0, "%d doubled notes (one key struck twice on one step of an instrument) played once",
                     im->merged);
    if (crowded)
        diag_warning(path, 0, "%d notes dropped where more than %d sound at once, or %d fall in one bar, on one "
                     "instrument", crowded, MIDI_MAX_LANES, 255);
    if (!count) {
        diag_error(path, 0, "no notes in the file");
        return 1;
    }

    /* the whole song if some chunk length fits it; if none does, the longest start of the song
     * that fits (a binary search over bars: one bar always fits) */
    chunk *ch = malloc(sizeof *ch * (size_t)(SONG_MAX_EVENTS + 1));
    if (!ch) {
        diag_error(path, 0, "out of memory");
        return 1;
    }
    int nch = 0, npat = 0, cbars = 1, full = (last + steps - 1) / steps, best = full;
    if (!fits(n, count, steps, full * steps, ch, &nch, &npat, &cbars)) {
        int lo = 1, hi = full - 1;
        while (lo < hi) {
            int mid = (lo + hi + 1) / 2;
            if (fits(n, count, steps, mid * steps, ch, &nch, &npat, &cbars))
                lo = mid;
            else
                hi = mid - 1;
        }
        best = lo;
        if (!fits(n, count, steps, best * steps, ch, &nch, &npat, &cbars)) { /* not reached: a bar fits */
            diag_error(path, 0, "%d notes do not fit a song", count);
            free(ch);
            return 1;
        }
    }
    if (best < full) {
        int dropped = 0;
        last = 0;
        for (int i = 0; i < count; i++)
            if (n[i].start >= best * steps)
                dropped++;
            else
                last = n[i].start + n[i].len > last ? n[i].start + n[i].len : last;
        diag_warning(path, 0, "%d notes from bar %d on are dropped: more would not fit a song (at most %d patterns, "
                     "%d placed, %d notes in patterns, %d played)", dropped, best, SONG_MAX_PATTERNS, SONG_MAX_PLACES,
                     SONG_MAX_NOTES, SONG_MAX_EVENTS);
    }

    for (int i = 0; i < 16 + DRUM_COUNT; i++)
        if (ins[i].used) {
            if (i >= 16) {
                ins[i].patch = -1 - (i - 16);
                snprintf(ins[i].name, sizeof ins[i].name, "%s", drums[i - 16].name);
            } else {
                ins[i].patch = family_patch[im->program[i] < 0 ? 0 : im->program[i] / 8];
                snprintf(ins[i].name, sizeof ins[i].name, "ch%d_%s", i + 1, patches[ins[i].patch].name);
            }
        }
    int len = cbars * steps, bars = (last + steps - 1) / steps;
    bars = bars < 1 ? 1 : bars > max_bars ? max_bars : bars;
    fputs("# imported from ", out);
    write_comment_path(out, path);
    fprintf(out, ": %d notes, %d-bar patterns\n", count, cbars);
    fprintf(out, "tempo %d\nbeats %d\nsteps %d\nlength %d\n\n", tempo, beats, steps, bars);
    for (int i = 0; i < 16 + DRUM_COUNT; i++)
        if (ins[i].used) {
            if (i < 16)
                fprintf(out, "instrument %s   # channel %d, program %d\n%s", ins[i].name, i + 1,
                        im->program[i] < 0 ? 0 : im->program[i], patches[ins[i].patch].text);
            else
                fprintf(out, "instrument %s\n%s", ins[i].name, drums[i - 16].text);
            if (i < 16)
                fprintf(out, "  poly %d\n", ins[i].poly < 1 ? 1 : ins[i].poly > 16 ? 16 : ins[i].poly);
            fputs("\n", out);
        }
    int rung = 0;
    for (int j = 0, written = 0; j < nch; j++)
        if (ch[j].pattern == written) {
            rung += write_pattern(out, n, &ch[j], ch[j].bar * len, steps, n[ch[j].first].instr >= 16);
            written++;
        }
    if (rung)
        diag_warning(path, 0, "%d notes ring past the %d steps a pattern holds: cut there", rung, SONG_MAX_STEPS);
    fputs("arrange\n", out);
    for (int j = 0; j < nch;) {
        int r = run_of(n, ch, nch, j, len);
        fprintf(out, "  %d %s p%d", ch[j].bar * cbars, ins[n[ch[j].first].instr].name, ch[j].pattern);
        if (r > 1)
            fprintf(out, " *%d", r);
        fputs("\n", out);
        j += r;
    }
    free(ch);
    return 0;
}

int midi_import(const char *path, FILE *out)
{
    size_t size = 0;
    uint8_t *d = read_file(path, &size);
    if (!d)
        return 1;
    importer *im = calloc(1, sizeof *im);
    int errors = 1;
    if (im) {
        im->path = path;
        for (int c = 0; c < 16; c++)
            im->program[c] = -1;
        errors = read_chunks(im, d, size) || import(im, out);
        free(im->notes);
        free(im->tempo);
        free(im->sig);
        free(im);
    } else {
        diag_error(path, 0, "out of memory");
    }
    free(d);
    return errors;
}
