/* test_controls: the controller table against a host made of two scenes' parameters.
 * Pickup (a knob away from the value does nothing until it passes through it, and
 * lets go when something else moves the value), relative steps by the parameter's
 * step, HID fields, notes, OSC, learn from MIDI and from HID reports, controls.ini
 * round trips and file:line errors, and the real backends failing cleanly here. */
#define _DEFAULT_SOURCE
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>
#include "controls/controls.h"
#include "diag.h"
#include "platform/osc.h"
#include "text/params_ini.h"

/* ---- the host: two scenes of parameters ---- */

static const char intro_ini[] =
    "[params]\n"
    "amount = 0.5 range 0 1\n"
    "count = int 3 range 0 10\n"
    "speed = 2 range 0 4 step 0.25\n"
    "on = bool 0\n"
    "tint = color 0.2 0.4 0.6\n";
static const char outro_ini[] =
    "[params]\n"
    "amount = 0.1 range 0 1\n"
    "fade = 1 range 0 2\n";

static param_set scenes[2];
static const char *const scene_names[2] = { "intro", "outro" };
static int under;      /* the scene "under the playhead" */
static int sets, last_control;

static const param *lookup(void *user, const char *scene, const char *name, int *si, int *pi)
{
    (void)user;
    for (int pass = 0; pass < 2; pass++)
        for (int s = 0; s < 2; s++) {
            if (scene ? strcmp(scene, scene_names[s]) : (pass == 0) != (s == under))
                continue;
            int p = params_find(&scenes[s], name);
            if (p >= 0) {
                *si = s;
                *pi = p;
                return &scenes[s].items[p];
            }
        }
    return NULL;
}

static void value(void *user, int si, int pi, float v[3])
{
    (void)user;
    param_eval(&scenes[si].items[pi], 0, v);
}

static void set(void *user, int si, int pi, const float v[3], int control)
{
    (void)user;
    param_set_value(&scenes[si].items[pi], v);
    sets++;
    last_control = control;
}

static const controls_host host = { NULL, lookup, value, set };

static float get(int s, const char *name)
{
    return param_evalf(&scenes[s].items[params_find(&scenes[s], name)], 0);
}

static void put(int s, const char *name, float x)
{
    float v[3] = { x, x, x };
    param_set_value(&scenes[s].items[params_find(&scenes[s], name)], v);
}

/* ---- diag messages ---- */
static char msgs[64][512];
static int nmsg, nall; /* kept, and said in all */
static void sink(void *user, diag_level level, const char *line)
{
    (void)user;
    (void)level;
    nall++;
    if (nmsg < 64)
        snprintf(msgs[nmsg++], sizeof msgs[0], "%s", line);
}
static int has_msg(const char *text)
{
    for (int i = 0; i < nmsg; i++)
        if (strstr(msgs[i], text))
            return 1;
    return 0;
}

static int setup(void **state)
{
    (void)state;
    diag_set_sink(sink, NULL);
    nmsg = 0;
    for (int s = 0; s < 2; s++) {
        const char *t = s ? outro_ini : intro_ini;
        assert_int_equal(params_parse_ini(&scenes[s], scene_names[s], t, strlen(t)), 0);
    }
    under = 0;
    sets = 0;
    controls_map dummy;
    (void)dummy;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    params_free(&scenes[0]);
    params_free(&scenes[1]);
    diag_set_sink(NULL, NULL);
    return 0;
}

static controls *with(const char *ini)
{
    controls *c = controls_new(&host);
    assert_non_null(c);
    assert_int_equal(controls_parse(c, "scenes/controls.ini", ini, strlen(ini)), 0);
    return c;
}

static void cc(controls *c, int ch, int n, int v)
{
    midi_event e = { MIDI_CC, ch, n, v };
    controls_midi(c, &e, 0);
}

/* ---- pickup ---- */

