/* song: the text form's parser (docs/song.md), the binary writer and name lookups. Editor
 * side only: the release reads the binary form with song_from_binary, which lives in synth.c
 * with the rest of what playing needs. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "song_text.h"
#include "synth.h"
#include "diag.h"
#include "hlmath.h"

/* ---- parameters: names, defaults, ranges ---- */

static const char *const param_names[SP_COUNT] = {
    [SP_WAVE] = "wave", [SP_UNISON] = "unison", [SP_DETUNE] = "detune", [SP_SPREAD] = "spread",
    [SP_PW] = "pw", [SP_WAVE2] = "wave2", [SP_SEMI2] = "semi2", [SP_FINE2] = "fine2",
    [SP_LEVEL2] = "level2", [SP_TUNE] = "tune", [SP_ATTACK] = "attack", [SP_DECAY] = "decay",
    [SP_SUSTAIN] = "sustain", [SP_RELEASE] = "release", [SP_MATTACK] = "mattack",
    [SP_MDECAY] = "mdecay", [SP_MSUSTAIN] = "msustain", [SP_MRELEASE] = "mrelease",
    [SP_FILTER] = "filter", [SP_CUTOFF] = "cutoff", [SP_RESO] = "reso", [SP_ENVCUT] = "envcut",
    [SP_ENVPITCH] = "envpitch", [SP_KEYTRACK] = "keytrack", [SP_LFORATE] = "lforate",
    [SP_LFOPITCH] = "lfopitch", [SP_LFOCUT] = "lfocut", [SP_DRIVE] = "drive", [SP_GAIN] = "gain",
    [SP_PAN] = "pan", [SP_DELAY] = "delay", [SP_REVERB] = "reverb", [SP_POLY] = "poly",
    [SP_DELAY_TIME] = "delaytime", [SP_FEEDBACK] = "feedback", [SP_DELAY_DAMP] = "delaydamp",
    [SP_REVERB_TIME] = "reverbtime", [SP_REVERB_DAMP] = "reverbdamp", [SP_MASTER_GAIN] = "gain",
};

/* a new instrument, in bytes: one saw, 4 voices, attack 10 ms, decay 1 s, full sustain,
 * release 0.1 s, no filter; the master: delay 3 steps at 0.4, reverb 2.5 s */
static const uint8_t param_defaults[SP_COUNT] = {
    [SP_WAVE] = SYNTH_WAVE_SAW, [SP_UNISON] = 1, [SP_PW] = 128, [SP_SEMI2] = 128, [SP_FINE2] = 128,
    [SP_LEVEL2] = 128, [SP_TUNE] = 128, [SP_ATTACK] = 64, [SP_DECAY] = 191, [SP_SUSTAIN] = 255,
    [SP_RELEASE] = 128, [SP_MATTACK] = 0, [SP_MDECAY] = 191, [SP_MRELEASE] = 128,
    [SP_CUTOFF] = 255, [SP_ENVCUT] = 128, [SP_ENVPITCH] = 128, [SP_LFORATE] = 145,
    [SP_GAIN] = 200, [SP_PAN] = 128, [SP_POLY] = 4,
    [SP_DELAY_TIME] = 3, [SP_FEEDBACK] = 107, [SP_DELAY_DAMP] = 77, [SP_REVERB_TIME] = 217,
    [SP_REVERB_DAMP] = 102, [SP_MASTER_GAIN] = 200,
};

/* bytes a parameter may take (inclusive); the rest of the byte range is 0..255 */
static void param_bytes(int p, int *lo, int *hi)
{
    static const struct { uint8_t p, lo, hi; } r[] = {
        { SP_WAVE, 1, SYNTH_WAVE_COUNT - 1 }, { SP_WAVE2, 0, SYNTH_WAVE_COUNT - 1 },
        { SP_UNISON, 1, 4 }, { SP_FILTER, 0, SYNTH_FILTER_COUNT - 1 }, { SP_POLY, 1, 16 },
        { SP_DELAY_TIME, 1, 64 }, { SP_PAN, 1, 255 }, { SP_SEMI2, 80, 176 }, { SP_TUNE, 64, 192 },
        { SP_ENVPITCH, 0, 255 },
    };
    *lo = 0;
    *hi = 255;
    for (size_t i = 0; i < sizeof r / sizeof r[0]; i++)
        if (r[i].p == p) {
            *lo = r[i].lo;
            *hi = r[i].hi;
        }
}

