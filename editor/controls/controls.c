/* controls: the controller mapping table and what moves through it. Sources (MIDI, HID
 * report fields, OSC) map onto scene.param; absolute controls pick the value up before
 * they move it (soft takeover), relative ones step it. Learn binds the next control the
 * user moves. scenes/controls.ini holds the table (docs/controllers.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "controls.h"
#include "diag.h"
#include "platform/fsio.h"
#include "live/inifile.h"
#include "live/live.h"
#include "platform/osc.h"
#include "live/timeline.h"
#include "platform/watch.h"
#include "text/params_ini.h"

#define LEARN_HOLD_MS 250.0     /* after learn starts: what moves now is noise, not the knob */
#define LEARN_QUIET_MS 500.0    /* a HID sweep is over once the device has been still this long */
#define LEARN_MIDI_MS 400.0     /* a lone CC binds after this long */
#define LEARN_REPORTS 512
#define HID_DEVS 16
#define GESTURE_QUIET_MS 500.0  /* a knob's moves within this make one undo step */
#define PICKUP_TOLERANCE 0.02f  /* share of the range that counts as "at the value" */

typedef struct hid_state {
    char name[HID_NAME_MAX];
    int size;
    uint8_t last[HID_REPORT_MAX];
    int has_last;
    /* learn */
    uint8_t base[HID_REPORT_MAX], noise[HID_REPORT_MAX];
    int has_base;
    uint8_t *seq;
    int nseq;
    double changed_ms;
} hid_state;

typedef struct learn_state {
    int on;
    char scene[PARAM_NAME_MAX], param[PARAM_NAME_MAX];
    double start_ms;
    /* MIDI CC candidate */
    int cand, cand_ch, cand_num, ncand;
    int cand_vals[8];
    double cand_ms;
    int learned, learned_index;
} learn_state;

struct controls {
    controls_host host;
    controls_map maps[CONTROLS_MAX];
    int count;
    char want[8][HID_NAME_MAX];   /* [devices] hid = NAME */
    int nwant;
    int dirty;                    /* the table changed here: save it */
    int hold_pickup;              /* recording: a control that has the value keeps it */
    double now_ms;
    int edits;
    learn_state learn;
    hid_state hid[HID_DEVS];
    int nhid;
    /* inputs */
    midi_alsa *alsa;
    midi_raw *mraw;
    hid_hidapi *hidapi;
    hid_raw *hraw;
    osc_server *osc;
    char osc_where[64];
    /* the editor */
    live *lv;
    timeline *tl;
    watch *w;
    char ini_path[512];
    int gesture, gesture_control;
    double gesture_ms;
    int record;
};

/* ---- the table ---- */

controls *controls_new(const controls_host *host)
{
    controls *c = calloc(1, sizeof *c);
    if (c && host)
        c->host = *host;
    return c;
}

int controls_count(const controls *c) { return c ? c->count : 0; }
const controls_map *controls_get(const controls *c, int i) { return c && i >= 0 && i < c->count ? &c->maps[i] : NULL; }

static int same_source(const controls_map *a, const controls_map *b)
{
    if (a->source != b->source)
        return 0;
    switch (a->source) {
    case CONTROLS_SRC_MIDI: return a->kind == b->kind && a->channel == b->channel && a->number == b->number;
    case CONTROLS_SRC_HID:
        return !strcmp(a->device, b->device) && a->field.byte == b->field.byte && a->field.bit == b->field.bit &&
               a->field.bits == b->field.bits;
    case CONTROLS_SRC_OSC: return !strcmp(a->osc, b->osc);
    default: return 0;
    }
}

static int same_target(const controls_map *a, const controls_map *b)
{
    return !strcmp(a->scene, b->scene) && !strcmp(a->param, b->param) && a->component == b->component;
}

int controls_add(controls *c, const controls_map *m)
{
    for (int i = 0; i < c->count; i++)
        if (same_source(&c->maps[i], m) && same_target(&c->maps[i], m)) {
            c->maps[i] = *m;
            c->dirty = 1;
            return i;
        }
    if (c->count == CONTROLS_MAX)
        return -1;
    c->maps[c->count] = *m;
    c->dirty = 1;
    return c->count++;
}

static void remove_at(controls *c, int i)
{
    memmove(&c->maps[i], &c->maps[i + 1], sizeof c->maps[0] * (size_t)(c->count - i - 1));
    c->count--;
    c->dirty = 1;
}

int controls_remove_target(controls *c, const char *scene, const char *name)
{
    int n = 0;
    for (int i = c->count - 1; i >= 0; i--)
        if (!strcmp(c->maps[i].scene, scene) && !strcmp(c->maps[i].param, name)) {
            remove_at(c, i);
            n++;
        }
    return n;
}

static const char *const component_names = "xyz";

static void num(char *buf, size_t size, float v)
{
    snprintf(buf, size, "%.6g", (double)v);
}