static void pickup(void **state)
{
    (void)state;
    controls *c = with("[map]\nintro.amount = midi cc 7 ch 1\n");
    cc(c, 0, 7, 127);                     /* far above 0.5: nothing */
    cc(c, 0, 7, 100);                     /* still above: nothing */
    assert_int_equal(sets, 0);
    assert_float_equal(get(0, "amount"), 0.5f, 1e-6f);
    cc(c, 1, 7, 10);                      /* another channel: not this knob */
    assert_int_equal(sets, 0);
    cc(c, 0, 7, 40);                      /* passed through 0.5: picked up, follows */
    assert_float_equal(get(0, "amount"), 40 / 127.0f, 1e-6f);
    cc(c, 0, 7, 90);
    assert_float_equal(get(0, "amount"), 90 / 127.0f, 1e-6f);
    /* the value moves elsewhere (a slider, undo): the knob lets go until it passes it again */
    put(0, "amount", 0.1f);
    cc(c, 0, 7, 91);
    assert_float_equal(get(0, "amount"), 0.1f, 1e-6f);
    cc(c, 0, 7, 30);                      /* 0.236: still above 0.1 */
    assert_float_equal(get(0, "amount"), 0.1f, 1e-6f);
    cc(c, 0, 7, 5);                       /* crossed 0.1 on the way down */
    assert_float_equal(get(0, "amount"), 5 / 127.0f, 1e-6f);
    /* a knob that starts right at the value takes it at once */
    controls_free(c);
    c = with("[map]\noutro.fade = midi cc 8 range 0 2\n");
    cc(c, 0, 8, 64);                      /* 1.008: within 2% of 1 */
    assert_float_equal(get(1, "fade"), 64 / 127.0f * 2, 1e-5f);
    controls_free(c);
    /* nopickup: a jump */
    c = with("[map]\nintro.amount = midi cc 9 nopickup\n");
    put(0, "amount", 0.5f);
    cc(c, 3, 9, 127);
    assert_float_equal(get(0, "amount"), 1.0f, 1e-6f);
    controls_free(c);
}

static void ranges_and_ints(void **state)
{
    (void)state;
    /* an inverted range, an int rounded, a colour component */
    controls *c = with("[map]\nintro.amount = midi cc 1 range 1 0 nopickup\n"
                       "intro.count = midi cc 2 nopickup\nintro.tint.g = midi cc 3 nopickup\n");
    cc(c, 0, 1, 127);
    assert_float_equal(get(0, "amount"), 0.0f, 1e-6f);
    cc(c, 0, 1, 0);
    assert_float_equal(get(0, "amount"), 1.0f, 1e-6f);
    cc(c, 0, 2, 70);                      /* 70/127 of 0..10 = 5.51: 6 */
    assert_float_equal(get(0, "count"), 6.0f, 1e-6f);
    cc(c, 0, 3, 127);
    const param *t = &scenes[0].items[params_find(&scenes[0], "tint")];
    assert_float_equal(t->value[0], 0.2f, 1e-6f);
    assert_float_equal(t->value[1], 1.0f, 1e-6f);
    assert_float_equal(t->value[2], 0.6f, 1e-6f);
    controls_free(c);
}

/* ---- relative ---- */

static void relative(void **state)
{
    (void)state;
    controls *c = with("[map]\nintro.speed = midi cc 10 rel\nintro.count = midi cc 11 rel64\n"
                       "outro.fade = midi cc 12 rel step 0.5\n");
    float s0 = get(0, "speed"); /* 2, step 0.25 */
    cc(c, 0, 10, 1);
    assert_float_equal(get(0, "speed"), s0 + 0.25f, 1e-6f);
    cc(c, 0, 10, 3);
    assert_float_equal(get(0, "speed"), s0 + 4 * 0.25f, 1e-6f);
    cc(c, 0, 10, 127);                    /* -1 */
    assert_float_equal(get(0, "speed"), s0 + 3 * 0.25f, 1e-6f);
    for (int i = 0; i < 20; i++)
        cc(c, 0, 10, 1);                  /* clamped to the range */
    assert_float_equal(get(0, "speed"), 4.0f, 1e-6f);
    cc(c, 0, 11, 66);                     /* int: +2 steps of 1 */
    assert_float_equal(get(0, "count"), 5.0f, 1e-6f);
    cc(c, 0, 11, 63);
    assert_float_equal(get(0, "count"), 4.0f, 1e-6f);
    cc(c, 0, 12, 126);                    /* -2 steps of the mapping's 0.5 */
    assert_float_equal(get(1, "fade"), 0.0f, 1e-6f);
    controls_free(c);
}

/* ---- HID, notes, bend, OSC ---- */