static int is_enum(int p) { return p == SP_WAVE || p == SP_WAVE2 || p == SP_FILTER; }
static int is_int(int p) { return p == SP_UNISON || p == SP_POLY || p == SP_DELAY_TIME || is_enum(p); }
static int is_db(int p) { return p == SP_GAIN || p == SP_MASTER_GAIN; }

song_param song_param_by_name(const char *name, int master)
{
    int lo = master ? SP_INSTR_COUNT + 1 : SP_NONE + 1, hi = master ? SP_COUNT : SP_INSTR_COUNT;
    for (int p = lo; p < hi; p++)
        if (!strcmp(param_names[p], name))
            return (song_param)p;
    return SP_NONE;
}

/* ---- the parser ---- */

enum { BLK_NONE, BLK_INSTR, BLK_MASTER, BLK_PATTERN, BLK_ARRANGE, BLK_SKIP, BLK_COUNT };
enum { MAX_ERRORS = 50, MAX_LINE = 4096, MAX_TOKENS = 1024 };

/* arrangement lines wait for the end of the file: they may name later patterns */
typedef struct pending {
    int line, step, repeat, transpose, param, value;
    char target[SONG_NAME_MAX], pattern[SONG_NAME_MAX];
} pending;

typedef struct parser {
    song *s;
    const char *path;
    int line, errors, binary, stopped;
    int blk, cur, blocks_seen;
    int pat_len, pat_max;           /* explicit length (0: none), longest lane so far */
    int has_length;
    int npend;
    pending pend[SONG_MAX_PLACES + SONG_MAX_AUTO];
} parser;

/* a message's bytes that are not printable ASCII (the user's text quoted in it) as \xNN */
static void printable(char *msg, size_t size)
{
    char out[512];
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)msg; *p && k + 5 < sizeof out; p++) {
        if (*p >= 32 && *p < 127)
            out[k++] = (char)*p;
        else
            k += (size_t)snprintf(out + k, sizeof out - k, "\\x%02x", *p);
    }
    out[k] = 0;
    snprintf(msg, size, "%s", out);
}

static void err(parser *ps, const char *fmt, ...) HL_PRINTF(2, 3);
static void err(parser *ps, const char *fmt, ...)
{
    ps->errors++;
    if (ps->errors == MAX_ERRORS + 1) {
        diag_error(ps->path, ps->line, "too many errors, giving up on this file");
        ps->stopped = 1;
    } else if (ps->errors <= MAX_ERRORS) {
        char msg[512];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
        printable(msg, sizeof msg);
        diag_error(ps->path, ps->line, "%s", msg);
    }
}

static void warn(parser *ps, const char *fmt, ...) HL_PRINTF(2, 3);
static void warn(parser *ps, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    printable(msg, sizeof msg);
    diag_report(DIAG_WARNING, ps->path, ps->line, 0, "%s", msg);
}

/* plain decimals only: no hex, inf or nan */
static int parse_num(const char *t, double *out)
{
    const char *p = t;
    int digits = 0;
    if (*p == '+' || *p == '-')
        p++;
    for (; *p >= '0' && *p <= '9'; p++)
        digits++;
    if (*p == '.')
        for (p++; *p >= '0' && *p <= '9'; p++)
            digits++;
    if (digits && (*p == 'e' || *p == 'E')) {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!(*p >= '0' && *p <= '9'))
            return 0;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (!digits || *p)
        return 0;
    *out = strtod(t, NULL);
    return *out > -1e9 && *out < 1e9;
}

static int parse_int(const char *t, int lo, int hi, int *out)
{
    double d;
    if (!parse_num(t, &d) || d != (double)(int)d || d < lo || d > hi)
        return 0;
    *out = (int)d;
    return 1;
}

static int valid_name(const char *t)
{
    size_t n = strlen(t);
    if (n == 0 || n >= SONG_NAME_MAX || !((*t >= 'a' && *t <= 'z') || (*t >= 'A' && *t <= 'Z') || *t == '_'))
        return 0;
    for (; *t; t++)
        if (!((*t >= 'a' && *t <= 'z') || (*t >= 'A' && *t <= 'Z') || (*t >= '0' && *t <= '9') || *t == '_'))
            return 0;
    return 1;
}

/* A value in the parameter's unit to the nearest byte. Returns -1 (after an error) when the
 * text is no value for it; out-of-range values are clamped with a warning. */
