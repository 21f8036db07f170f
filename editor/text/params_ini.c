/* params_ini: scene parameter files (docs/formats.md) parsed with inih, and the INI
 * plumbing the project file shares: a line reader over memory that counts lines (the
 * Debian inih has no line numbers in its handler) and checks each line before inih sees it. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <ini.h>
#include "hlmath.h"
#include "glsl.h"
#include "params_ini.h"

#define SCAN_MAX_ERRORS 50 /* a binary file would otherwise print one error per line */
#define SCAN_LINE_MAX 250   /* longest line handed on, whatever inih's buffer (value copies fit 256) */
#define MAX_TOKENS 64

/* ---- messages ---- */

static void vreport(params_ini_scan *s, diag_level level, int line, int col, const char *fmt, va_list ap)
{
    char msg[768];
    vsnprintf(msg, sizeof msg, fmt, ap);
    diag_report(level, s->path, line, col, "%s", msg);
}

static void count_error(params_ini_scan *s, int line)
{
    if (++s->errors >= SCAN_MAX_ERRORS) {
        diag_report(DIAG_NOTE, s->path, line, 0, "too many errors, the rest of the file is skipped");
        s->stop = 1;
    }
}

static void scan_error_col(params_ini_scan *s, int line, int col, const char *fmt, ...) HL_PRINTF(4, 5);
static void scan_error_col(params_ini_scan *s, int line, int col, const char *fmt, ...)
{
    if (s->stop)
        return;
    va_list ap;
    va_start(ap, fmt);
    vreport(s, DIAG_ERROR, line, col, fmt, ap);
    va_end(ap);
    count_error(s, line);
}

void params_ini_error(params_ini_scan *s, int line, const char *fmt, ...)
{
    if (s->stop)
        return;
    va_list ap;
    va_start(ap, fmt);
    vreport(s, DIAG_ERROR, line, 0, fmt, ap);
    va_end(ap);
    count_error(s, line);
}

void params_ini_warn(params_ini_scan *s, int line, const char *fmt, ...)
{
    if (s->stop)
        return;
    va_list ap;
    va_start(ap, fmt);
    vreport(s, DIAG_WARNING, line, 0, fmt, ap);
    va_end(ap);
}

/* at most len bytes of s, stopping at a NUL */
static const char *shown_n(char *buf, size_t size, const char *s, size_t len)
{
    size_t n = 0, i = 0, max = size > 4 ? size - 4 : 0;
    if (size == 0)
        return "";
    for (; i < len && s[i] && n < max; i++)
        buf[n++] = (unsigned char)s[i] >= 32 && (unsigned char)s[i] < 127 ? s[i] : '?';
    if (i < len && s[i] && size >= 4) {
        memcpy(buf + n, "...", 3);
        n += 3;
    }
    buf[n < size ? n : size - 1] = '\0';
    return buf;
}

const char *params_shown(char *buf, size_t size, const char *s)
{
    return shown_n(buf, size, s, (size_t)-1);
}

/* ---- words and numbers ---- */

static int is_digit(char c) { return c >= '0' && c <= '9'; }
static int is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

int params_parse_number(const char *s, float *out)
{
    const char *p = s;
    int digits = 0;
    if (*p == '+' || *p == '-')
        p++;
    while (is_digit(*p))
        p++, digits++;
    if (*p == '.') {
        p++;
        while (is_digit(*p))
            p++, digits++;
    }
    if (!digits)
        return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!is_digit(*p))
            return 0;
        while (is_digit(*p))
            p++;
    }
    if (*p)
        return 0;
    /* strtod in the "C" locale, which the hosts keep (no setlocale) */
    double v = strtod(s, NULL);
    if (!(v >= -3.4e38 && v <= 3.4e38))
        return 0;
    *out = (float)v;
    return 1;
}

int params_is_identifier(const char *s)
{
    if (!is_alpha(s[0]))
        return 0;
    size_t n = 1;
    while (is_alpha(s[n]) || is_digit(s[n]))
        n++;
    return s[n] == '\0' && n < PARAM_NAME_MAX;
}

/* splits buf in place on blanks; returns the token count, or -1 if more than max */
static int tokenize(char *buf, char **tok, int max)
{
    int n = 0;
    char *p = buf;
    for (;;) {
        while (is_blank(*p))
            p++;
        if (!*p)
            return n;
        if (n == max)
            return -1;
        tok[n++] = p;
        while (*p && !is_blank(*p))
            p++;
        if (*p)
            *p++ = '\0';
    }
}