static void hid_fields(void **state)
{
    (void)state;
    controls *c = with("[map]\nintro.amount = hid \"Pad X\" byte 2 abs 0 200 nopickup\n"
                       "intro.speed = hid \"Pad X\" byte 3 delta\n"
                       "intro.count = hid \"Pad X\" byte 4 wrap\n"
                       "intro.on = hid \"Pad X\" byte 5 bit 1 bits 1 abs 0 1 toggle\n");
    uint8_t r[8] = { 0 };
    r[2] = 50;
    controls_hid(c, "Pad X", r, 8, 0);
    assert_float_equal(get(0, "amount"), 0.25f, 1e-6f);
    controls_hid(c, "Pad Y", (uint8_t[8]){ 0, 0, 200 }, 8, 0); /* another device */
    assert_float_equal(get(0, "amount"), 0.25f, 1e-6f);
    float s0 = get(0, "speed");
    r[3] = 0xFE;                          /* -2 */
    controls_hid(c, "Pad X", r, 8, 0);
    assert_float_equal(get(0, "speed"), s0 - 0.5f, 1e-6f);
    r[3] = 0;
    r[4] = 254;
    controls_hid(c, "Pad X", r, 8, 0);    /* 0 (in the reports before) -> 254: -2 */
    assert_float_equal(get(0, "count"), 1.0f, 1e-6f);
    r[4] = 1;                             /* 254 -> 1: +3 */
    controls_hid(c, "Pad X", r, 8, 0);
    assert_float_equal(get(0, "count"), 4.0f, 1e-6f);
    controls_hid(c, "Pad X", r, 8, 0);    /* the same reading again: no step */
    assert_float_equal(get(0, "count"), 4.0f, 1e-6f);
    r[5] = 0x02;                          /* the button: press toggles, release does not */
    controls_hid(c, "Pad X", r, 8, 0);
    assert_float_equal(get(0, "on"), 1.0f, 1e-6f);
    r[5] = 0;
    controls_hid(c, "Pad X", r, 8, 0);
    assert_float_equal(get(0, "on"), 1.0f, 1e-6f);
    r[5] = 0x02;
    controls_hid(c, "Pad X", r, 8, 0);
    assert_float_equal(get(0, "on"), 0.0f, 1e-6f);
    controls_free(c);
}

static void notes_bend_osc(void **state)
{
    (void)state;
    controls *c = with("[map]\nintro.on = midi note 36 ch 10 toggle\noutro.fade = midi note 37\n"
                       "intro.amount = midi bend nopickup\noutro.amount = osc /1/fader1 nopickup\n");
    midi_event on = { MIDI_NOTE_ON, 9, 36, 100 }, off = { MIDI_NOTE_OFF, 9, 36, 0 };
    controls_midi(c, &on, 0);
    controls_midi(c, &off, 0);
    assert_float_equal(get(0, "on"), 1.0f, 1e-6f);
    controls_midi(c, &on, 0);
    assert_float_equal(get(0, "on"), 0.0f, 1e-6f);
    midi_event pad = { MIDI_NOTE_ON, 0, 37, 90 }, up = { MIDI_NOTE_OFF, 0, 37, 0 };
    controls_midi(c, &pad, 0);            /* a pad held: the top of the range */
    assert_float_equal(get(1, "fade"), 2.0f, 1e-6f);
    controls_midi(c, &up, 0);
    assert_float_equal(get(1, "fade"), 0.0f, 1e-6f);
    midi_event bend = { MIDI_BEND, 0, 0, 16383 };
    controls_midi(c, &bend, 0);
    assert_float_equal(get(0, "amount"), 1.0f, 1e-6f);
    float half = 0.5f;
    controls_osc(c, "/1/fader1", &half, 1, 0);
    assert_float_equal(get(1, "amount"), 0.5f, 1e-6f);
    /* /param/NAME: the scene under the playhead first; /param/SCENE/NAME */
    float v = 0.75f, rgb[3] = { 1, 0, 0.5f };
    under = 1;
    controls_osc(c, "/param/amount", &v, 1, 0);
    assert_float_equal(get(1, "amount"), 0.75f, 1e-6f);
    controls_osc(c, "/param/intro/amount", &v, 1, 0);
    assert_float_equal(get(0, "amount"), 0.75f, 1e-6f);
    controls_osc(c, "/param/speed", &v, 1, 0); /* only intro has it */
    assert_float_equal(get(0, "speed"), 0.75f, 1e-6f);
    controls_osc(c, "/param/tint", rgb, 3, 0);
    const param *t = &scenes[0].items[params_find(&scenes[0], "tint")];
    assert_float_equal(t->value[0], 1.0f, 1e-6f);
    assert_float_equal(t->value[2], 0.5f, 1e-6f);
    int before = sets;
    nmsg = 0;
    controls_osc(c, "/param/nothing", &v, 1, 0);
    controls_osc(c, "/param/nope/amount", &v, 1, 0);
    assert_int_equal(sets, before);
    /* said once per address, naming it */
    assert_true(has_msg("OSC /param/nothing: no scene has a parameter nothing"));
    assert_true(has_msg("OSC /param/nope/amount: no parameter amount in a scene of that name"));
    controls_osc(c, "/param/nothing", &v, 1, 0);
    assert_int_equal(nmsg, 2);
    controls_osc(c, "/param/speed", NULL, 0, 0); /* arguments that are not numbers */
    assert_true(has_msg("OSC /param/speed: its arguments are not 1 to 3 numbers"));
    /* a flood of new addresses: a line each up to 64 addresses, then one that says the rest go unsaid */
    nall = 0;
    for (int i = 0; i < 200; i++) {
        char a[32];
        snprintf(a, sizeof a, "/param/x%d", i);
        controls_osc(c, a, &v, 1, 0);
    }
    assert_int_equal(nall, 64 - 3 + 1); /* three addresses were said before */
    assert_true(sets == before);
    controls_free(c);
}

