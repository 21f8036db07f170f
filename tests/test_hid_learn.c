/* test_hid_learn: finding a knob in HID reports. Each case builds reports the way a
 * device lays them out (a byte, a byte pair either way round, a signed axis, a few bits,
 * an encoder's deltas or wrapping position) with other bytes moving on their own, and
 * checks that learn finds that field and that reading it back gives the values put in. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "platform/hid.h"

#define SIZE 12
#define MAXR 256

static uint8_t base[SIZE], noise[SIZE], reps[MAXR][SIZE];
static int nrep;

/* a fresh device: report id 3 in byte 0, a counter in byte 10 that moves by itself,
 * byte 11 jittering in its low bit */
static void device(void)
{
    memset(base, 0, sizeof base);
    memset(noise, 0, sizeof noise);
    base[0] = 3;
    base[9] = 0x55;
    nrep = 0;
    noise[10] = 0xFF;
    noise[11] = 0x01;
}

static uint8_t *next(void)
{
    assert_true(nrep < MAXR);
    uint8_t *r = reps[nrep];
    memcpy(r, nrep ? reps[nrep - 1] : base, SIZE);
    r[10] = (uint8_t)(nrep * 37 + 1); /* the counter */
    r[11] = (uint8_t)(nrep & 1);
    nrep++;
    return r;
}

static hid_field learn_ok(void)
{
    hid_learn_desc d = { base, noise, &reps[0][0], nrep, SIZE };
    hid_field f;
    assert_int_equal(hid_learn(&d, &f), 0);
    return f;
}

static void set16(uint8_t *r, int at, int v, int big_endian)
{
    r[at + (big_endian ? 1 : 0)] = (uint8_t)(v & 255);
    r[at + (big_endian ? 0 : 1)] = (uint8_t)((v >> 8) & 255);
}

static void byte_knob(void **state)
{
    (void)state;
    device();
    base[4] = 20;
    for (int v = 20; v <= 230; v += 7)
        next()[4] = (uint8_t)v;
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 4);
    assert_int_equal(f.bits, 8);
    assert_int_equal(f.mode, HID_ABSOLUTE);
    assert_false(f.is_signed);
    assert_false(f.invert);
    assert_int_equal(f.min, 20);
    assert_int_equal(f.max, 20 + 7 * 30);
    /* reading it: the value written, and 0..1 across the sweep */
    uint8_t r[SIZE] = { 0 };
    r[4] = 125;
    assert_int_equal(hid_field_read(&f, r, SIZE), 125);
    assert_float_equal(hid_field_unit(&f, f.min), 0.0f, 1e-6f);
    assert_float_equal(hid_field_unit(&f, f.max), 1.0f, 1e-6f);
    assert_float_equal(hid_field_unit(&f, 300), 1.0f, 1e-6f);
}

static void swept_down_is_inverted(void **state)
{
    (void)state;
    device();
    base[2] = 240;
    for (int v = 240; v >= 10; v -= 10)
        next()[2] = (uint8_t)v;
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 2);
    assert_true(f.invert);
    assert_float_equal(hid_field_unit(&f, 10), 1.0f, 1e-6f);
    assert_float_equal(hid_field_unit(&f, 240), 0.0f, 1e-6f);
}

static void pair16(int big_endian)
{
    device();
    set16(base, 6, 0, big_endian);
    for (int v = 0; v <= 1000; v += 23)
        set16(next(), 6, v, big_endian);
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 6);
    assert_int_equal(f.bits, 16);
    assert_int_equal(f.big_endian, big_endian);
    assert_int_equal(f.mode, HID_ABSOLUTE);
    assert_int_equal(f.min, 0);
    assert_int_equal(f.max, 989);
    for (int v = 0; v < 65536; v += 4099) {
        uint8_t r[SIZE] = { 0 };
        set16(r, 6, v, big_endian);
        assert_int_equal(hid_field_read(&f, r, SIZE), v);
    }
}

static void pair_little_endian(void **state) { (void)state; pair16(0); }
static void pair_big_endian(void **state) { (void)state; pair16(1); }

static void signed_axis(void **state)
{
    (void)state;
    device();
    base[5] = 0; /* centred */
    for (int v = 0; v >= -100; v -= 9)
        next()[5] = (uint8_t)(int8_t)v;
    for (int v = -100; v <= 110; v += 9)
        next()[5] = (uint8_t)(int8_t)v;
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 5);
    assert_true(f.is_signed);
    assert_int_equal(f.mode, HID_ABSOLUTE);
    assert_int_equal(f.min, -100);
    assert_true(f.max >= 100 && f.max <= 110);
    uint8_t r[SIZE] = { 0 };
    r[5] = 0xF6;
    assert_int_equal(hid_field_read(&f, r, SIZE), -10);
}