static int param_byte(parser *ps, int p, const char *t)
{
    static const char *const waves[SYNTH_WAVE_COUNT] = { "off", "saw", "square", "triangle", "sine", "noise" };
    static const char *const filters[SYNTH_FILTER_COUNT] = { "off", "lp", "bp", "hp" };
    int lo, hi;
    param_bytes(p, &lo, &hi);
    if (is_enum(p)) {
        const char *const *names = p == SP_FILTER ? filters : waves;
        for (int b = lo; b <= hi; b++)
            if (!strcmp(t, names[b]) || (b == SYNTH_WAVE_SQUARE && p != SP_FILTER && !strcmp(t, "pulse")))
                return b;
        err(ps, "'%s' is not a %s", t, p == SP_FILTER ? "filter (off, lp, bp, hp)"
                                                      : "wave (saw, square, triangle, sine, noise)");
        return -1;
    }
    double x;
    if (is_db(p) && (!strcmp(t, "off") || !strcmp(t, "-inf")))
        return 0;
    if (!parse_num(t, &x)) {
        err(ps, "'%s' is not a number (for %s)", t, param_names[p]);
        return -1;
    }
    if (is_int(p) && x != (double)(int)x) {
        err(ps, "%s takes a whole number, not '%s'", param_names[p], t);
        return -1;
    }
    if (is_db(p)) { /* 0.3 dB a byte, byte 200 = 0 dB */
        int b = (int)m_floor((float)x / 0.3f + 200.5f);
        if (b < 1 || b > 255)
            warn(ps, "%s %s dB is out of range (-59.7..16.5, or off), clamped", param_names[p], t);
        return b < 1 ? 1 : b > 255 ? 255 : b;
    }
    int best = lo;
    float bd = 1e30f;
    for (int b = lo; b <= hi; b++) {
        float d = m_abs(synth_param_value(p, (float)b) - (float)x);
        if (d < bd) {
            bd = d;
            best = b;
        }
    }
    float vlo = synth_param_value(p, (float)lo), vhi = synth_param_value(p, (float)hi);
    float tol = 1e-3f * (m_abs(vhi - vlo) + 1.0f);
    if ((float)x < vlo - tol || (float)x > vhi + tol)
        warn(ps, "%s %s is out of range, clamped", param_names[p], t);
    return best;
}

/* "amp A D S R" and the like: one name for several parameters, each value optional */
static const struct { const char *name; uint8_t master, first, count; } groups[] = {
    { "osc", 0, SP_WAVE, 4 },       /* wave unison detune spread */
    { "osc2", 0, SP_WAVE2, 2 },     /* wave2 semi2, then level2 (below) */
    { "amp", 0, SP_ATTACK, 4 },
    { "env", 0, SP_MATTACK, 4 },
    { "filter", 0, SP_FILTER, 3 },  /* type cutoff reso */
    { "lfo", 0, SP_LFORATE, 3 },    /* rate pitch cut */
    { "delay", 1, SP_DELAY_TIME, 3 },
    { "reverb", 1, SP_REVERB_TIME, 2 },
};

/* the first parameter a word names (SP_NONE if none), and how many values it takes */
static int param_word(const char *w, int master, int *count)
{
    *count = 1;
    for (size_t g = 0; g < sizeof groups / sizeof groups[0]; g++)
        if (groups[g].master == master && !strcmp(groups[g].name, w)) {
            *count = groups[g].count + (groups[g].first == SP_WAVE2);
            return groups[g].first;
        }
    return song_param_by_name(w, master);
}

static void set_params(parser *ps, uint8_t *row, char **tok, int n, int master)
{
    for (int i = 0; i < n;) {
        int count, dummy, first = param_word(tok[i], master, &count);
        if (!first) {
            err(ps, "unknown %s parameter '%s'", master ? "master" : "instrument", tok[i]);
            return;
        }
        int k = 0;
        for (i++; k < count && i < n && !param_word(tok[i], master, &dummy); k++, i++) {
            int p = first == SP_WAVE2 && k == 2 ? SP_LEVEL2 : first + k;
            int b = param_byte(ps, p, tok[i]);
            if (b < 0)
                return;
            row[p] = (uint8_t)b;
        }
        if (!k) {
            err(ps, "'%s' needs a value", tok[i - 1]);
            return;
        }
    }
}

/* "C4", "F#3", "Bb2", "C-1"; x is C4 at the default velocity, X is C4 accented */
static int parse_note(const char *t, size_t n, int *note)
{
    static const int base[7] = { 9, 11, 0, 2, 4, 5, 7 }; /* A..G */
    if (n == 1 && (*t == 'x' || *t == 'X')) {
        *note = 60;
        return 1;
    }
    if (n < 2 || *t < 'A' || *t > 'G')
        return 0;
    int v = base[*t - 'A'], i = 1, oct = 0, neg = 0;
    if (t[i] == '#' || t[i] == 'b')
        v += t[i++] == '#' ? 1 : -1;
    if (i < (int)n && t[i] == '-') {
        neg = 1;
        i++;
    }
    if (i >= (int)n)
        return 0;
    for (; i < (int)n; i++) {
        if (t[i] < '0' || t[i] > '9' || oct > 10)
            return 0;
        oct = oct * 10 + t[i] - '0';
    }
    *note = v + 12 * ((neg ? -oct : oct) + 1);
    return 2;
}