static param_type type_from_word(const char *w)
{
    static const struct { const char *word; param_type type; } types[] = {
        { "float", PARAM_FLOAT }, { "int", PARAM_INT }, { "bool", PARAM_BOOL },
        { "vec3", PARAM_VEC3 }, { "color", PARAM_COLOR }, { "colour", PARAM_COLOR },
    };
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcmp(types[i].word, w) == 0)
            return types[i].type;
    return PARAM_NONE;
}

static interp interp_from_word(const char *w)
{
    for (int m = INTERP_STEP; m < INTERP_COUNT; m++)
        if (strcmp(interp_name((interp)m), w) == 0)
            return (interp)m;
    return INTERP_NONE;
}

/* 1 or 0 for a bool word, -1 if w is not one */
static int bool_from_word(const char *w)
{
    static const char *const yes[] = { "1", "true", "on", "yes" }, *const no[] = { "0", "false", "off", "no" };
    for (int i = 0; i < 4; i++) {
        if (strcmp(w, yes[i]) == 0)
            return 1;
        if (strcmp(w, no[i]) == 0)
            return 0;
    }
    return -1;
}

static int is_option_word(const char *w)
{
    return strcmp(w, "range") == 0 || strcmp(w, "step") == 0;
}

static int looks_numeric(const char *w)
{
    return is_digit(w[0]) || w[0] == '.' || w[0] == '-' || w[0] == '+';
}

static int is_integral(float x)
{
    return m_floor(x) == x;
}

/* ---- the line reader and the scan ---- */

enum { SEC_NONE, SEC_SKIP, SEC_OPEN };

typedef struct scan_reader {
    params_ini_scan *s;
    const char *text;
    size_t len, pos;
    int line;
    int sec; /* SEC_* for the lines that follow */
    int binary_lines;
} scan_reader;

/* index of the first ']' (or '=' / ':' when eq) before an inline " ;" comment, or -1 */
static long find_before_comment(const char *b, size_t n, int eq)
{
    int was_blank = 0;
    for (size_t i = 0; i < n; i++) {
        char c = b[i];
        if (eq ? (c == '=' || c == ':') : c == ']')
            return (long)i;
        if (c == ';' && was_blank)
            return -1;
        was_blank = is_blank(c);
    }
    return -1;
}

static void scan_section(scan_reader *r, const char *b, size_t n)
{
    params_ini_scan *s = r->s;
    long close = find_before_comment(b + 1, n - 1, 0);
    if (close < 0) {
        params_ini_error(s, r->line, "section header without its closing ']'");
        r->sec = SEC_SKIP; /* its entries would land in the wrong section */
        return;
    }
    size_t a = 1, e = 1 + (size_t)close;
    while (a < e && is_blank(b[a]))
        a++;
    while (e > a && is_blank(b[e - 1]))
        e--;
    char name[256];
    memcpy(name, b + a, e - a);
    name[e - a] = '\0';
    size_t rest = 2 + (size_t)close;
    while (rest < n && is_blank(b[rest]))
        rest++;
    if (rest < n && b[rest] != ';' && b[rest] != '#') {
        char shown[48];
        size_t junk = rest;
        while (junk < n && !(b[junk] == ';' && is_blank(b[junk - 1])))
            junk++;
        while (junk > rest && is_blank(b[junk - 1]))
            junk--;
        params_ini_error(s, r->line, "unexpected text '%s' after ']'",
                         shown_n(shown, sizeof shown, b + rest, junk - rest));
    }
    r->sec = s->section(s, name, r->line) ? SEC_OPEN : SEC_SKIP;
}