void controls_describe(const controls_map *m, char *buf, size_t size)
{
    char ch[16] = "", opt[160] = "", a[24], b[24];
    if (m->channel >= 0)
        snprintf(ch, sizeof ch, " ch %d", m->channel + 1);
    size_t o = 0;
    if (m->has_range) {
        num(a, sizeof a, m->lo);
        num(b, sizeof b, m->hi);
        o += (size_t)snprintf(opt + o, sizeof opt - o, " range %s %s", a, b);
    }
    static const char *const modes[] = { "", " rel", " rel64", " toggle" };
    if (m->mode > CONTROLS_MODE_NONE && m->mode < CONTROLS_MODE_COUNT && o < sizeof opt)
        o += (size_t)snprintf(opt + o, sizeof opt - o, "%s", modes[m->mode]);
    if (m->step > 0 && o < sizeof opt) {
        num(a, sizeof a, m->step);
        o += (size_t)snprintf(opt + o, sizeof opt - o, " step %s", a);
    }
    if (m->no_pickup && o < sizeof opt)
        snprintf(opt + o, sizeof opt - o, " nopickup");
    switch (m->source) {
    case CONTROLS_SRC_MIDI:
        if (m->kind == MIDI_BEND)
            snprintf(buf, size, "midi bend%s%s", ch, opt);
        else
            snprintf(buf, size, "midi %s %d%s%s", midi_kind_name(m->kind), m->number, ch, opt);
        break;
    case CONTROLS_SRC_HID: {
        const hid_field *f = &m->field;
        char field[96];
        size_t n = (size_t)snprintf(field, sizeof field, "byte %d", f->byte);
        if (f->bits != 8)
            n += (size_t)snprintf(field + n, sizeof field - n, f->bits < 8 ? " bit %d bits %d" : " bits 16%.0d",
                                  f->bits < 8 ? f->bit : 0, f->bits);
        if (f->big_endian && n < sizeof field)
            n += (size_t)snprintf(field + n, sizeof field - n, " be");
        if (f->is_signed && n < sizeof field)
            n += (size_t)snprintf(field + n, sizeof field - n, " signed");
        if (n < sizeof field) {
            if (f->mode == HID_ABSOLUTE)
                snprintf(field + n, sizeof field - n, " abs %d %d%s", f->min, f->max, f->invert ? " invert" : "");
            else
                snprintf(field + n, sizeof field - n, " %s%s", hid_mode_name(f->mode), f->invert ? " invert" : "");
        }
        snprintf(buf, size, "hid \"%s\" %s%s", m->device, field, opt);
        break;
    }
    case CONTROLS_SRC_OSC: snprintf(buf, size, "osc %s%s", m->osc, opt); break;
    default: snprintf(buf, size, "none"); break;
    }
}

const char *controls_label(const controls *c, const char *scene, const char *name, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; c && i < c->count; i++) {
        const controls_map *m = &c->maps[i];
        if (strcmp(m->scene, scene) || strcmp(m->param, name))
            continue;
        if (m->source == CONTROLS_SRC_MIDI && m->kind == MIDI_CC14)
            snprintf(buf, size, "cc%d/%d", m->number, m->number + 32);
        else if (m->source == CONTROLS_SRC_MIDI)
            snprintf(buf, size, m->kind == MIDI_BEND ? "bend" : "%s%d", midi_kind_name(m->kind), m->number);
        else if (m->source == CONTROLS_SRC_HID)
            snprintf(buf, size, "b%d%s", m->field.byte, m->field.mode == HID_ABSOLUTE ? "" : "~");
        else
            snprintf(buf, size, "osc");
        break;
    }
    return buf;
}

/* ---- controls.ini ---- */

typedef struct ctl_parser {
    params_ini_scan scan;
    controls *c;
    controls_map maps[CONTROLS_MAX];
    int count;
    char want[8][HID_NAME_MAX];
    int nwant;
    int sec;              /* 1 [map], 2 [devices] */
} ctl_parser;

static int ctl_section(params_ini_scan *s, const char *name, int line)
{
    ctl_parser *ps = s->user;
    char shown[48];
    ps->sec = !strcmp(name, "map") ? 1 : !strcmp(name, "devices") ? 2 : 0;
    if (!ps->sec)
        params_ini_error(s, line, "unknown section [%s] (expected [map] or [devices])",
                         params_shown(shown, sizeof shown, name));
    return ps->sec;
}

/* splits on blanks, "quoted words" kept whole; -1 on an unclosed quote or too many */
static int words(char *p, char **tok, int max)
{
    int n = 0;
    for (;;) {
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p)
            return n;
        if (n == max)
            return -1;
        if (*p == '"') {
            tok[n++] = ++p;
            while (*p && *p != '"')
                p++;
            if (!*p)
                return -1;
            *p++ = '\0';
            continue;
        }
        tok[n++] = p;
        while (*p && *p != ' ' && *p != '\t')
            p++;
        if (*p)
            *p++ = '\0';
    }
}

static int int_word(const char *w, int lo, int hi, int *out)
{
    float f;
    if (!params_parse_number(w, &f) || f != floorf(f) || f < (float)lo || f > (float)hi)
        return 0;
    *out = (int)f;
    return 1;
}

/* parses "scene.param[.x|.y|.z|.r|.g|.b]" into m; a reason, or NULL */
static const char *parse_target(const char *key, controls_map *m)
{
    char buf[3 * PARAM_NAME_MAX];
    if (strlen(key) >= sizeof buf)
        return "the target is too long";
    strcpy(buf, key);
    char *dot = strchr(buf, '.');
    if (!dot)
        return "the target is scene.parameter";
    *dot = '\0';
    char *name = dot + 1, *comp = strchr(name, '.');
    m->component = 0;
    if (comp) {
        *comp++ = '\0';
        const char *k = strlen(comp) == 1 ? strchr("xyzrgb", comp[0]) : NULL;
        if (!k)
            return "a component is .x .y .z (or .r .g .b)";
        m->component = (int)(k - "xyzrgb") % 3;
    }
    if (!params_is_identifier(buf) || !params_is_identifier(name))
        return "scene and parameter names are identifiers";
    strcpy(m->scene, buf);
    strcpy(m->param, name);
    return NULL;
}