/* "BAR" or "BAR:STEP" */
static int parse_time(parser *ps, const char *t, int *step)
{
    char buf[32];
    int bar, st = 0;
    const char *c = strchr(t, ':');
    size_t n = c ? (size_t)(c - t) : strlen(t);
    if (n >= sizeof buf)
        return 0;
    memcpy(buf, t, n);
    buf[n] = 0;
    if (!parse_int(buf, 0, 4095, &bar) || (c && !parse_int(c + 1, 0, ps->s->steps - 1, &st)))
        return 0;
    *step = bar * ps->s->steps + st;
    return *step <= 65535;
}

/* one lane of a pattern: tokens laid one after the other from step 0 */
static void parse_lane(parser *ps, char **tok, int n)
{
    song *s = ps->s;
    song_pattern *pt = &s->pattern[ps->cur];
    int pos = 0, held = -1, nheld = 0; /* the notes '_' extends */
    int i = 0;
    if (tok[0][0] == '@') { /* "@BAR" or "@BAR:STEP": the lane starts there */
        if (!parse_time(ps, tok[0] + 1, &pos) || pos >= SONG_MAX_STEPS) {
            err(ps, "'%s' is no start inside a pattern ('@2' for bar 2, '@2:8' for its step 8)", tok[0]);
            return;
        }
        i = 1;
    }
    for (; i < n; i++) {
        char *t = tok[i];
        if (!strcmp(t, "|")) {
            if (pos % s->steps)
                warn(ps, "bar line '|' off the bar (at step %d, bars are %d steps)", pos, s->steps);
            continue;
        }
        /* split off ":LEN" and "@VEL" */
        int len = 1, vel = 100;
        char *c = t + strcspn(t, ":@");
        size_t base = (size_t)(c - t);
        while (*c) {
            char kind = *c, *e = c + 1 + strcspn(c + 1, ":@"), save = *e;
            *e = 0;
            int ok = kind == ':' ? parse_int(c + 1, 1, SONG_MAX_STEPS, &len) : parse_int(c + 1, 1, 127, &vel);
            *e = save;
            if (!ok) {
                err(ps, kind == ':' ? "bad length in '%s' (1..256 steps)" : "bad velocity in '%s' (1..127)", t);
                return;
            }
            c = e;
        }
        if (base == 1 && *t == '.') {
            pos += len;
            held = -1;
        } else if (base == 1 && *t == '_') {
            if (held < 0) {
                err(ps, "'_' holds a note, but no note comes before it");
                return;
            }
            for (int k = 0; k < nheld; k++)
                s->note[held + k].len = (uint16_t)m_min(s->note[held + k].len + len, SONG_MAX_STEPS);
            pos += len;
        } else {
            held = s->nnotes;
            nheld = 0;
            if (!base || t[base - 1] == '+') {
                err(ps, "'%s' is not a note or chord", t);
                return;
            }
            for (size_t a = 0; a < base;) { /* C4+E4+G4: a chord */
                size_t b = a + strcspn(t + a, "+");
                int note, r = parse_note(t + a, (b < base ? b : base) - a, &note);
                if (!r) {
                    t[base] = 0;
                    err(ps, "'%s' is not a note (C4, F#3, Bb2, x), a rest '.' or a hold '_'", t);
                    return;
                }
                if (note < 0 || note > 127) {
                    t[base] = 0;
                    err(ps, "note '%s' out of range (C-1..G9)", t);
                    return;
                }
                if (s->nnotes >= SONG_MAX_NOTES || pt->count >= 255) {
                    err(ps, pt->count >= 255 ? "more than 255 notes in one pattern" : "more than 4096 notes in the song");
                    return;
                }
                song_note *nt = &s->note[s->nnotes++];
                nt->step = (uint16_t)m_min(pos, SONG_MAX_STEPS - 1);
                nt->len = (uint16_t)len;
                nt->note = (uint8_t)note;
                nt->vel = (uint8_t)(t[0] == 'X' && base == 1 && vel == 100 ? 127 : vel);
                pt->count++;
                nheld++;
                a = b + 1;
            }
            if (pos >= SONG_MAX_STEPS) {
                err(ps, "lane runs past %d steps, the longest a pattern can be", SONG_MAX_STEPS);
                return;
            }
            pos += len;
        }
    }
    int limit = ps->pat_len ? ps->pat_len : SONG_MAX_STEPS;
    if (pos > limit) {
        err(ps, "lane is %d steps long, longer than its pattern (%d)", pos, limit);
        return;
    }
    ps->pat_max = pos > ps->pat_max ? pos : ps->pat_max;
}