/* Hands inih one physical line, or an empty one in place of a line it must not see. */
static char *scan_read(char *str, int num, void *stream)
{
    scan_reader *r = stream;
    params_ini_scan *s = r->s;
    if (s->stop || r->pos >= r->len || num < 3)
        return NULL;
    const char *b = r->text + r->pos;
    size_t avail = r->len - r->pos;
    const char *nl = memchr(b, '\n', avail);
    size_t n = nl ? (size_t)(nl - b) : avail;
    r->pos += nl ? n + 1 : n;
    r->line++;
    strcpy(str, "\n");

    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)b[i];
        if (c == 0 || (c < 32 && !is_blank((char)c)) || c == 127) {
            scan_error_col(s, r->line, (int)i + 1, c == 0 ? "NUL byte (is this a binary file?)"
                                                          : "control character 0x%02x (is this a binary file?)", c);
            if (++r->binary_lines == 3 && !s->stop) {
                diag_report(DIAG_NOTE, s->path, r->line, 0, "this is not a text file: the rest is skipped");
                s->stop = 1;
            }
            return str;
        }
    }
    if (r->line == 1 && n >= 3 && (unsigned char)b[0] == 0xEF && (unsigned char)b[1] == 0xBB &&
        (unsigned char)b[2] == 0xBF)
        b += 3, n -= 3;
    /* leading blanks go: inih would take an indented line as a continuation of the last value */
    while (n > 0 && is_blank(b[0]))
        b++, n--;
    while (n > 0 && is_blank(b[n - 1]))
        n--;
    if (n == 0 || b[0] == ';' || b[0] == '#')
        return str;
    size_t max = (size_t)num - 2 < SCAN_LINE_MAX ? (size_t)num - 2 : SCAN_LINE_MAX;
    if (n > max) {
        params_ini_error(s, r->line, "line is too long (%zu characters, at most %zu)", n, max);
        /* a broken header would misfile what follows */
        if (b[0] == '[')
            r->sec = SEC_SKIP;
        return str;
    }
    if (b[0] == '[') {
        scan_section(r, b, n);
        if (r->sec == SEC_SKIP)
            return str;
    } else if (find_before_comment(b, n, 1) < 0) {
        char shown[48];
        params_ini_error(s, r->line, "expected 'name = value', '[section]' or a comment, not '%s'",
                         shown_n(shown, sizeof shown, b, n));
        return str;
    }
    memcpy(str, b, n);
    str[n] = '\n';
    str[n + 1] = '\0';
    return str;
}

static int scan_handler(void *user, const char *section, const char *name, const char *value)
{
    scan_reader *r = user;
    params_ini_scan *s = r->s;
    (void)section; /* the reader tracks sections itself: inih truncates long names */
    if (s->stop || r->sec == SEC_SKIP)
        return 1;
    char shown[48];
    if (r->sec == SEC_NONE) {
        params_ini_error(s, r->line, "'%s' comes before any [section]", params_shown(shown, sizeof shown, name));
        return 1;
    }
    if (!name[0]) {
        params_ini_error(s, r->line, "missing name before '='");
        return 1;
    }
    s->entry(s, name, value ? value : "", r->line);
    return 1;
}

int params_ini_scan_text(params_ini_scan *s, const char *text, size_t len)
{
    s->errors = 0;
    s->stop = 0;
    s->empty = 1;
    for (size_t i = 0; i < len && s->empty; i++)
        if (!is_blank(text[i]) && text[i] != '\n')
            s->empty = 0;
    if (s->empty) {
        params_ini_error(s, 1, "the file is empty");
        return s->errors;
    }
    scan_reader r = { .s = s, .text = text, .len = len };
    int first = ini_parse_stream(scan_read, &r, scan_handler, &r);
    if (first == -2)
        params_ini_error(s, 0, "out of memory while parsing");
    else if (first > 0)
        params_ini_error(s, first, "syntax error"); /* a line the reader let through but inih refused */
    return s->errors;
}

/* ---- scene parameter files ---- */

typedef struct pending_key {
    float time, value[3];
    int nvalues;
    int words; /* a value was written as a bool word */
    int line;
    interp mode;
} pending_key;

typedef struct pending_track {
    char name[PARAM_NAME_MAX];
    int line;
    pending_key *keys;
    int nkeys;
    int full; /* PARAMS_INI_MAX_KEYS reached (and reported) */
} pending_track;

/* What a name stands for in the file read so far. Found through a hash table, so that a
 * line costs the same in the 4,000th parameter as in the first (a search per line made
 * loads quadratic: a million parameters held the window for minutes). */
typedef struct name_entry {
    char name[PARAM_NAME_MAX];
    int param;  /* index in out, or -1 */
    int track;  /* index in tracks, or -1 */
    int failed; /* declared with an error: its tracks are not reported again */
} name_entry;

typedef struct params_parser {
    params_ini_scan scan;
    param_set *out;
    pending_track *tracks;
    int ntracks;
    pending_track *cur;  /* the [track.NAME] being read, NULL in [params] */
    name_entry *names;
    int nnames;
    int *slots;          /* open addressing over names: index + 1, 0 for a free slot */
    size_t nslots;       /* a power of two, at least twice nnames */
    int params_full;     /* PARAMS_INI_MAX_PARAMS reached (and reported) */
    int oom;
} params_parser;