static void ctl_map_entry(ctl_parser *ps, const char *key, const char *value, int line)
{
    params_ini_scan *s = &ps->scan;
    char buf[256], *tok[40], shown[48];
    controls_map m;
    memset(&m, 0, sizeof m);
    m.channel = -1;
    m.line = line;
    const char *why = parse_target(key, &m);
    if (why) {
        params_ini_error(s, line, "bad target '%s': %s", params_shown(shown, sizeof shown, key), why);
        return;
    }
    snprintf(buf, sizeof buf, "%s", value);
    int n = words(buf, tok, 40), i = 2;
    if (n < 0) {
        params_ini_error(s, line, "unclosed quote or too many words");
        return;
    }
    if (n < 1) {
        params_ini_error(s, line, "'%s' has no source (midi, hid or osc)", key);
        return;
    }
    if (!strcmp(tok[0], "midi")) {
        m.source = CONTROLS_SRC_MIDI;
        const char *k = n > 1 ? tok[1] : "";
        m.kind = !strcmp(k, "cc") ? MIDI_CC : !strcmp(k, "cc14") ? MIDI_CC14 : !strcmp(k, "note") ? MIDI_NOTE_ON
               : !strcmp(k, "bend") ? MIDI_BEND : MIDI_NONE;
        if (m.kind == MIDI_NONE) {
            params_ini_error(s, line, "unknown MIDI control '%s' (expected cc N, cc14 N, note N or bend)",
                             params_shown(shown, sizeof shown, k));
            return;
        }
        if (m.kind != MIDI_BEND) {
            if (n < 3 || !int_word(tok[2], 0, m.kind == MIDI_CC14 ? 31 : 127, &m.number)) {
                params_ini_error(s, line, "midi %s takes a number 0..%d", k, m.kind == MIDI_CC14 ? 31 : 127);
                return;
            }
            i = 3;
        }
    } else if (!strcmp(tok[0], "hid")) {
        m.source = CONTROLS_SRC_HID;
        if (n < 2 || !tok[1][0] || strlen(tok[1]) >= HID_NAME_MAX) {
            params_ini_error(s, line, "hid takes a device name (in quotes when it has spaces)");
            return;
        }
        strcpy(m.device, tok[1]);
        m.field = (hid_field){ .byte = -1, .bits = 8 };
    } else if (!strcmp(tok[0], "osc")) {
        m.source = CONTROLS_SRC_OSC;
        if (n < 2 || tok[1][0] != '/' || strlen(tok[1]) >= CONTROLS_PATH_MAX) {
            params_ini_error(s, line, "osc takes an address starting with '/'");
            return;
        }
        strcpy(m.osc, tok[1]);
    } else {
        params_ini_error(s, line, "unknown source '%s' (expected midi, hid or osc)",
                         params_shown(shown, sizeof shown, tok[0]));
        return;
    }
    hid_field *f = &m.field;
    for (; i < n; i++) {
        const char *w = tok[i];
        int hid = m.source == CONTROLS_SRC_HID, ok = 1;
        if (!strcmp(w, "range")) {
            ok = i + 2 < n && params_parse_number(tok[i + 1], &m.lo) && params_parse_number(tok[i + 2], &m.hi) &&
                 m.lo != m.hi;
            m.has_range = 1;
            i += 2;
            if (!ok) {
                params_ini_error(s, line, "'range' takes two different numbers: range LO HI (HI < LO inverts)");
                return;
            }
        } else if (!strcmp(w, "step")) {
            ok = i + 1 < n && params_parse_number(tok[++i], &m.step) && m.step > 0;
            if (!ok) {
                params_ini_error(s, line, "'step' takes a positive number");
                return;
            }
        } else if (!strcmp(w, "ch") && m.source == CONTROLS_SRC_MIDI) {
            if (i + 1 < n && !strcmp(tok[i + 1], "any")) {
                m.channel = -1;
            } else if (i + 1 >= n || !int_word(tok[i + 1], 1, 16, &m.channel)) {
                params_ini_error(s, line, "'ch' takes a MIDI channel 1..16 or 'any'");
                return;
            } else {
                m.channel--;
            }
            i++;
        } else if (!strcmp(w, "rel") || !strcmp(w, "rel64")) {
            if (m.source != CONTROLS_SRC_MIDI || m.kind != MIDI_CC) {
                params_ini_error(s, line, "'%s' is for a MIDI cc (a HID encoder is 'delta' or 'wrap')", w);
                return;
            }
            m.mode = w[3] ? CONTROLS_REL64 : CONTROLS_REL;
        } else if (!strcmp(w, "toggle")) {
            m.mode = CONTROLS_TOGGLE;
        } else if (!strcmp(w, "nopickup")) {
            m.no_pickup = 1;
        } else if (hid && !strcmp(w, "byte")) {
            ok = i + 1 < n && int_word(tok[++i], 0, HID_REPORT_MAX - 1, &f->byte);
        } else if (hid && !strcmp(w, "bit")) {
            ok = i + 1 < n && int_word(tok[++i], 0, 7, &f->bit);
        } else if (hid && !strcmp(w, "bits")) {
            ok = i + 1 < n && int_word(tok[++i], 1, 16, &f->bits) && (f->bits <= 8 || f->bits == 16);
        } else if (hid && !strcmp(w, "be")) {
            f->big_endian = 1;
        } else if (hid && !strcmp(w, "signed")) {
            f->is_signed = 1;
        } else if (hid && !strcmp(w, "invert")) {
            f->invert = 1;
        } else if (hid && !strcmp(w, "abs")) {
            ok = i + 2 < n && int_word(tok[i + 1], -65536, 65535, &f->min) &&
                 int_word(tok[i + 2], -65536, 65535, &f->max) && f->min < f->max;
            f->mode = HID_ABSOLUTE;
            i += 2;
        } else if (hid && (!strcmp(w, "delta") || !strcmp(w, "wrap"))) {
            f->mode = w[0] == 'd' ? HID_DELTA : HID_WRAP;
            f->is_signed |= f->mode == HID_DELTA; /* steps both ways */
        } else {
            params_ini_error(s, line, "unexpected '%s'", params_shown(shown, sizeof shown, w));
            return;
        }
        if (!ok) {
            params_ini_error(s, line, "bad value after '%s' (byte 0..%d, bit 0..7, bits 1..8 or 16, abs MIN MAX)", w,
                             HID_REPORT_MAX - 1);
            return;
        }
    }
    if (m.source == CONTROLS_SRC_HID) {
        if (f->byte < 0 || f->mode == HID_MODE_NONE) {
            params_ini_error(s, line, "a hid control needs 'byte B' and a mode: 'abs MIN MAX', 'delta' or 'wrap'");
            return;
        }
        if (f->bits < 8 && f->bit + f->bits > 8) {
            params_ini_error(s, line, "bit %d bits %d runs past the byte", f->bit, f->bits);
            return;
        }
        if (f->bits == 8 || f->bits == 16)
            f->bit = 0;
    }
    if (m.mode == CONTROLS_TOGGLE && m.source == CONTROLS_SRC_MIDI && m.kind != MIDI_NOTE_ON) {
        params_ini_error(s, line, "'toggle' is for a note or a HID button");
        return;
    }
    if (ps->count == CONTROLS_MAX) {
        params_ini_error(s, line, "more than %d mappings", CONTROLS_MAX);
        return;
    }
    if (ps->c->host.lookup && !ps->c->host.lookup(ps->c->host.user, m.scene, m.param, &(int){ 0 }, &(int){ 0 }))
        params_ini_warn(s, line, "no parameter %s.%s (yet): the mapping waits for it", m.scene, m.param);
    ps->maps[ps->count++] = m;
}