static void button_bit(void **state)
{
    (void)state;
    device();
    base[3] = 0x81; /* other buttons held: bits 0 and 7 */
    for (int i = 0; i < 6; i++)
        next()[3] = (uint8_t)(i % 2 ? 0x81 : 0x89);
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 3);
    assert_int_equal(f.bit, 3);
    assert_int_equal(f.bits, 1);
    uint8_t r[SIZE] = { 0 };
    r[3] = 0x08;
    assert_int_equal(hid_field_read(&f, r, SIZE), 1);
    r[3] = 0xF7;
    assert_int_equal(hid_field_read(&f, r, SIZE), 0);
}

static void nibble_field(void **state)
{
    (void)state;
    device();
    base[7] = 0x0F; /* a hat switch in the high nibble (rest 0), a button nibble below it */
    static const int hat[] = { 1, 2, 3, 4, 5, 6, 7, 8, 4, 0 };
    for (size_t i = 0; i < sizeof hat / sizeof hat[0]; i++)
        next()[7] = (uint8_t)(hat[i] << 4 | 0x0F);
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 7);
    assert_int_equal(f.bit, 4);
    assert_int_equal(f.bits, 4);
    uint8_t r[SIZE] = { 0 };
    r[7] = 0x6F;
    assert_int_equal(hid_field_read(&f, r, SIZE), 6);
}

static void delta_encoder(void **state)
{
    (void)state;
    device();
    static const int d[] = { 1, 1, 2, 1, 0, 1, 1, 3, 1, 0, 1 };
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
        next()[8] = (uint8_t)d[i];
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 8);
    assert_int_equal(f.mode, HID_DELTA);
    assert_false(f.invert);
    uint8_t r[SIZE] = { 0 };
    r[8] = 0xFE;
    assert_int_equal(hid_field_step(&f, 0, hid_field_read(&f, r, SIZE)), -2);
    /* turned the other way while learning: that way is up */
    device();
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
        next()[8] = (uint8_t)-d[i];
    f = learn_ok();
    assert_int_equal(f.mode, HID_DELTA);
    assert_true(f.invert);
    r[8] = 0xFF;
    assert_int_equal(hid_field_step(&f, 0, hid_field_read(&f, r, SIZE)), 1);
}

static void wrapping_encoder(void **state)
{
    (void)state;
    device();
    base[1] = 100;
    int v = 100;
    for (int i = 0; i < 120; i++) { /* past 255 and past 127: wraps whichever way it is read */
        v = (v + 3) & 255;
        next()[1] = (uint8_t)v;
    }
    hid_field f = learn_ok();
    assert_int_equal(f.byte, 1);
    assert_int_equal(f.mode, HID_WRAP);
    assert_false(f.invert);
    assert_int_equal(hid_field_step(&f, 250, 4), 10);
    assert_int_equal(hid_field_step(&f, 4, 250), -10);
}

static void nothing_moved(void **state)
{
    (void)state;
    device();
    for (int i = 0; i < 20; i++)
        next(); /* only the counter and the jitter move: noise */
    hid_learn_desc d = { base, noise, &reps[0][0], nrep, SIZE };
    hid_field f;
    assert_int_equal(hid_learn(&d, &f), -1);
    d.count = 0;
    assert_int_equal(hid_learn(&d, &f), -1);
    /* without a noise mask the counter is what moved most */
    d.count = nrep;
    d.noise = NULL;
    assert_int_equal(hid_learn(&d, &f), 0);
    assert_int_equal(f.byte, 10);
}

static void reads_past_the_end(void **state)
{
    (void)state;
    hid_field f = { .byte = 11, .bits = 16, .mode = HID_ABSOLUTE, .min = 0, .max = 1 };
    uint8_t r[SIZE] = { 0 };
    memset(r, 0xFF, sizeof r);
    assert_int_equal(hid_field_read(&f, r, SIZE), 0);
    f.bits = 8;
    f.byte = SIZE;
    assert_int_equal(hid_field_read(&f, r, SIZE), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(byte_knob),          cmocka_unit_test(swept_down_is_inverted),
        cmocka_unit_test(pair_little_endian), cmocka_unit_test(pair_big_endian),
        cmocka_unit_test(signed_axis),        cmocka_unit_test(button_bit),
        cmocka_unit_test(nibble_field),       cmocka_unit_test(delta_encoder),
        cmocka_unit_test(wrapping_encoder),   cmocka_unit_test(nothing_moved),
        cmocka_unit_test(reads_past_the_end),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