static void out_of_memory(params_parser *ps)
{
    if (!ps->oom) {
        ps->oom = 1;
        params_ini_error(&ps->scan, 0, "out of memory");
        ps->scan.stop = 1;
    }
}

static void *grow(void *items, int count, size_t size, params_parser *ps)
{
    /* doubles at powers of two (and 0) */
    if (count & (count - 1))
        return items;
    void *p = realloc(items, size * (size_t)(count ? count * 2 : 1));
    if (!p)
        out_of_memory(ps);
    return p;
}

static size_t name_hash(const char *name)
{
    uint32_t h = 2166136261u; /* FNV-1a */
    for (; *name; name++)
        h = (h ^ (unsigned char)*name) * 16777619u;
    return h;
}

static int *name_slot(int *slots, size_t nslots, const name_entry *names, const char *name)
{
    size_t i = name_hash(name) & (nslots - 1);
    while (slots[i] && strcmp(names[slots[i] - 1].name, name) != 0)
        i = (i + 1) & (nslots - 1);
    return &slots[i];
}

/* index of name's entry in ps->names (made when add and new), or -1 */
static int name_find(params_parser *ps, const char *name, int add)
{
    if (ps->nslots) {
        int *slot = name_slot(ps->slots, ps->nslots, ps->names, name);
        if (*slot || !add)
            return *slot - 1;
    } else if (!add) {
        return -1;
    }
    if ((size_t)ps->nnames * 2 + 2 > ps->nslots) {
        size_t n = ps->nslots ? ps->nslots * 2 : 64;
        int *slots = calloc(n, sizeof *slots);
        if (!slots) {
            out_of_memory(ps);
            return -1;
        }
        for (int i = 0; i < ps->nnames; i++)
            *name_slot(slots, n, ps->names, ps->names[i].name) = i + 1;
        free(ps->slots);
        ps->slots = slots;
        ps->nslots = n;
    }
    name_entry *names = grow(ps->names, ps->nnames, sizeof *names, ps);
    if (!names)
        return -1;
    ps->names = names;
    name_entry *e = &names[ps->nnames];
    memset(e, 0, sizeof *e);
    strcpy(e->name, name); /* a checked name: it fits */
    e->param = e->track = -1;
    *name_slot(ps->slots, ps->nslots, ps->names, name) = ++ps->nnames;
    return ps->nnames - 1;
}

/* the name rules of a parameter, as a reason, or NULL if it is fine */
static const char *bad_name(const char *name)
{
    if (!is_alpha(name[0]))
        return "a parameter name starts with a letter or '_' (it names a GLSL uniform)";
    for (const char *p = name; *p; p++)
        if (!is_alpha(*p) && !is_digit(*p))
            return "a parameter name holds only letters, digits and '_' (it names a GLSL uniform)";
    if (strlen(name) >= PARAM_NAME_MAX)
        return "a parameter name has at most 31 characters";
    if (strncmp(name, "gl_", 3) == 0)
        return "names starting with 'gl_' are reserved by GLSL";
    if (strstr(name, "__"))
        return "names containing '__' are reserved by GLSL";
    /* a uniform cannot have a keyword's name, nor be main, the shader's entry */
    if (glsl_is_keyword(name, strlen(name)) || strcmp(name, "main") == 0)
        return "it is a GLSL keyword";
    return NULL;
}

static int params_section(params_ini_scan *s, const char *name, int line)
{
    params_parser *ps = s->user;
    char shown[48];
    ps->cur = NULL;
    if (strcmp(name, "params") == 0)
        return 1;
    if (strncmp(name, "track.", 6) == 0) {
        const char *pname = name + 6;
        const char *why = bad_name(pname);
        if (why) {
            params_ini_error(s, line, "bad track name '%s': %s", params_shown(shown, sizeof shown, pname), why);
            return 0;
        }
        int e = name_find(ps, pname, 1);
        if (e < 0)
            return 0;
        if (ps->names[e].track >= 0) {
            ps->cur = &ps->tracks[ps->names[e].track]; /* a second section for the same track adds keys */
            return 1;
        }
        pending_track *t = grow(ps->tracks, ps->ntracks, sizeof *t, ps);
        if (!t)
            return 0;
        ps->tracks = t;
        ps->names[e].track = ps->ntracks;
        ps->cur = &t[ps->ntracks++];
        memset(ps->cur, 0, sizeof *ps->cur);
        strcpy(ps->cur->name, pname);
        ps->cur->line = line;
        return 1;
    }
    params_ini_error(s, line, "unknown section [%s] (expected [params] or [track.NAME])",
                     params_shown(shown, sizeof shown, name));
    return 0;
}