static void ctl_entry(params_ini_scan *s, const char *name, const char *value, int line)
{
    ctl_parser *ps = s->user;
    if (ps->sec == 1) {
        ctl_map_entry(ps, name, value, line);
    } else if (strcmp(name, "hid")) {
        params_ini_error(s, line, "unknown entry '%s' in [devices] (expected hid = NAME)", name);
    } else if (ps->nwant < 8 && value[0] && strlen(value) < HID_NAME_MAX) {
        size_t n = strlen(value);
        int quoted = n >= 2 && value[0] == '"' && value[n - 1] == '"';
        snprintf(ps->want[ps->nwant++], HID_NAME_MAX, "%.*s", (int)(quoted ? n - 2 : n), value + quoted);
    }
}

int controls_parse(controls *c, const char *path, const char *text, size_t len)
{
    ctl_parser *ps = calloc(1, sizeof *ps);
    if (!ps)
        return 1;
    ps->c = c;
    ps->scan.path = path;
    ps->scan.user = ps;
    ps->scan.section = ctl_section;
    ps->scan.entry = ctl_entry;
    int errors = len ? params_ini_scan_text(&ps->scan, text, len) : 0;
    /* a control that already held its value keeps it across a reload */
    for (int i = 0; i < ps->count; i++)
        for (int j = 0; j < c->count; j++)
            if (same_source(&ps->maps[i], &c->maps[j]) && same_target(&ps->maps[i], &c->maps[j])) {
                controls_map *m = &ps->maps[i];
                const controls_map *o = &c->maps[j];
                m->picked = o->picked, m->has_prev = o->has_prev, m->prev = o->prev, m->applied = o->applied;
                m->last_raw = o->last_raw, m->has_raw = o->has_raw;
            }
    memcpy(c->maps, ps->maps, sizeof c->maps[0] * (size_t)ps->count);
    c->count = ps->count;
    memcpy(c->want, ps->want, sizeof c->want);
    c->nwant = ps->nwant;
    for (int i = 0; i < c->nwant; i++)
        hid_hidapi_want(c->hidapi, c->want[i]);
    for (int i = 0; i < c->count; i++)
        if (c->maps[i].source == CONTROLS_SRC_HID)
            hid_hidapi_want(c->hidapi, c->maps[i].device);
    c->dirty = 0;
    free(ps);
    return errors;
}

char *controls_format(const controls *c, size_t *len)
{
    size_t cap = 512 + (size_t)c->count * 320 + (size_t)c->nwant * 160, n = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    n += (size_t)snprintf(out + n, cap - n,
                          "; controllers mapped to parameters (docs/controllers.md), written by hotloop's learn:\n"
                          "; scene.param = midi cc N [ch C] | midi cc14 N | midi note N | midi bend\n"
                          ";             | hid \"DEVICE\" byte B [bit b bits W] abs MIN MAX | delta | wrap\n"
                          ";             | osc /ADDRESS   then [range LO HI] [rel|rel64|toggle] [step S] [nopickup]\n");
    if (c->nwant) {
        n += (size_t)snprintf(out + n, cap - n, "\n[devices]\n");
        for (int i = 0; i < c->nwant; i++)
            n += (size_t)snprintf(out + n, cap - n, "hid = \"%s\"\n", c->want[i]);
    }
    n += (size_t)snprintf(out + n, cap - n, "\n[map]\n");
    for (int i = 0; i < c->count; i++) {
        const controls_map *m = &c->maps[i];
        char d[300], target[3 * PARAM_NAME_MAX];
        controls_describe(m, d, sizeof d);
        const param *p = c->host.lookup ? c->host.lookup(c->host.user, m->scene, m->param, &(int){ 0 }, &(int){ 0 })
                                        : NULL;
        int comps = p ? param_components(p->type) : m->component ? 3 : 1;
        if (comps == 3)
            snprintf(target, sizeof target, "%s.%s.%c", m->scene, m->param,
                     (p && p->type == PARAM_COLOR ? "rgb" : component_names)[m->component]);
        else
            snprintf(target, sizeof target, "%s.%s", m->scene, m->param);
        n += (size_t)snprintf(out + n, cap - n, "%s = %s\n", target, d);
    }
    *len = n;
    return out;
}

int controls_load(controls *c, const char *path)
{
    size_t len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        controls_parse(c, path, "", 0); /* no file: no mappings */
        return 0;
    }
    fclose(f);
    char *text = fsio_read(NULL, path, &len);
    if (!text) {
        diag_report(DIAG_ERROR, path, 0, 0, "cannot read the controller mappings: the old ones stay");
        return -1;
    }
    size_t blank = 0;
    while (blank < len && (text[blank] == ' ' || text[blank] == '\t' || text[blank] == '\n' || text[blank] == '\r'))
        blank++;
    if (blank == len && c->count) { /* a half-written save: the mappings stay (an empty table is "[map]") */
        diag_report(DIAG_WARNING, path, 0, 0, "the file is empty: the mappings stay as they were");
        free(text);
        return 0;
    }
    int errors = controls_parse(c, path, text, len);
    free(text);
    return errors;
}

int controls_save(controls *c, const char *path)
{
    size_t len = 0;
    char *text = controls_format(c, &len);
    if (!text)
        return -1;
    int rc = inifile_write_atomic(path, text, len);
    if (rc == 0) {
        c->dirty = 0;
        if (c->w)
            watch_set_content(c->w, path, text, len); /* our own save is no change */
        fprintf(stderr, "hotloop: controls: %d mapping%s written to %s\n", c->count, c->count == 1 ? "" : "s", path);
    }
    free(text);
    return rc;
}

/* ---- moving parameters ---- */

enum { MOVE_ABS, MOVE_JUMP, MOVE_STEPS, MOVE_TOGGLE, MOVE_SET };