/* closes the pattern being read: its length, and its notes sorted by step */
static void end_pattern(parser *ps)
{
    song *s = ps->s;
    song_pattern *pt = &s->pattern[ps->cur];
    int bar = s->steps;
    pt->steps = (uint16_t)(ps->pat_len ? ps->pat_len : m_min((ps->pat_max + bar - 1) / bar * bar, SONG_MAX_STEPS));
    if (!pt->steps)
        pt->steps = (uint16_t)bar;
    song_note *n = &s->note[pt->first];
    for (int i = 1; i < pt->count; i++)
        for (int k = i; k > 0 && n[k - 1].step > n[k].step; k--) {
            song_note t = n[k];
            n[k] = n[k - 1];
            n[k - 1] = t;
        }
}

static void end_block(parser *ps)
{
    if (ps->blk == BLK_PATTERN)
        end_pattern(ps);
    ps->blk = BLK_NONE;
}

static void parse_arrange(parser *ps, char **tok, int n)
{
    pending pd = { .line = ps->line, .repeat = 1 };
    if (n < 3) {
        err(ps, "expected 'BAR INSTRUMENT PATTERN' or 'BAR INSTRUMENT param=value'");
        return;
    }
    if (!parse_time(ps, tok[0], &pd.step)) {
        err(ps, "'%s' is not a bar ('12', or '12:8' for step 8 of bar 12)", tok[0]);
        return;
    }
    snprintf(pd.target, sizeof pd.target, "%s", tok[1]);
    int master = !strcmp(tok[1], "master");
    if (strchr(tok[2], '=')) { /* automation keys */
        for (int i = 2; i < n; i++) {
            char *eq = strchr(tok[i], '=');
            if (!eq) {
                err(ps, "expected param=value, not '%s'", tok[i]);
                return;
            }
            *eq = 0;
            pd.param = song_param_by_name(tok[i], master);
            if (!pd.param) {
                err(ps, "unknown %s parameter '%s'", master ? "master" : "instrument", tok[i]);
                return;
            }
            if (is_int(pd.param)) {
                err(ps, "'%s' cannot be automated (only continuous parameters can)", tok[i]);
                return;
            }
            if ((pd.value = param_byte(ps, pd.param, eq + 1)) < 0)
                return;
            if (ps->npend >= SONG_MAX_PLACES + SONG_MAX_AUTO) {
                err(ps, "too many arrangement lines");
                return;
            }
            ps->pend[ps->npend++] = pd;
        }
        return;
    }
    if (master) {
        err(ps, "the master bus plays no patterns, only takes param=value keys");
        return;
    }
    snprintf(pd.pattern, sizeof pd.pattern, "%s", tok[2]);
    for (int i = 3; i < n; i++) {
        const char *t = tok[i];
        if (t[0] == '*' && parse_int(t + 1, 1, 255, &pd.repeat))
            continue;
        if ((t[0] == '+' || t[0] == '-') && parse_int(t, -64, 64, &pd.transpose))
            continue;
        err(ps, "'%s' is neither a repeat (*4) nor a transposition (+7, -12)", t);
        return;
    }
    if (ps->npend >= SONG_MAX_PLACES + SONG_MAX_AUTO) {
        err(ps, "too many arrangement lines");
        return;
    }
    ps->pend[ps->npend++] = pd;
}