/* widens a default range to the power of ten that holds every value */
static void widen(float *lo, float *hi, float v)
{
    float a = m_abs(v), m = *hi > -*lo ? *hi : -*lo;
    if (v >= *lo && v <= *hi)
        return;
    while (m < a && m < 1e37f)
        m *= 10.0f;
    *hi = m;
    if (v < *lo || *lo < 0.0f)
        *lo = -m;
}

static void set_default_step(param *p)
{
    if (!p->has_step && p->type != PARAM_INT && p->type != PARAM_BOOL)
        p->step = (p->max - p->min) / 100.0f;
}

/* values[] of n components for a param of type t; reports and returns 0 when one is wrong */
static int parse_values(params_ini_scan *s, int line, param_type t, char **tok, int n, float *v)
{
    char shown[48];
    for (int i = 0; i < n; i++) {
        if (t == PARAM_BOOL) {
            int b = bool_from_word(tok[i]);
            if (b < 0) {
                params_ini_error(s, line, "bad bool '%s' (expected 0/1, true/false or on/off)",
                                 params_shown(shown, sizeof shown, tok[i]));
                return 0;
            }
            v[i] = (float)b;
        } else if (!params_parse_number(tok[i], &v[i])) {
            params_ini_error(s, line, "bad number '%s'", params_shown(shown, sizeof shown, tok[i]));
            return 0;
        } else if (t == PARAM_INT && !is_integral(v[i])) {
            params_ini_error(s, line, "'%s' is not a whole number (the parameter is an int)",
                             params_shown(shown, sizeof shown, tok[i]));
            return 0;
        }
    }
    return 1;
}

static int count_values(char **tok, int n, int from)
{
    int i = from;
    while (i < n && !is_option_word(tok[i]) && interp_from_word(tok[i]) == INTERP_NONE)
        i++;
    return i - from;
}

static void clamp_values(params_ini_scan *s, int line, const param *p, float *v, const char *what)
{
    int n = param_components(p->type);
    for (int i = 0; i < n; i++)
        if (v[i] < p->min || v[i] > p->max) {
            params_ini_warn(s, line, "%s %g is outside the range %g..%g, clamped", what, (double)v[i],
                            (double)p->min, (double)p->max);
            v[i] = m_clamp(v[i], p->min, p->max);
        }
}

