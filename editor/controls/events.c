/* events: a MIDI, HID or OSC event finds the mappings of its control and moves their
 * parameters (while learning, learn sees it first). The backends call these through
 * inputs.c; the tests call them directly. */
#include <stdio.h>
#include <string.h>
#include "controls_internal.h"

void controls_midi(controls *c, const midi_event *ev, double now_ms)
{
    c->now_ms = now_ms;
    if (c->learn.on) {
        _controls_learn_midi(c, ev, now_ms);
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
                _controls_move(c, i, MOVE_STEPS, 0, ev->value < 64 ? ev->value : ev->value - 128);
            else if (m->mode == CONTROLS_REL64)
                _controls_move(c, i, MOVE_STEPS, 0, ev->value - 64);
            else
                _controls_move(c, i, MOVE_ABS, (float)ev->value / 127.0f, 0);
            break;
        case MIDI_CC14: case MIDI_BEND: _controls_move(c, i, MOVE_ABS, (float)ev->value / 16383.0f, 0); break;
        case MIDI_NOTE_ON:
            if (m->mode == CONTROLS_TOGGLE) {
                _controls_move(c, i, MOVE_TOGGLE, 0, 0);
            } else { /* a pad is held: the top of the range while down (a button: no pickup) */
                _controls_move(c, i, MOVE_JUMP, 1, 0);
            }
            break;
        case MIDI_NOTE_OFF:
            if (m->mode != CONTROLS_TOGGLE)
                _controls_move(c, i, MOVE_JUMP, 0, 0);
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
    _controls_learn_hid_report(c, device, report, size, now_ms);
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
                    _controls_move(c, i, MOVE_TOGGLE, 0, 0);
            } else {
                _controls_move(c, i, m->field.bits == 1 ? MOVE_JUMP : MOVE_ABS, hid_field_unit(&m->field, raw), 0);
            }
            break;
        case HID_DELTA:
            if (raw)
                _controls_move(c, i, MOVE_STEPS, 0, hid_field_step(&m->field, 0, raw));
            break;
        case HID_WRAP:
            if (had && raw != last)
                _controls_move(c, i, MOVE_STEPS, 0, hid_field_step(&m->field, last, raw));
            break;
        default: break;
        }
    }
}

/* An OSC message that changes nothing is said once per address, in Messages and on stderr; past
 * CONTROLS_OSC_SAID addresses, one last line says that the rest are dropped without a word. */
static void osc_drop(controls *c, const char *path, const char *fmt, const char *what)
{
    uint32_t h = 2166136261u;
    for (const char *p = path; *p; p++)
        h = (h ^ (unsigned char)*p) * 16777619u;
    for (int i = 0; i < c->nosc_said && i < CONTROLS_OSC_SAID; i++)
        if (c->osc_said[i] == h)
            return;
    if (c->nosc_said < CONTROLS_OSC_SAID) {
        c->osc_said[c->nosc_said++] = h;
        char shown[96];
        snprintf(shown, sizeof shown, "%s", path);
        for (char *s = shown; *s; s++)
            if ((unsigned char)*s < 32 || (unsigned char)*s > 126)
                *s = '?'; /* a sender's bytes, printable */
        char line[256];
        snprintf(line, sizeof line, fmt, what);
        diag_report(DIAG_WARNING, NULL, 0, 0, "OSC %s: %s (dropped; said once for this address)", shown, line);
    } else if (c->nosc_said++ == CONTROLS_OSC_SAID) {
        diag_report(DIAG_WARNING, NULL, 0, 0, "OSC: more addresses that change nothing; the rest are dropped without a word");
    }
}

void controls_osc(controls *c, const char *path, const float *v, int n, double now_ms)
{
    c->now_ms = now_ms;
    if (!path)
        return;
    if (n < 1) {
        if (!strncmp(path, "/param/", 7))
            osc_drop(c, path, "%s", "its arguments are not 1 to 3 numbers (f, d, i, h, T or F)");
        return;
    }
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
        if (!p) {
            osc_drop(c, path, slash ? "no parameter %s in a scene of that name" : "no scene has a parameter %s", name);
            return;
        }
        if (!c->host.value || !c->host.set)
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
        _controls_learn_osc(c, path);
        return;
    }
    for (int i = 0; i < c->count; i++)
        if (c->maps[i].source == CONTROLS_SRC_OSC && !strcmp(c->maps[i].osc, path))
            _controls_move(c, i, MOVE_ABS, v[0] < 0 ? 0 : v[0] > 1 ? 1 : v[0], 0);
}
