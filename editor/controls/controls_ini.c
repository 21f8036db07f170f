/* controls_ini: scenes/controls.ini, the mapping table as text (docs/controllers.md):
 * parsed line by line (each bad line reported as path:line: error, the good ones kept),
 * written back after a learn, loaded from disk and saved atomically. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "controls_internal.h"
#include "diag.h"
#include "live/inifile.h"
#include "platform/fsio.h"
#include "text/params_ini.h"

static const char *const component_names = "xyz";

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
const char *_controls_parse_target(const char *key, controls_map *m)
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

/* "midi cc N" | "midi cc14 N" | "midi note N" | "midi bend": the index of the first
 * word after it, -1 after an error */
static int midi_source(params_ini_scan *s, int line, char **tok, int n, controls_map *m)
{
    char shown[48];
    m->source = CONTROLS_SRC_MIDI;
    const char *k = n > 1 ? tok[1] : "";
    m->kind = !strcmp(k, "cc") ? MIDI_CC : !strcmp(k, "cc14") ? MIDI_CC14 : !strcmp(k, "note") ? MIDI_NOTE_ON
            : !strcmp(k, "bend") ? MIDI_BEND : MIDI_NONE;
    if (m->kind == MIDI_NONE) {
        params_ini_error(s, line, "unknown MIDI control '%s' (expected cc N, cc14 N, note N or bend)",
                         params_shown(shown, sizeof shown, k));
        return -1;
    }
    if (m->kind == MIDI_BEND)
        return 2;
    if (n < 3 || !int_word(tok[2], 0, m->kind == MIDI_CC14 ? 31 : 127, &m->number)) {
        params_ini_error(s, line, "midi %s takes a number 0..%d", k, m->kind == MIDI_CC14 ? 31 : 127);
        return -1;
    }
    return 3;
}

/* "hid DEVICE" (its field follows in the options): 2, -1 after an error */
static int hid_source(params_ini_scan *s, int line, char **tok, int n, controls_map *m)
{
    m->source = CONTROLS_SRC_HID;
    if (n < 2 || !tok[1][0] || strlen(tok[1]) >= HID_NAME_MAX) {
        params_ini_error(s, line, "hid takes a device name (in quotes when it has spaces)");
        return -1;
    }
    strcpy(m->device, tok[1]);
    m->field = (hid_field){ .byte = -1, .bits = 8 };
    return 2;
}

/* "osc /ADDRESS": 2, -1 after an error */
static int osc_source(params_ini_scan *s, int line, char **tok, int n, controls_map *m)
{
    m->source = CONTROLS_SRC_OSC;
    if (n < 2 || tok[1][0] != '/' || strlen(tok[1]) >= CONTROLS_PATH_MAX) {
        params_ini_error(s, line, "osc takes an address starting with '/'");
        return -1;
    }
    strcpy(m->osc, tok[1]);
    return 2;
}

/* the source, the value's first words: the index of the first option, -1 after an error */
static int map_source(params_ini_scan *s, int line, char **tok, int n, controls_map *m)
{
    char shown[48];
    if (!strcmp(tok[0], "midi"))
        return midi_source(s, line, tok, n, m);
    if (!strcmp(tok[0], "hid"))
        return hid_source(s, line, tok, n, m);
    if (!strcmp(tok[0], "osc"))
        return osc_source(s, line, tok, n, m);
    params_ini_error(s, line, "unknown source '%s' (expected midi, hid or osc)",
                     params_shown(shown, sizeof shown, tok[0]));
    return -1;
}

/* the options of every source (range, step, ch, rel, rel64, toggle, nopickup) at tok[*i]:
 * 1 when it was one (*i at its last word), 0 when it is not, -1 after an error */
static int map_option(params_ini_scan *s, int line, char **tok, int n, int *i, controls_map *m)
{
    const char *w = tok[*i];
    if (!strcmp(w, "range")) {
        int ok = *i + 2 < n && params_parse_number(tok[*i + 1], &m->lo) && params_parse_number(tok[*i + 2], &m->hi) &&
                 m->lo != m->hi;
        m->has_range = 1;
        *i += 2;
        if (!ok) {
            params_ini_error(s, line, "'range' takes two different numbers: range LO HI (HI < LO inverts)");
            return -1;
        }
    } else if (!strcmp(w, "step")) {
        if (!(*i + 1 < n && params_parse_number(tok[++*i], &m->step) && m->step > 0)) {
            params_ini_error(s, line, "'step' takes a positive number");
            return -1;
        }
    } else if (!strcmp(w, "ch") && m->source == CONTROLS_SRC_MIDI) {
        if (*i + 1 < n && !strcmp(tok[*i + 1], "any")) {
            m->channel = -1;
        } else if (*i + 1 >= n || !int_word(tok[*i + 1], 1, 16, &m->channel)) {
            params_ini_error(s, line, "'ch' takes a MIDI channel 1..16 or 'any'");
            return -1;
        } else {
            m->channel--;
        }
        ++*i;
    } else if (!strcmp(w, "rel") || !strcmp(w, "rel64")) {
        if (m->source != CONTROLS_SRC_MIDI || m->kind != MIDI_CC) {
            params_ini_error(s, line, "'%s' is for a MIDI cc (a HID encoder is 'delta' or 'wrap')", w);
            return -1;
        }
        m->mode = w[3] ? CONTROLS_REL64 : CONTROLS_REL;
    } else if (!strcmp(w, "toggle")) {
        m->mode = CONTROLS_TOGGLE;
    } else if (!strcmp(w, "nopickup")) {
        m->no_pickup = 1;
    } else {
        return 0;
    }
    return 1;
}