static void parse_param(params_parser *ps, const char *name, const char *value, int line)
{
    params_ini_scan *s = &ps->scan;
    char shown[48], buf[256], *tok[MAX_TOKENS];
    const char *why = bad_name(name);
    if (why) {
        params_ini_error(s, line, "bad parameter name '%s': %s", params_shown(shown, sizeof shown, name), why);
        return;
    }
    int e = name_find(ps, name, 1);
    if (e < 0)
        return;
    int dup = ps->names[e].param;
    if (dup >= 0) {
        params_ini_error(s, line, "duplicate parameter '%s' (first declared on line %d)", name,
                         ps->out->items[dup].line);
        return;
    }
    if (ps->names[e].failed) {
        params_ini_error(s, line, "duplicate parameter '%s'", name);
        return;
    }
    snprintf(buf, sizeof buf, "%s", value);
    int n = tokenize(buf, tok, MAX_TOKENS);
    int i = 0;
    param_type type = PARAM_FLOAT;
    float v[3] = { 0 }, lo = 0, hi = 0, step = 0;
    int has_range = 0, has_step = 0;

    if (n < 0) {
        params_ini_error(s, line, "too many words for '%s'", name);
        goto fail;
    }
    if (n == 0) {
        params_ini_error(s, line, "'%s' has no value", name);
        goto fail;
    }
    if (type_from_word(tok[0]) != PARAM_NONE) {
        type = type_from_word(tok[i++]);
    } else if (bool_from_word(tok[0]) >= 0 && !looks_numeric(tok[0])) {
        type = PARAM_BOOL; /* "on", "true": a bool even without the word */
    } else if (!looks_numeric(tok[0])) {
        params_ini_error(s, line, "unknown type '%s' (expected float, int, bool, vec3 or color)",
                         params_shown(shown, sizeof shown, tok[0]));
        goto fail;
    }
    int want = param_components(type), got = count_values(tok, n, i);
    if (got > want && !looks_numeric(tok[i + want]) && bool_from_word(tok[i + want]) < 0)
        got = want; /* a misspelt option rather than an extra number: reported below */
    if (got != want) {
        params_ini_error(s, line, "'%s' is a %s and takes %d value%s, not %d", name, param_type_name(type), want,
                         want == 1 ? "" : "s", got);
        goto fail;
    }
    if (!parse_values(s, line, type, tok + i, want, v))
        goto fail;
    i += want;
    while (i < n) {
        if (strcmp(tok[i], "range") == 0) {
            if (has_range) {
                params_ini_error(s, line, "'range' given twice");
                goto fail;
            }
            if (i + 2 >= n || is_option_word(tok[i + 1]) || is_option_word(tok[i + 2])) {
                params_ini_error(s, line, "'range' takes two numbers: range MIN MAX");
                goto fail;
            }
            for (int k = 1; k <= 2; k++)
                if (!params_parse_number(tok[i + k], k == 1 ? &lo : &hi)) {
                    params_ini_error(s, line, "bad number '%s'", params_shown(shown, sizeof shown, tok[i + k]));
                    goto fail;
                }
            has_range = 1;
            i += 3;
        } else if (strcmp(tok[i], "step") == 0) {
            if (has_step) {
                params_ini_error(s, line, "'step' given twice");
                goto fail;
            }
            if (i + 1 >= n || !params_parse_number(tok[i + 1], &step)) {
                params_ini_error(s, line, "'step' takes a number: step S");
                goto fail;
            }
            has_step = 1;
            i += 2;
        } else {
            params_ini_error(s, line, "unexpected '%s' (expected 'range MIN MAX' or 'step S'%s)",
                             params_shown(shown, sizeof shown, tok[i]),
                             tok[i][0] == '#' ? "; inline comments start with ' ;'" : "");
            goto fail;
        }
    }
    if (type == PARAM_BOOL && (has_range || has_step)) {
        params_ini_error(s, line, "a bool takes no range or step");
        goto fail;
    }
    if (has_range && !(lo < hi)) {
        params_ini_error(s, line, "range %g %g: the minimum must be below the maximum", (double)lo, (double)hi);
        goto fail;
    }
    if (has_step && !(step > 0.0f)) {
        params_ini_error(s, line, "step %g: the step must be positive", (double)step);
        goto fail;
    }
    if (type == PARAM_INT && ((has_range && (!is_integral(lo) || !is_integral(hi))) ||
                              (has_step && !is_integral(step)))) {
        params_ini_error(s, line, "an int's range and step are whole numbers");
        goto fail;
    }

    if (ps->out->count >= PARAMS_INI_MAX_PARAMS) {
        if (!ps->params_full)
            params_ini_error(s, line, "more than %d parameters in the scene: '%s' and the ones after it are left out",
                             PARAMS_INI_MAX_PARAMS, name);
        ps->params_full = 1;
        goto fail; /* their tracks are not reported as undeclared */
    }
    param *p = params_add(ps->out, name, type);
    if (!p) {
        params_ini_error(s, line, "out of memory");
        s->stop = 1;
        return;
    }
    ps->names[e].param = ps->out->count - 1;
    p->line = line;
    p->has_range = (unsigned char)has_range;
    p->has_step = (unsigned char)has_step;
    if (has_range) {
        p->min = lo;
        p->max = hi;
    } else if (type != PARAM_COLOR && type != PARAM_BOOL) {
        for (int k = 0; k < want; k++)
            widen(&p->min, &p->max, v[k]);
    }
    if (has_step)
        p->step = step;
    set_default_step(p);
    clamp_values(s, line, p, v, "value");
    for (int k = 0; k < want; k++)
        p->value[k] = v[k];
    return;
fail:
    ps->names[e].failed = 1;
}

