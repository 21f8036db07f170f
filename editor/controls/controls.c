/* controls: the controller mapping table. Sources (MIDI, HID report fields, OSC) map onto
 * scene.param with a range; a mapping is added, replaced (same source and target), removed,
 * and described the way controls.ini writes it or in a short label for the panels. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "controls_internal.h"

controls *controls_new(const controls_host *host)
{
    controls *c = calloc(1, sizeof *c);
    if (c && host)
        c->host = *host;
    return c;
}

void controls_free(controls *c)
{
    if (!c)
        return;
    _controls_close_live(c);
    _controls_close_inputs(c);
    _controls_learn_free(c);
    free(c);
}

int controls_count(const controls *c) { return c ? c->count : 0; }
const controls_map *controls_get(const controls *c, int i) { return c && i >= 0 && i < c->count ? &c->maps[i] : NULL; }

int _controls_same_source(const controls_map *a, const controls_map *b)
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

int _controls_same_target(const controls_map *a, const controls_map *b)
{
    return !strcmp(a->scene, b->scene) && !strcmp(a->param, b->param) && a->component == b->component;
}

int controls_add(controls *c, const controls_map *m)
{
    for (int i = 0; i < c->count; i++)
        if (_controls_same_source(&c->maps[i], m) && _controls_same_target(&c->maps[i], m)) {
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

void _controls_remove_at(controls *c, int i)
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
            _controls_remove_at(c, i);
            n++;
        }
    return n;
}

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