/* OSC packets as a sender builds them: big-endian, padded to 4 bytes, and a bundle */
static char osc_path[128];
static float osc_v[3];
static int osc_n, osc_calls;
static void on_osc(void *user, const char *path, const float *v, int n)
{
    (void)user;
    snprintf(osc_path, sizeof osc_path, "%s", path);
    memcpy(osc_v, v, sizeof(float) * (size_t)n);
    osc_n = n;
    osc_calls++;
}

static size_t osc_msg(uint8_t *out, const char *path, const char *types, const uint32_t *words, int nw)
{
    size_t n = 0;
    size_t pl = strlen(path) + 1, tl = strlen(types) + 1;
    memset(out, 0, 256);
    memcpy(out, path, pl - 1);
    n = (pl + 3) / 4 * 4;
    memcpy(out + n, types, tl - 1);
    n += (tl + 3) / 4 * 4;
    for (int i = 0; i < nw; i++, n += 4) {
        out[n] = (uint8_t)(words[i] >> 24);
        out[n + 1] = (uint8_t)(words[i] >> 16);
        out[n + 2] = (uint8_t)(words[i] >> 8);
        out[n + 3] = (uint8_t)words[i];
    }
    return n;
}

static void osc_packets(void **state)
{
    (void)state;
    uint32_t buf[128];
    uint8_t *b = (uint8_t *)buf;
    float f = 0.625f;
    uint32_t fw;
    memcpy(&fw, &f, 4);
    size_t n = osc_msg(b, "/param/speed", ",f", &fw, 1);
    osc_calls = 0;
    assert_int_equal(osc_parse_packet(b, n, on_osc, NULL), 1);
    assert_string_equal(osc_path, "/param/speed");
    assert_int_equal(osc_n, 1);
    assert_float_equal(osc_v[0], 0.625f, 0);
    uint32_t iw = 7;
    n = osc_msg(b, "/param/intro/count", ",i", &iw, 1);
    assert_int_equal(osc_parse_packet(b, n, on_osc, NULL), 1);
    assert_float_equal(osc_v[0], 7.0f, 0);
    /* a string argument, and a truncated packet: skipped */
    n = osc_msg(b, "/param/speed", ",s", (uint32_t[]){ 0x61626300 }, 1);
    assert_int_equal(osc_parse_packet(b, n, on_osc, NULL), 0);
    n = osc_msg(b, "/param/speed", ",f", &fw, 1);
    assert_int_equal(osc_parse_packet(b, n - 4, on_osc, NULL), 0);
    /* a bundle of two messages */
    uint8_t m1[256], m2[256];
    size_t n1 = osc_msg(m1, "/a", ",f", &fw, 1), n2 = osc_msg(m2, "/b", ",ff", (uint32_t[]){ fw, fw }, 2);
    size_t bn = 0;
    memcpy(b, "#bundle\0\0\0\0\0\0\0\0\1", 16);
    bn = 16;
    b[bn] = 0, b[bn + 1] = 0, b[bn + 2] = 0, b[bn + 3] = (uint8_t)n1;
    memcpy(b + bn + 4, m1, n1);
    bn += 4 + n1;
    b[bn] = 0, b[bn + 1] = 0, b[bn + 2] = 0, b[bn + 3] = (uint8_t)n2;
    memcpy(b + bn + 4, m2, n2);
    bn += 4 + n2;
    osc_calls = 0;
    assert_int_equal(osc_parse_packet(b, bn, on_osc, NULL), 2);
    assert_string_equal(osc_path, "/b");
    assert_int_equal(osc_n, 2);
    /* a bundle whose element claims more than there is */
    b[19] = 200;
    assert_int_equal(osc_parse_packet(b, bn, on_osc, NULL), 0);
}