static void parse_key(params_parser *ps, const char *name, const char *value, int line)
{
    params_ini_scan *s = &ps->scan;
    char shown[48], buf[256], *tok[MAX_TOKENS];
    pending_key k = { .line = line };
    if (!params_parse_number(name, &k.time)) {
        params_ini_error(s, line, "key time '%s' is not a number of seconds", params_shown(shown, sizeof shown, name));
        return;
    }
    snprintf(buf, sizeof buf, "%s", value);
    int n = tokenize(buf, tok, MAX_TOKENS);
    if (n < 0) {
        params_ini_error(s, line, "too many words in the key");
        return;
    }
    int got = 0;
    while (got < n && (looks_numeric(tok[got]) || bool_from_word(tok[got]) >= 0))
        got++;
    if (n == 0) {
        params_ini_error(s, line, "the key at %g has no value", (double)k.time);
        return;
    }
    if (got == 0) {
        params_ini_error(s, line, "bad number '%s'", params_shown(shown, sizeof shown, tok[0]));
        return;
    }
    if (got > 3) {
        params_ini_error(s, line, "a key takes 1 or 3 values, not %d", got);
        return;
    }
    for (int i = 0; i < got; i++) {
        int b = bool_from_word(tok[i]);
        if (b >= 0 && !looks_numeric(tok[i])) {
            k.value[i] = (float)b; /* checked against the type once it is known */
            k.words = 1;
        } else if (!params_parse_number(tok[i], &k.value[i])) {
            params_ini_error(s, line, "bad number '%s'", params_shown(shown, sizeof shown, tok[i]));
            return;
        }
    }
    k.nvalues = got;
    if (got < n) {
        k.mode = interp_from_word(tok[got]);
        if (k.mode == INTERP_NONE) {
            params_ini_error(s, line, "unknown interpolation '%s' (expected step, linear, smooth or ramp)",
                             params_shown(shown, sizeof shown, tok[got]));
            return;
        }
        if (got + 1 < n) {
            params_ini_error(s, line, "unexpected '%s' after the interpolation",
                             params_shown(shown, sizeof shown, tok[got + 1]));
            return;
        }
    }
    pending_track *t = ps->cur;
    if (t->nkeys >= PARAMS_INI_MAX_KEYS) {
        if (!t->full)
            params_ini_error(s, line, "more than %d keys in [track.%s]: this key and the ones after it are left out",
                             PARAMS_INI_MAX_KEYS, t->name);
        t->full = 1;
        return;
    }
    pending_key *keys = grow(t->keys, t->nkeys, sizeof *keys, ps);
    if (!keys)
        return;
    t->keys = keys;
    keys[t->nkeys++] = k;
}

static void params_entry(params_ini_scan *s, const char *name, const char *value, int line)
{
    params_parser *ps = s->user;
    if (ps->cur)
        parse_key(ps, name, value, line);
    else
        parse_param(ps, name, value, line);
}

/* a key that does not fit its parameter's type, reported when report (else only found) */
static int bad_key(params_ini_scan *s, const param *p, const pending_key *k, int report)
{
    int want = param_components(p->type);
    if (k->nvalues != want) {
        if (report)
            params_ini_error(s, k->line, "'%s' is a %s: its keys take %d value%s, not %d", p->name,
                             param_type_name(p->type), want, want == 1 ? "" : "s", k->nvalues);
    } else if (k->words && p->type != PARAM_BOOL) {
        if (report)
            params_ini_error(s, k->line, "bad number in a key of '%s' (a %s)", p->name, param_type_name(p->type));
    } else if (p->type == PARAM_INT && !is_integral(k->value[0])) {
        if (report)
            params_ini_error(s, k->line, "%g is not a whole number ('%s' is an int)", (double)k->value[0], p->name);
    } else if (p->type == PARAM_BOOL && k->value[0] != 0.0f && k->value[0] != 1.0f) {
        if (report)
            params_ini_error(s, k->line, "bad bool %g (expected 0/1, true/false or on/off)", (double)k->value[0]);
    } else {
        return 0;
    }
    return 1;
}

typedef struct key_ref {
    float time;
    int index; /* in the file's order */
} key_ref;

/* by time, and at the same time (0 and -0 too) in the file's order */
static int key_ref_cmp(const void *a, const void *b)
{
    const key_ref *x = a, *y = b;
    if (x->time != y->time)
        return x->time < y->time ? -1 : 1;
    return (x->index > y->index) - (x->index < y->index);
}

enum { KEY_BAD = -2, KEY_KEPT = -1 }; /* else the index of the kept key at the same time */

/* Attaches the tracks to their parameters, now that every declaration is known. A track's
 * keys are sorted once: of the good keys at one time the first in the file is kept, the
 * others are duplicates of it; the messages then go out in the file's order. */