/* a control moved: u in 0..1 (MOVE_ABS), steps (MOVE_STEPS), a press (MOVE_TOGGLE) */
static void move(controls *c, int index, int how, float u, int steps)
{
    controls_map *m = &c->maps[index];
    int si = -1, pi = -1;
    const param *p = c->host.lookup ? c->host.lookup(c->host.user, m->scene, m->param, &si, &pi) : NULL;
    if (!p || !c->host.value || !c->host.set)
        return;
    int comp = m->component < param_components(p->type) ? m->component : 0;
    float cur[3];
    c->host.value(c->host.user, si, pi, cur);
    float lo = m->has_range ? m->lo : p->min, hi = m->has_range ? m->hi : p->max, x;
    float bottom = lo < hi ? lo : hi, top = lo < hi ? hi : lo;
    if (how == MOVE_ABS || how == MOVE_JUMP) {
        x = lo + u * (hi - lo);
        if (p->type == PARAM_INT || p->type == PARAM_BOOL)
            x = floorf(x + 0.5f);
        if (!m->no_pickup && how == MOVE_ABS) {
            float tol = (top - bottom) * PICKUP_TOLERANCE;
            if (p->type == PARAM_INT || p->type == PARAM_BOOL)
                tol = tol > 0.5f ? tol : 0.5f;
            /* someone else moved the value (a slider, undo, a reload, the playhead on a track) */
            if (m->picked && !c->hold_pickup && fabsf(cur[comp] - m->applied) > tol * 0.5f)
                m->picked = 0;
            if (!m->picked) {
                int crossed = m->has_prev && (m->prev - cur[comp]) * (x - cur[comp]) <= 0;
                m->picked = crossed || fabsf(x - cur[comp]) <= tol;
            }
            m->prev = x;
            m->has_prev = 1;
            if (!m->picked)
                return;
        }
    } else if (how == MOVE_STEPS) {
        float step = m->step > 0 ? m->step : p->step > 0 ? p->step : (p->max - p->min) / 100.0f;
        if (p->type == PARAM_INT && step < 1)
            step = 1;
        x = cur[comp] + (float)steps * step * (lo <= hi ? 1.0f : -1.0f);
        x = x < bottom ? bottom : x > top ? top : x;
    } else if (how == MOVE_TOGGLE) {
        x = fabsf(cur[comp] - hi) < fabsf(cur[comp] - lo) ? lo : hi;
    } else {
        x = u;
    }
    if (x == cur[comp] && how != MOVE_SET)
        return;
    float v[3] = { cur[0], cur[1], cur[2] };
    v[comp] = x;
    c->host.set(c->host.user, si, pi, v, index);
    c->host.value(c->host.user, si, pi, cur);
    m->applied = cur[comp];
    c->edits++;
}

/* ---- learn ---- */

static void learn_reset_hid(controls *c)
{
    for (int i = 0; i < c->nhid; i++) {
        hid_state *h = &c->hid[i];
        free(h->seq);
        h->seq = NULL;
        h->nseq = 0;
        h->has_base = h->has_last;
        memcpy(h->base, h->last, sizeof h->base);
        memset(h->noise, 0, sizeof h->noise);
    }
}

void controls_learn(controls *c, const char *scene, const char *name, double now_ms)
{
    learn_state *l = &c->learn;
    memset(l, 0, sizeof *l);
    l->on = 1;
    snprintf(l->scene, sizeof l->scene, "%s", scene);
    snprintf(l->param, sizeof l->param, "%s", name);
    l->start_ms = now_ms;
    l->cand = MIDI_NONE;
    learn_reset_hid(c);
    fprintf(stderr, "hotloop: controls: learning %s.%s: move a control\n", scene, name);
}

void controls_learn_cancel(controls *c)
{
    c->learn.on = 0;
    learn_reset_hid(c);
}

const char *controls_learning(const controls *c, char *buf, size_t size)
{
    if (c->learn.on)
        snprintf(buf, size, "%s.%s", c->learn.scene, c->learn.param);
    else if (size)
        buf[0] = '\0';
    return buf;
}

int controls_learned(controls *c, int *index)
{
    if (!c->learn.learned)
        return 0;
    c->learn.learned = 0;
    if (index)
        *index = c->learn.learned_index;
    return 1;
}

static void bind(controls *c, controls_map *m)
{
    learn_state *l = &c->learn;
    strcpy(m->scene, l->scene);
    strcpy(m->param, l->param);
    const param *p = c->host.lookup ? c->host.lookup(c->host.user, m->scene, m->param, &(int){ 0 }, &(int){ 0 }) : NULL;
    if (p && p->type == PARAM_BOOL && m->source == CONTROLS_SRC_MIDI && m->kind == MIDI_NOTE_ON)
        m->mode = CONTROLS_TOGGLE;
    /* learning again moves the parameter to the new control, and the control to it alone */
    controls_remove_target(c, m->scene, m->param);
    for (int i = c->count - 1; i >= 0; i--) {
        controls_map o = c->maps[i];
        if (o.source == CONTROLS_SRC_MIDI && (o.channel < 0 || m->channel < 0))
            o.channel = m->channel; /* "any channel" overlaps every channel */
        if (same_source(&o, m))
            remove_at(c, i);
    }
    int i = controls_add(c, m);
    char d[300];
    controls_describe(m, d, sizeof d);
    fprintf(stderr, "hotloop: controls: learned %s.%s = %s\n", m->scene, m->param, d);
    l->on = 0;
    l->learned = i >= 0;
    l->learned_index = i;
    learn_reset_hid(c);
}

/* the CC candidate's values: relative encoders repeat small steps around 0 or 64 */
static void bind_cc(controls *c)
{
    learn_state *l = &c->learn;
    controls_map m;
    memset(&m, 0, sizeof m);
    m.source = CONTROLS_SRC_MIDI;
    m.kind = MIDI_CC;
    m.channel = l->cand_ch;
    m.number = l->cand_num;
    int n = l->ncand < 8 ? l->ncand : 8, repeat = 0, near0 = 1, near64 = 1;
    for (int i = 0; i < n; i++) {
        int v = l->cand_vals[i];
        repeat |= i > 0 && v == l->cand_vals[i - 1];
        near0 &= (v >= 1 && v <= 15) || v >= 113;
        near64 &= v >= 56 && v <= 72 && v != 64;
    }
    if (n >= 2 && repeat && near0)
        m.mode = CONTROLS_REL;
    else if (n >= 2 && repeat && near64)
        m.mode = CONTROLS_REL64;
    bind(c, &m);
}