/* ---- learn ---- */

static void learn_midi(void **state)
{
    (void)state;
    controls *c = with("[map]\nintro.speed = midi cc 7\n");
    int idx = -1;
    char buf[64];
    controls_learn(c, "intro", "amount", 0);
    assert_string_equal(controls_learning(c, buf, sizeof buf), "intro.amount");
    for (int v = 60; v < 64; v++)
        cc(c, 4, 7, v);                    /* a knob already mapped to speed: moved over */
    assert_true(controls_learned(c, &idx));
    assert_string_equal(controls_learning(c, buf, sizeof buf), "");
    const controls_map *m = controls_get(c, idx);
    assert_int_equal(controls_count(c), 1);
    assert_int_equal(m->kind, MIDI_CC);
    assert_int_equal(m->channel, 4);
    assert_int_equal(m->number, 7);
    assert_int_equal(m->mode, CONTROLS_MODE_NONE);
    assert_string_equal(m->param, "amount");
    assert_string_equal(controls_label(c, "intro", "amount", buf, sizeof buf), "cc7");
    /* an encoder: the same small step again and again */
    controls_learn(c, "intro", "speed", 0);
    for (int i = 0; i < 4; i++)
        cc(c, 0, 21, 1);
    assert_true(controls_learned(c, &idx));
    assert_int_equal(controls_get(c, idx)->mode, CONTROLS_REL);
    /* a 14-bit pair */
    controls_learn(c, "outro", "fade", 0);
    const uint8_t pair[] = { 0xB0, 5, 10, 0xB0, 37, 3 };
    midi_parser p;
    midi_parser_init(&p);
    midi_event ev[2];
    for (size_t i = 0; i < sizeof pair; i++)
        for (int k = midi_parse_byte(&p, pair[i], ev), j = 0; j < k; j++)
            controls_midi(c, &ev[j], 0);
    assert_true(controls_learned(c, &idx));
    assert_int_equal(controls_get(c, idx)->kind, MIDI_CC14);
    assert_int_equal(controls_get(c, idx)->number, 5);
    /* a note onto a bool toggles */
    controls_learn(c, "intro", "on", 0);
    midi_event note = { MIDI_NOTE_ON, 2, 40, 99 };
    controls_midi(c, &note, 0);
    assert_true(controls_learned(c, &idx));
    assert_int_equal(controls_get(c, idx)->mode, CONTROLS_TOGGLE);
    /* a single CC binds once it has been quiet a while */
    controls_learn(c, "outro", "amount", 1000);
    midi_event lone = { MIDI_CC, 0, 50, 3 };
    controls_midi(c, &lone, 1050);
    assert_int_equal(controls_poll(c, 1100), 0);
    assert_false(controls_learned(c, NULL));
    controls_poll(c, 1500);
    assert_true(controls_learned(c, &idx));
    assert_int_equal(controls_get(c, idx)->number, 50);
    assert_int_equal(controls_count(c), 5);
    controls_free(c);
}