/* a HID field's words (byte, bit, bits, be, signed, invert, abs, delta, wrap) at tok[*i]:
 * 1 when it was one (*i at its last word), 0 when it is not, -1 after a bad value */
static int hid_option(params_ini_scan *s, int line, char **tok, int n, int *i, hid_field *f)
{
    const char *w = tok[*i];
    int ok = 1;
    if (!strcmp(w, "byte")) {
        ok = *i + 1 < n && int_word(tok[++*i], 0, HID_REPORT_MAX - 1, &f->byte);
    } else if (!strcmp(w, "bit")) {
        ok = *i + 1 < n && int_word(tok[++*i], 0, 7, &f->bit);
    } else if (!strcmp(w, "bits")) {
        ok = *i + 1 < n && int_word(tok[++*i], 1, 16, &f->bits) && (f->bits <= 8 || f->bits == 16);
    } else if (!strcmp(w, "be")) {
        f->big_endian = 1;
    } else if (!strcmp(w, "signed")) {
        f->is_signed = 1;
    } else if (!strcmp(w, "invert")) {
        f->invert = 1;
    } else if (!strcmp(w, "abs")) {
        ok = *i + 2 < n && int_word(tok[*i + 1], -65536, 65535, &f->min) &&
             int_word(tok[*i + 2], -65536, 65535, &f->max) && f->min < f->max;
        f->mode = HID_ABSOLUTE;
        *i += 2;
    } else if (!strcmp(w, "delta") || !strcmp(w, "wrap")) {
        f->mode = w[0] == 'd' ? HID_DELTA : HID_WRAP;
        f->is_signed |= f->mode == HID_DELTA; /* steps both ways */
    } else {
        return 0;
    }
    if (!ok) {
        params_ini_error(s, line, "bad value after '%s' (byte 0..%d, bit 0..7, bits 1..8 or 16, abs MIN MAX)", w,
                         HID_REPORT_MAX - 1);
        return -1;
    }
    return 1;
}

/* the words after the source, one option at a time: 0, or -1 after an error */
static int map_options(params_ini_scan *s, int line, char **tok, int n, int i, controls_map *m)
{
    char shown[48];
    for (; i < n; i++) {
        int r = map_option(s, line, tok, n, &i, m);
        if (!r && m->source == CONTROLS_SRC_HID)
            r = hid_option(s, line, tok, n, &i, &m->field);
        if (!r)
            params_ini_error(s, line, "unexpected '%s'", params_shown(shown, sizeof shown, tok[i]));
        if (r <= 0)
            return -1;
    }
    return 0;
}

/* what the words cannot tell one by one: a HID field whole, a toggle on a note, room in the
 * table; 0, or -1 after an error */
static int map_check(ctl_parser *ps, int line, controls_map *m)
{
    params_ini_scan *s = &ps->scan;
    hid_field *f = &m->field;
    if (m->source == CONTROLS_SRC_HID) {
        if (f->byte < 0 || f->mode == HID_MODE_NONE) {
            params_ini_error(s, line, "a hid control needs 'byte B' and a mode: 'abs MIN MAX', 'delta' or 'wrap'");
            return -1;
        }
        if (f->bits < 8 && f->bit + f->bits > 8) {
            params_ini_error(s, line, "bit %d bits %d runs past the byte", f->bit, f->bits);
            return -1;
        }
        if (f->bits == 8 || f->bits == 16)
            f->bit = 0;
    }
    if (m->mode == CONTROLS_TOGGLE && m->source == CONTROLS_SRC_MIDI && m->kind != MIDI_NOTE_ON) {
        params_ini_error(s, line, "'toggle' is for a note or a HID button");
        return -1;
    }
    if (ps->count == CONTROLS_MAX) {
        params_ini_error(s, line, "more than %d mappings", CONTROLS_MAX);
        return -1;
    }
    return 0;
}

/* a [map] line: "scene.param = SOURCE [options]" */
static void ctl_map_entry(ctl_parser *ps, const char *key, const char *value, int line)
{
    params_ini_scan *s = &ps->scan;
    char buf[256], *tok[40], shown[48];
    controls_map m;
    memset(&m, 0, sizeof m);
    m.channel = -1;
    m.line = line;
    const char *why = _controls_parse_target(key, &m);
    if (why) {
        params_ini_error(s, line, "bad target '%s': %s", params_shown(shown, sizeof shown, key), why);
        return;
    }
    snprintf(buf, sizeof buf, "%s", value);
    int n = words(buf, tok, 40);
    if (n < 0) {
        params_ini_error(s, line, "unclosed quote or too many words");
        return;
    }
    if (n < 1) {
        params_ini_error(s, line, "'%s' has no source (midi, hid or osc)", key);
        return;
    }
    int first = map_source(s, line, tok, n, &m);
    if (first < 0 || map_options(s, line, tok, n, first, &m) || map_check(ps, line, &m))
        return;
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
            if (_controls_same_source(&ps->maps[i], &c->maps[j]) && _controls_same_target(&ps->maps[i], &c->maps[j])) {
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
        diag_info("hotloop: controls: %d mapping%s written to %s", c->count, c->count == 1 ? "" : "s", path);
    }
    free(text);
    return rc;
}