static void parse_header(parser *ps, char **tok, int n)
{
    song *s = ps->s;
    end_block(ps);
    ps->blocks_seen = 1;
    ps->blk = BLK_SKIP; /* until the header proves good */
    if (!strcmp(tok[0], "master") || !strcmp(tok[0], "arrange")) {
        if (n > 1)
            err(ps, "'%s' takes nothing after it", tok[0]);
        ps->blk = tok[0][0] == 'm' ? BLK_MASTER : BLK_ARRANGE;
        return;
    }
    int instr = tok[0][0] == 'i';
    if (n < 2 || !valid_name(tok[1]) || !strcmp(tok[1], "master")) {
        if (n < 2)
            err(ps, "'%s' needs a name", tok[0]);
        else
            err(ps, "bad name '%s' (letters, digits and _, up to %d; not 'master')", tok[1], SONG_NAME_MAX - 1);
        return;
    }
    if (instr) {
        int base = -1;
        if (n == 4 && !strcmp(tok[2], "like") && (base = song_find_instr(s, tok[3])) < 0) {
            err(ps, "unknown instrument '%s' (it must come before)", tok[3]);
            return;
        }
        if (n != 2 && n != 4) {
            err(ps, "expected 'instrument NAME' or 'instrument NAME like OTHER'");
            return;
        }
        if (song_find_instr(s, tok[1]) >= 0) {
            err(ps, "instrument '%s' is defined twice", tok[1]);
            return;
        }
        if (s->ninstr >= SONG_MAX_INSTR) {
            err(ps, "more than 16 instruments");
            return;
        }
        ps->cur = s->ninstr++;
        snprintf(s->instr_name[ps->cur], SONG_NAME_MAX, "%s", tok[1]);
        memcpy(s->param[ps->cur], base >= 0 ? s->param[base] : param_defaults, SP_COUNT);
        memset(s->param[ps->cur] + SP_INSTR_COUNT, 0, SP_COUNT - SP_INSTR_COUNT);
        ps->blk = BLK_INSTR;
        return;
    }
    int len = 0;
    if (n > 3 || (n == 3 && !parse_int(tok[2], 1, SONG_MAX_STEPS, &len))) {
        err(ps, "expected 'pattern NAME' or 'pattern NAME STEPS' (1..256)");
        return;
    }
    if (song_find_pattern(s, tok[1]) >= 0) {
        err(ps, "pattern '%s' is defined twice", tok[1]);
        return;
    }
    if (s->npatterns >= SONG_MAX_PATTERNS) {
        err(ps, "more than 128 patterns");
        return;
    }
    ps->cur = s->npatterns++;
    snprintf(s->pattern_name[ps->cur], SONG_NAME_MAX, "%s", tok[1]);
    s->pattern[ps->cur].first = (uint16_t)s->nnotes;
    ps->pat_len = len;
    ps->pat_max = 0;
    ps->blk = BLK_PATTERN;
}

static void parse_song_key(parser *ps, char **tok, int n)
{
    static const struct { const char *name; int lo, hi; } keys[] = {
        { "tempo", 30, 255 }, { "beats", 1, 16 }, { "steps", 1, 64 }, { "length", 1, 4095 },
    };
    song *s = ps->s;
    int k = 0, v;
    while (strcmp(keys[k].name, tok[0]))
        k++;
    if (ps->blocks_seen) {
        err(ps, "'%s' belongs at the top of the file, before the first block", tok[0]);
        return;
    }
    if (n != 2 || !parse_int(tok[1], keys[k].lo, keys[k].hi, &v)) {
        err(ps, "'%s' takes one whole number, %d..%d", tok[0], keys[k].lo, keys[k].hi);
        return;
    }
    if (k == 0)
        s->tempo = (uint8_t)v;
    else if (k == 1)
        s->beats = (uint8_t)v;
    else if (k == 2)
        s->steps = (uint8_t)v;
    else {
        s->bars = (uint16_t)v;
        ps->has_length = 1;
    }
}