static void learn_hid(void **state)
{
    (void)state;
    controls *c = controls_new(&host);
    uint8_t r[6] = { 1, 0, 0, 9, 0, 0 };
    controls_hid(c, "Box", r, 6, 0);       /* the device's last report before learn */
    controls_learn(c, "intro", "amount", 1000);
    for (int i = 0; i < 5; i++) {          /* held still: byte 5 counts on its own */
        r[5] = (uint8_t)i;
        controls_hid(c, "Box", r, 6, 1000 + i * 40);
    }
    double t = 1400;
    for (int v = 0; v <= 180; v += 12) {   /* the knob at byte 2, sweeping up */
        r[2] = (uint8_t)v;
        r[5] = (uint8_t)(v / 12 % 4);
        controls_hid(c, "Box", r, 6, t);
        t += 20;
    }
    controls_poll(c, t + 100);
    assert_false(controls_learned(c, NULL)); /* not quiet long enough yet */
    controls_poll(c, t + 600);
    int idx;
    assert_true(controls_learned(c, &idx));
    const controls_map *m = controls_get(c, idx);
    assert_int_equal(m->source, CONTROLS_SRC_HID);
    assert_string_equal(m->device, "Box");
    assert_int_equal(m->field.byte, 2);
    assert_int_equal(m->field.mode, HID_ABSOLUTE);
    assert_int_equal(m->field.min, 0);
    assert_int_equal(m->field.max, 180);
    /* the learned knob: picked up on its way through 0.5, then follows */
    r[2] = 0;
    controls_hid(c, "Box", r, 6, t + 700);
    r[2] = 135;
    controls_hid(c, "Box", r, 6, t + 720);
    assert_float_equal(get(0, "amount"), 0.75f, 1e-6f);
    controls_free(c);
}

/* ---- controls.ini ---- */

static const char full_ini[] =
    "; mappings\n"
    "[devices]\n"
    "hid = \"Korg nanoKONTROL2\"\n"
    "[map]\n"
    "intro.amount = midi cc 7 ch 1 range 0.2 0.8\n"
    "intro.speed = midi cc 16 rel step 0.5\n"
    "intro.count = midi cc 17 rel64 nopickup\n"
    "outro.fade = midi cc14 1 ch 16\n"
    "intro.on = midi note 36 ch 10 toggle\n"
    "outro.amount = midi bend range 1 0\n"
    "intro.tint.b = hid \"Korg nanoKONTROL2\" byte 3 abs 0 127\n"
    "intro.tint.r = hid pad byte 4 bits 16 be signed abs -512 511 invert\n"
    "intro.speed = hid pad byte 6 bit 2 bits 4 delta\n"
    "intro.count = hid pad byte 7 wrap invert\n"
    "outro.fade = osc /1/fader1\n";

static void assert_same_maps(const controls *a, const controls *b)
{
    assert_int_equal(controls_count(a), controls_count(b));
    for (int i = 0; i < controls_count(a); i++) {
        const controls_map *x = controls_get(a, i), *y = controls_get(b, i);
        assert_int_equal(x->source, y->source);
        assert_int_equal(x->kind, y->kind);
        assert_int_equal(x->channel, y->channel);
        assert_int_equal(x->number, y->number);
        assert_string_equal(x->device, y->device);
        assert_memory_equal(&x->field, &y->field, sizeof x->field);
        assert_string_equal(x->osc, y->osc);
        assert_string_equal(x->scene, y->scene);
        assert_string_equal(x->param, y->param);
        assert_int_equal(x->component, y->component);
        assert_int_equal(x->has_range, y->has_range);
        assert_float_equal(x->lo, y->lo, 0);
        assert_float_equal(x->hi, y->hi, 0);
        assert_int_equal(x->mode, y->mode);
        assert_int_equal(x->no_pickup, y->no_pickup);
        assert_float_equal(x->step, y->step, 0);
    }
}

static void file_round_trip(void **state)
{
    (void)state;
    controls *a = with(full_ini);
    assert_int_equal(controls_count(a), 11);
    const controls_map *m = controls_get(a, 7);
    assert_int_equal(m->component, 0);
    assert_int_equal(m->field.bits, 16);
    assert_true(m->field.big_endian && m->field.is_signed && m->field.invert);
    assert_int_equal(m->field.min, -512);
    assert_int_equal(controls_get(a, 3)->channel, 15);
    assert_int_equal(controls_get(a, 6)->component, 2);
    size_t len;
    char *text = controls_format(a, &len);
    assert_non_null(text);
    controls *b = with(text);
    assert_same_maps(a, b);
    size_t len2;
    char *again = controls_format(b, &len2);
    assert_int_equal(len, len2);
    assert_memory_equal(text, again, len);
    assert_non_null(strstr(text, "hid = \"Korg nanoKONTROL2\""));
    /* through a file on disk, written atomically */
    char dir[] = "/tmp/hl_controls_XXXXXX", path[64];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/controls.ini", dir);
    assert_int_equal(controls_save(a, path), 0);
    controls *d = controls_new(&host);
    assert_int_equal(controls_load(d, path), 0);
    assert_same_maps(a, d);
    FILE *f = fopen(path, "w");            /* a half-written save: nothing changes */
    assert_non_null(f);
    fputs("\n  \n", f);
    fclose(f);
    assert_int_equal(controls_load(d, path), 0);
    assert_same_maps(a, d);
    unlink(path);
    assert_int_equal(controls_load(d, path), 0); /* a missing file: no mappings */
    assert_int_equal(controls_count(d), 0);
    rmdir(dir);
    free(text);
    free(again);
    controls_free(a);
    controls_free(b);
    controls_free(d);
}