static void learn_midi(controls *c, const midi_event *ev, double now_ms)
{
    learn_state *l = &c->learn;
    controls_map m;
    memset(&m, 0, sizeof m);
    m.source = CONTROLS_SRC_MIDI;
    m.channel = ev->channel;
    switch (ev->kind) {
    case MIDI_CC14: /* the LSB of a pair arrived: a 14-bit control */
        m.kind = MIDI_CC14;
        m.number = ev->number;
        bind(c, &m);
        return;
    case MIDI_NOTE_ON: case MIDI_BEND:
        m.kind = ev->kind;
        m.number = ev->kind == MIDI_BEND ? 0 : ev->number;
        bind(c, &m);
        return;
    case MIDI_CC:
        if (l->cand != MIDI_CC || l->cand_ch != ev->channel || l->cand_num != ev->number) {
            l->cand = MIDI_CC;
            l->cand_ch = ev->channel;
            l->cand_num = ev->number;
            l->ncand = 0;
            l->cand_ms = now_ms;
        }
        if (l->ncand < 8)
            l->cand_vals[l->ncand] = ev->value;
        if (++l->ncand >= 4)
            bind_cc(c);
        return;
    default:
        return;
    }
}

static hid_state *hid_find(controls *c, const char *device, int size)
{
    for (int i = 0; i < c->nhid; i++)
        if (!strcmp(c->hid[i].name, device))
            return &c->hid[i];
    if (c->nhid == HID_DEVS)
        return NULL;
    hid_state *h = &c->hid[c->nhid++];
    memset(h, 0, sizeof *h);
    snprintf(h->name, sizeof h->name, "%s", device);
    h->size = size;
    return h;
}

static void learn_hid_finish(controls *c, hid_state *h)
{
    hid_learn_desc d = { h->base, h->noise, h->seq, h->nseq, h->size };
    hid_field f;
    if (hid_learn(&d, &f) != 0) {
        free(h->seq);
        h->seq = NULL;
        h->nseq = 0;
        return;
    }
    controls_map m;
    memset(&m, 0, sizeof m);
    m.source = CONTROLS_SRC_HID;
    snprintf(m.device, sizeof m.device, "%s", h->name);
    m.field = f;
    m.channel = -1;
    bind(c, &m);
}

static void learn_hid(controls *c, hid_state *h, const uint8_t *r, double now_ms)
{
    learn_state *l = &c->learn;
    if (!h->has_base) {
        memcpy(h->base, r, (size_t)h->size);
        h->has_base = 1;
        return;
    }
    if (now_ms - l->start_ms < LEARN_HOLD_MS) {
        for (int i = 0; i < h->size; i++)
            h->noise[i] |= (uint8_t)(r[i] ^ h->base[i]);
        return;
    }
    int moved = 0;
    for (int i = 0; i < h->size; i++)
        moved |= (r[i] ^ h->base[i]) & ~h->noise[i];
    if (!moved && !h->nseq)
        return;
    if (!h->seq && !(h->seq = malloc((size_t)LEARN_REPORTS * HID_REPORT_MAX)))
        return;
    memcpy(h->seq + (size_t)h->nseq * (size_t)h->size, r, (size_t)h->size);
    h->nseq++;
    if (moved)
        h->changed_ms = now_ms;
    if (h->nseq == LEARN_REPORTS)
        learn_hid_finish(c, h);
}

static void learn_poll(controls *c, double now_ms)
{
    learn_state *l = &c->learn;
    if (!l->on)
        return;
    if (l->cand == MIDI_CC && l->ncand > 0 && now_ms - l->cand_ms >= LEARN_MIDI_MS) {
        bind_cc(c);
        return;
    }
    for (int i = 0; i < c->nhid && l->on; i++) {
        hid_state *h = &c->hid[i];
        if (h->nseq >= 2 && now_ms - h->changed_ms >= LEARN_QUIET_MS)
            learn_hid_finish(c, h);
    }
}

/* ---- events ---- */

void controls_midi(controls *c, const midi_event *ev, double now_ms)
{
    c->now_ms = now_ms;
    if (c->learn.on) {
        learn_midi(c, ev, now_ms);
        return;
    }
    for (int i = 0; i < c->count; i++) {
        controls_map *m = &c->maps[i];
        if (m->source != CONTROLS_SRC_MIDI || (m->channel >= 0 && m->channel != ev->channel))
            continue;
        int note = ev->kind == MIDI_NOTE_ON || ev->kind == MIDI_NOTE_OFF;
        if (note ? m->kind != MIDI_NOTE_ON : m->kind != ev->kind)
            continue;
        if (m->kind != MIDI_BEND && m->number != ev->number)
            continue;
        switch (ev->kind) {
        case MIDI_CC:
            if (m->mode == CONTROLS_REL)
                move(c, i, MOVE_STEPS, 0, ev->value < 64 ? ev->value : ev->value - 128);
            else if (m->mode == CONTROLS_REL64)
                move(c, i, MOVE_STEPS, 0, ev->value - 64);
            else
                move(c, i, MOVE_ABS, (float)ev->value / 127.0f, 0);
            break;
        case MIDI_CC14: case MIDI_BEND: move(c, i, MOVE_ABS, (float)ev->value / 16383.0f, 0); break;
        case MIDI_NOTE_ON:
            if (m->mode == CONTROLS_TOGGLE) {
                move(c, i, MOVE_TOGGLE, 0, 0);
            } else { /* a pad is held: the top of the range while down (a button: no pickup) */
                move(c, i, MOVE_JUMP, 1, 0);
            }
            break;
        case MIDI_NOTE_OFF:
            if (m->mode != CONTROLS_TOGGLE)
                move(c, i, MOVE_JUMP, 0, 0);
            break;
        default: break;
        }
    }
}