static void resolve_tracks(params_parser *ps)
{
    params_ini_scan *s = &ps->scan;
    char shown[48];
    int most = 0;
    for (int ti = 0; ti < ps->ntracks; ti++)
        most = ps->tracks[ti].nkeys > most ? ps->tracks[ti].nkeys : most;
    key_ref *order = malloc(sizeof *order * (size_t)(most ? most : 1));
    int *first = malloc(sizeof *first * (size_t)(most ? most : 1));
    if (!order || !first) {
        out_of_memory(ps);
        goto done;
    }
    for (int ti = 0; ti < ps->ntracks && !ps->oom; ti++) {
        pending_track *t = &ps->tracks[ti];
        int e = name_find(ps, t->name, 0);
        int pi = e >= 0 ? ps->names[e].param : -1;
        if (pi < 0) {
            if (e < 0 || !ps->names[e].failed)
                params_ini_error(s, t->line, "track for '%s', which is not declared in [params]",
                                 params_shown(shown, sizeof shown, t->name));
            continue;
        }
        param *p = &ps->out->items[pi];
        int want = param_components(p->type);
        p->track_line = t->line;
        /* a default range grows to hold the keys, as it does for the value */
        if (!p->has_range && p->type != PARAM_COLOR && p->type != PARAM_BOOL) {
            for (int i = 0; i < t->nkeys; i++)
                if (t->keys[i].nvalues == want)
                    for (int c = 0; c < want; c++)
                        widen(&p->min, &p->max, t->keys[i].value[c]);
            set_default_step(p);
        }
        int ngood = 0, nkept = 0;
        for (int i = 0; i < t->nkeys; i++) {
            first[i] = bad_key(s, p, &t->keys[i], 0) ? KEY_BAD : KEY_KEPT;
            if (first[i] == KEY_KEPT)
                order[ngood++] = (key_ref){ t->keys[i].time, i };
        }
        qsort(order, (size_t)ngood, sizeof *order, key_ref_cmp);
        for (int j = 0, kept = -1; j < ngood; j++) {
            if (j > 0 && order[j].time == order[j - 1].time) {
                first[order[j].index] = kept;
            } else {
                kept = order[j].index;
                nkept++;
            }
        }
        int prev = -1; /* the last key kept, in file order */
        for (int i = 0; i < t->nkeys; i++) {
            pending_key *k = &t->keys[i];
            if (first[i] == KEY_BAD) {
                bad_key(s, p, k, 1);
                continue;
            }
            if (first[i] >= 0) {
                params_ini_error(s, k->line, "duplicate key time %g (first on line %d)", (double)k->time,
                                 t->keys[first[i]].line);
                continue;
            }
            if (prev >= 0 && k->time < t->keys[prev].time)
                params_ini_warn(s, k->line, "key at %g comes after the key at %g (line %d): keys are sorted by time",
                                (double)k->time, (double)t->keys[prev].time, t->keys[prev].line);
            clamp_values(s, k->line, p, k->value, "key value");
            prev = i;
        }
        if (nkept == 0)
            continue;
        track_key *keys = malloc(sizeof *keys * (size_t)nkept);
        if (!keys) {
            params_ini_error(s, t->line, "out of memory");
            ps->oom = 1;
            break;
        }
        for (int j = 0, n = 0; j < ngood; j++) {
            const pending_key *k = &t->keys[order[j].index];
            if (first[order[j].index] != KEY_KEPT)
                continue;
            track_key *q = &keys[n++];
            memset(q, 0, sizeof *q);
            q->time = k->time;
            for (int c = 0; c < want; c++)
                q->value[c] = k->value[c];
            q->mode = k->mode;
            q->line = k->line;
        }
        p->keys = keys;
        p->nkeys = nkept;
    }
done:
    free(order);
    free(first);
}

int params_parse_ini(param_set *out, const char *path, const char *text, size_t len)
{
    memset(out, 0, sizeof *out);
    params_parser ps = { .out = out };
    ps.scan.path = path;
    ps.scan.user = &ps;
    ps.scan.section = params_section;
    ps.scan.entry = params_entry;
    params_ini_scan_text(&ps.scan, text, len);
    if (!ps.scan.stop)
        resolve_tracks(&ps);
    for (int i = 0; i < ps.ntracks; i++)
        free(ps.tracks[i].keys);
    free(ps.tracks);
    free(ps.names);
    free(ps.slots);
    return ps.scan.errors;
}