static void bad_lines(void **state)
{
    (void)state;
    static const char ini[] =
        "[map]\n"
        "intro.amount = midi cc 7\n"              /* 2: good */
        "intro = midi cc 8\n"                     /* 3: no parameter part */
        "intro.speed = midi cc 200\n"             /* 4: number out of range */
        "intro.speed = midi knob 3\n"             /* 5: unknown control */
        "intro.speed = serial 3\n"                /* 6: unknown source */
        "intro.count = hid pad abs 0 1\n"         /* 7: no byte */
        "intro.count = hid \"pad byte 3 abs 0 1\n" /* 8: unclosed quote */
        "intro.count = midi cc 9 ch 17\n"         /* 9: bad channel */
        "intro.count = midi cc 9 range 1 1\n"     /* 10: empty range */
        "intro.count = midi cc 9 wobble\n"        /* 11: unknown word */
        "intro.tint.w = midi cc 9\n"              /* 12: bad component */
        "outro.fade = midi cc14 40\n"             /* 13: cc14 is 0..31 */
        "intro.missing = midi cc 10\n"            /* 14: warning only: no such parameter */
        "[wires]\n"                               /* 15: unknown section */
        "outro.fade = midi cc 11\n"               /* 16: skipped with its section */
        "[map]\n"
        "outro.fade = osc /2/x\n";                /* 18: good */
    controls *c = controls_new(&host);
    nmsg = 0;
    int errors = controls_parse(c, "scenes/controls.ini", ini, strlen(ini));
    assert_int_equal(errors, 12);
    static const int bad[] = { 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 15 };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char want[64];
        snprintf(want, sizeof want, "scenes/controls.ini:%d:", bad[i]);
        if (!has_msg(want))
            fail_msg("no message for line %d", bad[i]);
    }
    assert_true(has_msg("scenes/controls.ini:14: warning:"));
    assert_false(has_msg("scenes/controls.ini:2:"));
    assert_int_equal(controls_count(c), 3); /* lines 2, 14 and 18 */
    assert_string_equal(controls_get(c, 2)->osc, "/2/x");
    controls_free(c);
}

/* ---- the byte-stream twins and the real backends ---- */

static int midi_events;
static void count_midi(void *user, const midi_event *ev)
{
    (void)user;
    (void)ev;
    midi_events++;
}
static int hid_reports, hid_first;
static void count_hid(void *user, const char *device, const uint8_t *r, int size)
{
    (void)user;
    assert_string_equal(device, "knobs");
    assert_int_equal(size, 4);
    if (!hid_reports)
        hid_first = r[0] | r[3] << 8;
    hid_reports++;
}