void controls_hid(controls *c, const char *device, const uint8_t *report, int size, double now_ms)
{
    c->now_ms = now_ms;
    if (size <= 0 || !device)
        return;
    if (size > HID_REPORT_MAX)
        size = HID_REPORT_MAX;
    hid_state *h = hid_find(c, device, size);
    if (h && h->size != size) { /* a device with several report sizes: learn the size it sends now */
        h->size = size;
        h->has_last = h->has_base = 0;
        h->nseq = 0;
    }
    if (h && c->learn.on)
        learn_hid(c, h, report, now_ms);
    if (h) {
        memcpy(h->last, report, (size_t)size);
        h->has_last = 1;
    }
    if (c->learn.on)
        return;
    for (int i = 0; i < c->count; i++) {
        controls_map *m = &c->maps[i];
        if (m->source != CONTROLS_SRC_HID || strcmp(m->device, device))
            continue;
        int raw = hid_field_read(&m->field, report, size), had = m->has_raw, last = m->last_raw;
        m->last_raw = raw;
        m->has_raw = 1;
        switch (m->field.mode) {
        case HID_ABSOLUTE:
            if (had && raw == last)
                break; /* another control of the device moved */
            if (m->mode == CONTROLS_TOGGLE) {
                if (hid_field_unit(&m->field, raw) > 0.5f)
                    move(c, i, MOVE_TOGGLE, 0, 0);
            } else {
                move(c, i, m->field.bits == 1 ? MOVE_JUMP : MOVE_ABS, hid_field_unit(&m->field, raw), 0);
            }
            break;
        case HID_DELTA:
            if (raw)
                move(c, i, MOVE_STEPS, 0, hid_field_step(&m->field, 0, raw));
            break;
        case HID_WRAP:
            if (had && raw != last)
                move(c, i, MOVE_STEPS, 0, hid_field_step(&m->field, last, raw));
            break;
        default: break;
        }
    }
}

void controls_osc(controls *c, const char *path, const float *v, int n, double now_ms)
{
    c->now_ms = now_ms;
    if (!path || n < 1)
        return;
    if (!strncmp(path, "/param/", 7)) {
        char scene[PARAM_NAME_MAX] = "", name[PARAM_NAME_MAX];
        const char *rest = path + 7, *slash = strchr(rest, '/');
        if (slash) {
            if ((size_t)(slash - rest) >= sizeof scene || strlen(slash + 1) >= sizeof name)
                return;
            memcpy(scene, rest, (size_t)(slash - rest));
            scene[slash - rest] = '\0';
            strcpy(name, slash + 1);
        } else if (strlen(rest) < sizeof name) {
            strcpy(name, rest);
        } else {
            return;
        }
        int si = -1, pi = -1;
        const param *p = c->host.lookup ? c->host.lookup(c->host.user, slash ? scene : NULL, name, &si, &pi) : NULL;
        if (!p || !c->host.value || !c->host.set)
            return;
        float cur[3];
        c->host.value(c->host.user, si, pi, cur);
        for (int i = 0; i < n && i < param_components(p->type); i++)
            cur[i] = v[i];
        c->host.set(c->host.user, si, pi, cur, -1);
        c->edits++;
        return;
    }
    if (c->learn.on) {
        controls_map m;
        memset(&m, 0, sizeof m);
        m.source = CONTROLS_SRC_OSC;
        m.channel = -1;
        if (strlen(path) < sizeof m.osc) {
            strcpy(m.osc, path);
            bind(c, &m);
        }
        return;
    }
    for (int i = 0; i < c->count; i++)
        if (c->maps[i].source == CONTROLS_SRC_OSC && !strcmp(c->maps[i].osc, path))
            move(c, i, MOVE_ABS, v[0] < 0 ? 0 : v[0] > 1 ? 1 : v[0], 0);
}

/* ---- inputs ---- */

static void on_midi(void *user, const midi_event *ev)
{
    controls *c = user;
    controls_midi(c, ev, c->now_ms);
}

static void on_hid(void *user, const char *device, const uint8_t *report, int size)
{
    controls *c = user;
    controls_hid(c, device, report, size, c->now_ms);
}

static void on_osc(void *user, const char *path, const float *v, int n)
{
    controls *c = user;
    controls_osc(c, path, v, n, c->now_ms);
}

controls *controls_open(const controls_host *host, const controls_opts *o)
{
    controls *c = controls_new(host);
    if (!c)
        return NULL;
    controls_opts none = { 0 };
    if (!o)
        o = &none;
    if (!o->no_midi)
        c->alsa = midi_alsa_open();
    if (o->midi_raw && !(c->mraw = midi_raw_open(o->midi_raw)))
        fprintf(stderr, "hotloop: midi-raw: bad path '%s'\n", o->midi_raw);
    if (!o->no_hid)
        c->hidapi = hid_hidapi_open();
    if (o->hid_raw && !(c->hraw = hid_raw_open(o->hid_raw)))
        fprintf(stderr, "hotloop: hid-raw: '%s' is not PATH:REPORT_SIZE\n", o->hid_raw);
    if (o->osc_port >= 0) {
        int port = o->osc_port ? o->osc_port : CONTROLS_OSC_PORT;
        c->osc = osc_open(o->osc_addr, port);
        if (c->osc)
            snprintf(c->osc_where, sizeof c->osc_where, "%.40s:%d", o->osc_addr ? o->osc_addr : "127.0.0.1", port);
    }
    return c;
}

int controls_poll(controls *c, double now_ms)
{
    c->now_ms = now_ms;
    c->edits = 0;
    midi_alsa_poll(c->alsa, on_midi, c);
    midi_raw_poll(c->mraw, now_ms, on_midi, c);
    hid_hidapi_poll(c->hidapi, now_ms, on_hid, c);
    hid_raw_poll(c->hraw, now_ms, on_hid, c);
    osc_poll(c->osc, on_osc, c);
    learn_poll(c, now_ms);
    return c->edits;
}