static void parse_line(parser *ps, char *line)
{
    char *tok[MAX_TOKENS];
    int n = 0;
    for (char *p = line; *p;) {
        while (*p == ' ' || *p == '\t' || *p == '\r')
            p++;
        if (!*p || *p == '#' || *p == ';')
            break;
        if (n == MAX_TOKENS) {
            err(ps, "more than 1024 words on one line");
            return;
        }
        tok[n++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r')
            p++;
        if (*p)
            *p++ = 0;
    }
    if (!n)
        return;
    const char *w = tok[0];
    if (!strcmp(w, "instrument") || !strcmp(w, "pattern") || !strcmp(w, "master") || !strcmp(w, "arrange"))
        parse_header(ps, tok, n);
    else if (!strcmp(w, "tempo") || !strcmp(w, "beats") || !strcmp(w, "steps") || !strcmp(w, "length"))
        parse_song_key(ps, tok, n);
    else if (ps->blk == BLK_INSTR)
        set_params(ps, ps->s->param[ps->cur], tok, n, 0);
    else if (ps->blk == BLK_MASTER)
        set_params(ps, ps->s->param[SONG_MASTER], tok, n, 1);
    else if (ps->blk == BLK_PATTERN)
        parse_lane(ps, tok, n);
    else if (ps->blk == BLK_ARRANGE)
        parse_arrange(ps, tok, n);
    else if (ps->blk == BLK_NONE)
        err(ps, "'%s' outside any block (instrument, pattern, master, arrange)", w);
}

/* the arrangement's names, now that every pattern is known */
static void resolve(parser *ps)
{
    song *s = ps->s;
    int end = 0, events = 0, last = ps->line;
    for (int i = 0; i < ps->npend && !ps->stopped; i++) {
        pending *pd = &ps->pend[i];
        ps->line = pd->line;
        int master = !strcmp(pd->target, "master"), in = master ? SONG_MASTER : song_find_instr(s, pd->target);
        if (in < 0) {
            err(ps, "unknown instrument '%s'", pd->target);
            continue;
        }
        if (pd->param) {
            if (s->nauto >= SONG_MAX_AUTO) {
                err(ps, "more than 256 automation keys");
                continue;
            }
            s->autom[s->nauto++] = (song_auto){ (uint16_t)pd->step, (uint8_t)in, (uint8_t)pd->param, (uint8_t)pd->value };
            continue;
        }
        int pat = song_find_pattern(s, pd->pattern);
        if (pat < 0) {
            err(ps, "unknown pattern '%s'", pd->pattern);
            continue;
        }
        const song_pattern *pt = &s->pattern[pat];
        int lo = 127, hi = 0;
        for (int k = 0; k < pt->count; k++) {
            lo = m_min(lo, s->note[pt->first + k].note);
            hi = m_max(hi, s->note[pt->first + k].note);
        }
        if (pt->count && (lo + pd->transpose < 0 || hi + pd->transpose > 127)) {
            err(ps, "transposing '%s' takes its notes out of range", pd->pattern);
            continue;
        }
        if (s->nplaces >= SONG_MAX_PLACES) {
            err(ps, "more than 512 patterns placed");
            continue;
        }
        int stop = pd->step + pd->repeat * pt->steps;
        if (stop > 65535) {
            err(ps, "'%s' plays past the end of time", pd->pattern);
            continue;
        }
        s->place[s->nplaces++] = (song_place){ (uint16_t)pd->step, (uint8_t)in, (uint8_t)pat,
                                               (uint8_t)pd->repeat, (int8_t)pd->transpose };
        end = m_max(end, stop);
        events += pd->repeat * pt->count;
    }
    if (!ps->has_length)
        s->bars = (uint16_t)m_min((end + s->steps - 1) / s->steps, 65535);
    for (int i = 1; i < s->nplaces; i++) /* in time order: the binary form stores differences */
        for (int k = i; k > 0 && s->place[k - 1].step > s->place[k].step; k--) {
            song_place t = s->place[k];
            s->place[k] = s->place[k - 1];
            s->place[k - 1] = t;
        }
    if (s->bars * s->steps > 65535 || song_length_seconds(s) > SONG_MAX_SECONDS)
        err(ps, "the song is %d bars (%.0f s): at most 65535 steps and %d s", s->bars, song_length_seconds(s),
            SONG_MAX_SECONDS);
    ps->line = last;
    if (!s->bars && !ps->stopped)
        err(ps, "the song is empty: place patterns in 'arrange', or give a 'length'");
    if (events > SONG_MAX_EVENTS) {
        err(ps, "the arrangement plays %d notes, more than the %d the synth holds", events, SONG_MAX_EVENTS);
    }
    /* automation grouped by (instr, param), in time order within a group */
    for (int i = 1; i < s->nauto; i++)
        for (int k = i; k > 0; k--) {
            song_auto *a = &s->autom[k - 1], *b = &s->autom[k];
            if ((a->instr << 8 | a->param) * 65536 + a->step <= (b->instr << 8 | b->param) * 65536 + b->step)
                break;
            song_auto t = *a;
            *a = *b;
            *b = t;
        }
}

int song_parse(song *out, const char *path, const char *text, size_t len)
{
    parser *ps = calloc(1, sizeof *ps);
    if (!ps) {
        diag_error(path, 0, "out of memory");
        return 1;
    }
    song *s = out;
    memset(s, 0, sizeof *s);
    s->tempo = 120;
    s->beats = 4;
    s->steps = 16;
    memcpy(s->param[SONG_MASTER], param_defaults, SP_COUNT);
    memset(s->param[SONG_MASTER], 0, SP_INSTR_COUNT);
    ps->s = s;
    ps->path = path;
    if (len >= 3 && !memcmp(text, "\xef\xbb\xbf", 3)) { /* UTF-8 BOM */
        text += 3;
        len -= 3;
    }
    if (!len)
        err(ps, "empty file");
    char *line = malloc(MAX_LINE + 1);
    for (size_t i = 0; line && i < len && !ps->stopped;) {
        size_t e = i;
        while (e < len && text[e] != '\n')
            e++;
        ps->line++;
        int bad = 0;
        for (size_t k = i; k < e; k++)
            bad |= ((unsigned char)text[k] < 0x20 && text[k] != '\t' && text[k] != '\r') || text[k] == 0x7f;
        if (bad) {
            err(ps, "binary data (control characters) in a text file");
            if (++ps->binary == 3) {
                diag_report(DIAG_NOTE, path, ps->line, 0, "skipping the rest of the file");
                ps->stopped = 1;
            }
        } else if (e - i > MAX_LINE) {
            err(ps, "line longer than 4096 characters");
        } else {
            memcpy(line, text + i, e - i);
            line[e - i] = 0;
            parse_line(ps, line);
        }
        i = e + 1;
    }
    free(line);
    end_block(ps);
    resolve(ps);
    int errors = ps->errors;
    free(ps);
    return errors;
}

int song_reload(song *cur, const char *path, const char *text, size_t len)
{
    song *tmp = malloc(sizeof *tmp);
    if (!tmp) {
        diag_error(path, 0, "out of memory");
        return 1;
    }
    int errors = song_parse(tmp, path, text, len);
    if (!errors)
        *cur = *tmp;
    free(tmp);
    return errors;
}

double song_length_seconds(const song *s)
{
    return s->tempo ? s->bars * s->beats * 60.0 / s->tempo : 0.0;
}

int song_find_instr(const song *s, const char *name)
{
    for (int i = 0; i < s->ninstr; i++)
        if (!strcmp(s->instr_name[i], name))
            return i;
    return -1;
}

int song_find_pattern(const song *s, const char *name)
{
    for (int i = 0; i < s->npatterns; i++)
        if (!strcmp(s->pattern_name[i], name))
            return i;
    return -1;
}

/* ---- the binary form (read back by song_from_binary in synth.c) ---- */

/* a note's length as one of the 15 common ones (song_from_binary's table), or 15 */
static int len_code(int len)
{
    static const uint16_t lens[15] = { 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 256 };
    int c = 0;
    while (c < 15 && lens[c] != len)
        c++;
    return c;
}

size_t song_to_binary(const song *s, uint8_t *buf, size_t cap)
{
    /* written twice: once to count, once (when it fits) for real */
    size_t n = 0;
    for (int pass = 0; pass < 2; pass++) {
#define PUT(x) (pass && n < cap ? (void)(buf[n++] = (uint8_t)(x)) : (void)n++)
        if (pass && n > cap)
            return n;
        n = 0;
        int head[11] = { s->tempo, s->beats, s->steps, s->bars & 255, s->bars >> 8, s->ninstr, s->npatterns,
                         s->nplaces & 255, s->nplaces >> 8, s->nauto & 255, s->nauto >> 8 };
        for (int i = 0; i < 11; i++)
            PUT(head[i]);
        for (int p = SP_INSTR_COUNT + 1; p < SP_COUNT; p++)
            PUT(s->param[SONG_MASTER][p]);
        for (int r = 0; r < s->ninstr; r++)
            for (int p = 1; p < SP_INSTR_COUNT; p++)
                PUT(s->param[r][p]);
        for (int i = 0; i < s->npatterns; i++) {
            const song_pattern *pt = &s->pattern[i];
            PUT(pt->steps - 1);
            PUT(pt->count);
            for (int j = 0, step = 0; j < pt->count; j++) {
                const song_note *nt = &s->note[pt->first + j];
                int d = nt->step - step, c = len_code(nt->len);
                PUT((d < 15 ? d : 15) << 4 | c);
                if (d >= 15)
                    PUT(d);
                if (c == 15)
                    PUT(nt->len - 1);
                PUT(nt->note | (nt->vel != 100) << 7);
                if (nt->vel != 100)
                    PUT(nt->vel);
                step = nt->step;
            }
        }
        for (int i = 0, step = 0; i < s->nplaces; i++) {
            const song_place *pl = &s->place[i];
            int d = pl->step - step;
            step = pl->step;
            for (; d >= 128; d >>= 7)
                PUT((d & 127) | 128);
            PUT(d);
            PUT(pl->instr);
            PUT(pl->pattern);
            PUT(pl->repeat);
            PUT((uint8_t)pl->transpose);
        }
        for (int i = 0; i < s->nauto; i++) {
            const song_auto *a = &s->autom[i];
            PUT(a->step & 255);
            PUT(a->step >> 8);
            PUT(a->instr);
            PUT(a->param);
            PUT(a->value);
        }
#undef PUT
        if (n > cap)
            return n;
    }
    return n;
}