static void raw_streams(void **state)
{
    (void)state;
    char dir[] = "/tmp/hl_raw_XXXXXX", mp[64], hp[64], spec[80];
    assert_non_null(mkdtemp(dir));
    snprintf(mp, sizeof mp, "%s/midi", dir);
    snprintf(hp, sizeof hp, "%s/knobs", dir);
    midi_raw *m = midi_raw_open(mp);       /* not there yet: retried */
    assert_non_null(m);
    assert_false(midi_raw_is_open(m));
    assert_int_equal(mkfifo(mp, 0600), 0);
    assert_int_equal(midi_raw_poll(m, 1000, count_midi, NULL), 0);
    assert_true(midi_raw_is_open(m));
    int w = open(mp, O_WRONLY | O_NONBLOCK);
    assert_true(w >= 0);
    assert_int_equal(write(w, "\xb0\x07\x01\x02\xf8\x03", 6), 6); /* two CCs (running status) and a clock */
    close(w);                              /* the writer leaves: no EOF, the next writer is read too */
    midi_events = 0;
    midi_raw_poll(m, 1001, count_midi, NULL);
    assert_int_equal(midi_events, 2);
    w = open(mp, O_WRONLY | O_NONBLOCK);
    assert_int_equal(write(w, "\x90\x3c\x40", 3), 3);
    close(w);
    midi_raw_poll(m, 1002, count_midi, NULL);
    assert_int_equal(midi_events, 3);
    midi_raw_close(m);

    assert_null(hid_raw_open(hp));         /* no size */
    snprintf(spec, sizeof spec, "%s:0", hp);
    assert_null(hid_raw_open(spec));
    assert_int_equal(mkfifo(hp, 0600), 0);
    snprintf(spec, sizeof spec, "%s:4", hp);
    hid_raw *h = hid_raw_open(spec);
    assert_non_null(h);
    assert_string_equal(hid_raw_name(h), "knobs");
    w = open(hp, O_WRONLY | O_NONBLOCK);
    assert_int_equal(write(w, "\x11\x00\x00", 3), 3); /* a report split over two writes */
    hid_reports = 0;
    hid_raw_poll(h, 0, count_hid, NULL);
    assert_int_equal(hid_reports, 0);
    assert_int_equal(write(w, "\x22\x05\x06\x07\x08", 5), 5);
    hid_raw_poll(h, 0, count_hid, NULL);
    assert_int_equal(hid_reports, 2);
    assert_int_equal(hid_first, 0x11 | 0x22 << 8);
    close(w);
    hid_raw_close(h);
    unlink(mp);
    unlink(hp);
    rmdir(dir);
}

/* runs fn with stderr going to a file; returns the lines it printed */
static int stderr_lines(void (*fn)(void), char *text, size_t size)
{
    char path[] = "/tmp/hl_stderr_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    fflush(stderr);
    int saved = dup(2);
    dup2(fd, 2);
    fn();
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    lseek(fd, 0, SEEK_SET);
    ssize_t n = read(fd, text, size - 1);
    text[n > 0 ? n : 0] = '\0';
    close(fd);
    unlink(path);
    int lines = 0;
    for (char *p = text; *p; p++)
        lines += *p == '\n';
    return lines;
}

static void *opened;
static void open_alsa(void) { opened = midi_alsa_open(); }
static void open_hidapi(void) { opened = hid_hidapi_open(); }

static void backends_fail_cleanly(void **state)
{
    (void)state;
    char text[2048];
    diag_set_sink(NULL, NULL); /* the backends say it through diag: its default sink, stderr as users see it */
    if (access("/dev/snd/seq", F_OK) == 0) {
        print_message("an ALSA sequencer is here: its failure is not tested\n");
    } else {
        assert_int_equal(stderr_lines(open_alsa, text, sizeof text), 1);
        assert_null(opened);
        assert_non_null(strstr(text, "no ALSA sequencer"));
        assert_int_equal(midi_alsa_poll(NULL, count_midi, NULL), 0);
    }
    if (access("/dev/hidraw0", F_OK) == 0) {
        print_message("a hidraw device is here: hidapi's empty case is not tested\n");
    } else {
        assert_int_equal(stderr_lines(open_hidapi, text, sizeof text), 1);
        assert_non_null(strstr(text, "no HID devices"));
        hid_hidapi *h = opened;
        assert_non_null(h);
        assert_int_equal(hid_hidapi_poll(h, 0, count_hid, NULL), 0);
        assert_int_equal(hid_hidapi_count(h), 0);
        hid_hidapi_close(h);
    }
    /* OSC: a port taken is one line, not a crash */
    osc_server *a = osc_open(NULL, 39457);
    if (a) {
        assert_null(osc_open(NULL, 39457));
        osc_close(a);
    }
    assert_null(osc_open("not-an-address", 9000));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(pickup, setup, teardown),
        cmocka_unit_test_setup_teardown(ranges_and_ints, setup, teardown),
        cmocka_unit_test_setup_teardown(relative, setup, teardown),
        cmocka_unit_test_setup_teardown(hid_fields, setup, teardown),
        cmocka_unit_test_setup_teardown(notes_bend_osc, setup, teardown),
        cmocka_unit_test_setup_teardown(osc_packets, setup, teardown),
        cmocka_unit_test_setup_teardown(learn_midi, setup, teardown),
        cmocka_unit_test_setup_teardown(learn_hid, setup, teardown),
        cmocka_unit_test_setup_teardown(file_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_lines, setup, teardown),
        cmocka_unit_test_setup_teardown(raw_streams, setup, teardown),
        cmocka_unit_test_setup_teardown(backends_fail_cleanly, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