const char *controls_status(const controls *c, char *buf, size_t size)
{
    char midi[80] = "", hid[80] = "", osc[80] = "", learn[96] = "";
    if (c->alsa)
        snprintf(midi, sizeof midi, "seq %d in", midi_alsa_port_count(c->alsa));
    if (c->mraw)
        snprintf(midi + strlen(midi), sizeof midi - strlen(midi), "%sraw%s", midi[0] ? ", " : "",
                 midi_raw_is_open(c->mraw) ? "" : " (waiting)");
    int nh = hid_hidapi_count(c->hidapi) + (c->hraw != NULL);
    snprintf(hid, sizeof hid, "%d", nh);
    /* short enough for the panel: the local address goes without saying */
    const char *where = c->osc_where;
    if (!strncmp(where, "127.0.0.1:", 10))
        where += 9;
    snprintf(osc, sizeof osc, "%s", c->osc ? where : "off");
    if (c->learn.on)
        snprintf(learn, sizeof learn, "LEARN %s.%s: move a control  ", c->learn.scene, c->learn.param);
    snprintf(buf, size, "%s%smidi %s  hid %s  osc %s  %d map%s", c->record ? "REC  " : "", learn,
             midi[0] ? midi : "off", hid, osc, c->count, c->count == 1 ? "" : "s");
    return buf;
}

void controls_free(controls *c)
{
    if (!c)
        return;
    if (c->gesture && c->lv)
        live_end_gesture(c->lv);
    midi_alsa_close(c->alsa);
    midi_raw_close(c->mraw);
    hid_hidapi_close(c->hidapi);
    hid_raw_close(c->hraw);
    osc_close(c->osc);
    watch_close(c->w);
    for (int i = 0; i < c->nhid; i++)
        free(c->hid[i].seq);
    free(c);
}

/* ---- the editor's host: live.h ---- */

static float local_time(controls *c, const scene_ctx *s)
{
    float t = (float)(c->tl->t - s->start);
    return t < 0 ? 0 : t > s->length ? s->length : t;
}

static const param *live_lookup(void *user, const char *scene, const char *name, int *si, int *pi)
{
    controls *c = user;
    demo *dm = live_demo(c->lv);
    int n = demo_scene_count(dm);
    int under = scene ? -1 : project_scene_at(demo_project(dm), (float)c->tl->t, NULL);
    for (int pass = 0; pass < 2; pass++)
        for (int s = 0; s < n; s++) {
            scene_ctx *sc = demo_scene(dm, s);
            if (scene ? strcmp(sc->name, scene) : pass == 0 && s != under)
                continue;
            int p = params_find(&sc->params, name);
            if (p >= 0) {
                *si = s;
                *pi = p;
                return &sc->params.items[p];
            }
        }
    return NULL;
}

static void live_value(void *user, int si, int pi, float v[3])
{
    controls *c = user;
    scene_ctx *s = demo_scene(live_demo(c->lv), si);
    param_eval(&s->params.items[pi], local_time(c, s), v);
}

static void live_set(void *user, int si, int pi, const float v[3], int control)
{
    controls *c = user;
    scene_ctx *s = demo_scene(live_demo(c->lv), si);
    float t = local_time(c, s);
    if (!c->gesture || c->gesture_control != control) {
        if (c->gesture)
            live_end_gesture(c->lv);
        live_begin_gesture(c->lv);
        c->gesture = 1;
        c->gesture_control = control;
    }
    c->gesture_ms = c->now_ms;
    param *p = &s->params.items[pi];
    if (c->record && c->tl->playing && p->nkeys == 0) {
        /* recording an untracked parameter gives it a track: a first key holding the
         * constant two frames before the knob's, so the picture before stays as it was */
        float cur[3], t0 = t - 2.0f / 60.0f;
        t0 = t0 < 0 ? 0 : t0;
        param_eval(p, t0, cur);
        param_add_key(p, t0, cur, INTERP_LINEAR, 0);
        live_set_param(c->lv, si, pi, cur, t0, c->now_ms); /* scheduled for write-back like any key */
    }
    live_set_param(c->lv, si, pi, v, t, c->now_ms);
}

controls *controls_open_live(live *lv, timeline *tl, const char *root, const controls_opts *o)
{
    controls_host host = { 0 };
    controls *c = controls_open(&host, o);
    if (!c)
        return NULL;
    c->host = (controls_host){ c, live_lookup, live_value, live_set };
    c->lv = lv;
    c->tl = tl;
    char dir[480];
    snprintf(dir, sizeof dir, "%s/scenes", root && *root ? root : ".");
    snprintf(c->ini_path, sizeof c->ini_path, "%s/controls.ini", dir);
    c->w = watch_open();
    if (c->w)
        watch_add_dir_only(c->w, dir);
    int errors = controls_load(c, c->ini_path);
    if (c->count || errors)
        fprintf(stderr, "hotloop: controls: %d mapping%s from %s%s\n", c->count, c->count == 1 ? "" : "s",
                c->ini_path, errors ? " (with errors)" : "");
    const char *learn = getenv("HOTLOOP_LEARN"); /* scripted learn: "scene.param" */
    controls_map m;
    if (learn && !parse_target(learn, &m))
        controls_learn(c, m.scene, m.param, 0);
    return c;
}

static void on_file(void *user, const char *path)
{
    controls *c = user;
    if (strcmp(path, c->ini_path))
        return;
    int errors = controls_load(c, c->ini_path);
    fprintf(stderr, "reload %s %s: %d mapping%s\n", path, errors ? "with errors" : "ok", c->count,
            c->count == 1 ? "" : "s");
}

int controls_update_live(controls *c, double now_ms)
{
    if (!c)
        return 0;
    if (c->w)
        watch_poll(c->w, on_file, c);
    c->hold_pickup = c->record && c->tl->playing;
    if (c->learn.on && c->learn.start_ms == 0)
        c->learn.start_ms = now_ms; /* a learn asked for before the first frame */
    int edits = controls_poll(c, now_ms);
    if (controls_learned(c, NULL) || c->dirty)
        controls_save(c, c->ini_path);
    if (c->gesture && now_ms - c->gesture_ms > GESTURE_QUIET_MS) {
        live_end_gesture(c->lv);
        c->gesture = 0;
    }
    return edits;
}

void controls_set_record(controls *c, int armed)
{
    if (!c)
        return;
    c->record = armed;
    fprintf(stderr, "hotloop: controls: record %s\n", armed ? "armed: knob moves while playing write keys" : "off");
}

int controls_record(const controls *c)
{
    return c && c->record;
}
