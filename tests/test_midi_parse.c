/* test_midi_parse: the MIDI byte parser. Hand-made streams for each rule (running
 * status, real-time bytes inside messages, sysex, system common, 14-bit pairs, note on
 * at velocity 0), and generated streams of known messages with noise mixed in: the
 * events that come out are the messages that went in. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "platform/midi.h"

#define MAXEV 4096
static midi_event got[MAXEV];
static int ngot;

static void collect(void *user, const midi_event *ev)
{
    (void)user;
    if (ngot < MAXEV)
        got[ngot++] = *ev;
}

static int feed(const uint8_t *b, size_t n)
{
    midi_parser p;
    midi_parser_init(&p);
    ngot = 0;
    return midi_parse(&p, b, n, collect, NULL);
}

static void expect(int i, midi_kind k, int ch, int num, int val)
{
    assert_true(i < ngot);
    assert_int_equal(got[i].kind, k);
    assert_int_equal(got[i].channel, ch);
    assert_int_equal(got[i].number, num);
    assert_int_equal(got[i].value, val);
}

static void notes_and_velocity_zero(void **state)
{
    (void)state;
    const uint8_t b[] = { 0x93, 60, 100, 0x83, 60, 20, 0x93, 61, 0 };
    assert_int_equal(feed(b, sizeof b), 3);
    expect(0, MIDI_NOTE_ON, 3, 60, 100);
    expect(1, MIDI_NOTE_OFF, 3, 60, 20);
    expect(2, MIDI_NOTE_OFF, 3, 61, 0); /* note on at velocity 0 is a note off */
}

static void running_status(void **state)
{
    (void)state;
    const uint8_t b[] = { 0xB2, 7, 10, 7, 11, 8, 12, 0xE0, 0, 64, 0x7F, 0x7F };
    assert_int_equal(feed(b, sizeof b), 5);
    expect(0, MIDI_CC, 2, 7, 10);
    expect(1, MIDI_CC, 2, 7, 11);
    expect(2, MIDI_CC, 2, 8, 12);
    expect(3, MIDI_BEND, 0, 0, 64 << 7);
    expect(4, MIDI_BEND, 0, 0, 16383);
}

static void realtime_anywhere(void **state)
{
    (void)state;
    /* clock, start, active sensing and reset between status and data and between data
     * bytes: none breaks the message or the running status */
    const uint8_t b[] = { 0xF8, 0xB0, 0xF8, 7, 0xFE, 64, 0xFA, 7, 0xFF, 65 };
    assert_int_equal(feed(b, sizeof b), 2);
    expect(0, MIDI_CC, 0, 7, 64);
    expect(1, MIDI_CC, 0, 7, 65);
}

static void sysex_skipped(void **state)
{
    (void)state;
    /* a sysex with a real-time byte inside; it cancels running status, so the bare data
     * bytes after it are dropped until the next status */
    const uint8_t b[] = { 0xB0, 7, 1, 0xF0, 0x7E, 0x7F, 0xF8, 0x06, 0x01, 0xF7, 7, 2, 0xB1, 9, 3 };
    assert_int_equal(feed(b, sizeof b), 2);
    expect(0, MIDI_CC, 0, 7, 1);
    expect(1, MIDI_CC, 1, 9, 3);
    /* a sysex ended by a status byte instead of 0xF7 */
    const uint8_t c[] = { 0xF0, 1, 2, 3, 0x90, 60, 1 };
    assert_int_equal(feed(c, sizeof c), 1);
    expect(0, MIDI_NOTE_ON, 0, 60, 1);
}

static void system_common(void **state)
{
    (void)state;
    /* song position (2 data bytes), MTC quarter frame (1), song select (1), tune request
     * (0): their data are no channel message, and running status ends */
    const uint8_t b[] = { 0xB0, 1, 1, 0xF2, 5, 6, 7, 8, 0xF1, 9, 0xF3, 10, 0xF6, 11, 12, 0x90, 1, 2 };
    assert_int_equal(feed(b, sizeof b), 2);
    expect(0, MIDI_CC, 0, 1, 1);
    expect(1, MIDI_NOTE_ON, 0, 1, 2);
}

static void one_byte_messages(void **state)
{
    (void)state;
    /* program change and channel pressure take one data byte and are not mapped; the
     * bytes after them keep their running status */
    const uint8_t b[] = { 0xC0, 5, 6, 0xD1, 7, 8, 0xB0, 1, 2 };
    assert_int_equal(feed(b, sizeof b), 1);
    expect(0, MIDI_CC, 0, 1, 2);
    const uint8_t c[] = { 0xA0, 60, 1, 0xB0, 3, 4 }; /* poly pressure: two bytes, not mapped */
    assert_int_equal(feed(c, sizeof c), 1);
    expect(0, MIDI_CC, 0, 3, 4);
}

static void cc14_pairs(void **state)
{
    (void)state;
    const uint8_t b[] = { 0xB4, 1, 0x40, 0x21, 0x10, 0x21, 0x11, 0xB4, 1, 0x41 };
    assert_int_equal(feed(b, sizeof b), 6);
    expect(0, MIDI_CC, 4, 1, 0x40);
    expect(1, MIDI_CC, 4, 33, 0x10);
    expect(2, MIDI_CC14, 4, 1, 0x40 * 128 + 0x10);
    expect(3, MIDI_CC, 4, 33, 0x11);              /* a new LSB alone refines the same MSB */
    expect(4, MIDI_CC14, 4, 1, 0x40 * 128 + 0x11);
    expect(5, MIDI_CC, 4, 1, 0x41);               /* a new MSB: the pair waits for its LSB */
    /* an LSB with no MSB seen, or on another channel, is a plain CC */
    const uint8_t c[] = { 0xB0, 0x25, 3, 0xB0, 5, 1, 0xB1, 0x25, 2 };
    assert_int_equal(feed(c, sizeof c), 3);
    expect(0, MIDI_CC, 0, 0x25, 3);
    expect(1, MIDI_CC, 0, 5, 1);
    expect(2, MIDI_CC, 1, 0x25, 2);
    /* CC 64 and above have no pair */
    const uint8_t d[] = { 0xB0, 64, 127, 0xB0, 96, 1 };
    assert_int_equal(feed(d, sizeof d), 2);
}

/* generated messages with real-time bytes and sysex blocks between and inside them */
static void generated_streams(void **state)
{
    (void)state;
    srand(7);
    for (int round = 0; round < 200; round++) {
        static uint8_t b[16384];
        static midi_event want[1024];
        size_t n = 0;
        int nwant = 0, running = 0;
        uint8_t last = 0;
        for (int m = 0; m < 300; m++) {
            int kind = rand() % 4, ch = rand() % 16, a = rand() % 128, v = rand() % 128;
            uint8_t status;
            midi_event e = { MIDI_NONE, ch, a, v };
            switch (kind) {
            case 0: status = (uint8_t)(0x90 | ch); v = v ? v : 1; e = (midi_event){ MIDI_NOTE_ON, ch, a, v }; break;
            case 1: status = (uint8_t)(0x80 | ch); e.kind = MIDI_NOTE_OFF; break;
            case 2: /* CC 64..127: no 14-bit pairs in this stream */
                a = 64 + a % 64;
                status = (uint8_t)(0xB0 | ch);
                e = (midi_event){ MIDI_CC, ch, a, v };
                break;
            default:
                status = (uint8_t)(0xE0 | ch);
                e = (midi_event){ MIDI_BEND, ch, 0, v << 7 | a };
                break;
            }
            if (rand() % 5 == 0) { /* a sysex block: running status is gone after it */
                b[n++] = 0xF0;
                for (int k = rand() % 20; k > 0; k--)
                    b[n++] = (uint8_t)(rand() % 5 == 0 ? 0xF8 : rand() % 128);
                b[n++] = 0xF7;
                running = 0;
            }
            if (!running || status != last || rand() % 3 == 0)
                b[n++] = status;
            if (rand() % 4 == 0)
                b[n++] = (uint8_t)(0xF8 + rand() % 8);
            b[n++] = (uint8_t)a;
            if (rand() % 4 == 0)
                b[n++] = (uint8_t)(0xF8 + rand() % 8);
            b[n++] = (uint8_t)v;
            last = status;
            running = 1;
            want[nwant++] = e;
        }
        assert_true(n <= sizeof b);
        assert_int_equal(feed(b, n), nwant);
        for (int i = 0; i < nwant; i++)
            expect(i, want[i].kind, want[i].channel, want[i].number, want[i].value);
    }
}

/* garbage in: every event that comes out is in range, and byte-by-byte feeding agrees
 * with feeding the whole buffer */
static void garbage_in_range(void **state)
{
    (void)state;
    srand(11);
    static uint8_t b[65536];
    for (size_t i = 0; i < sizeof b; i++)
        b[i] = (uint8_t)rand();
    int n = feed(b, sizeof b);
    assert_true(n > 0);
    for (int i = 0; i < ngot; i++) {
        assert_true(got[i].kind > MIDI_NONE && got[i].kind < MIDI_KIND_COUNT);
        assert_in_range(got[i].channel, 0, 15);
        assert_in_range(got[i].number, 0, 127);
        assert_in_range(got[i].value, 0, got[i].kind == MIDI_CC14 || got[i].kind == MIDI_BEND ? 16383 : 127);
    }
    midi_parser p;
    midi_parser_init(&p);
    int count = 0;
    midi_event ev[2];
    for (size_t i = 0; i < sizeof b && count < MAXEV; i++) {
        int k = midi_parse_byte(&p, b[i], ev);
        for (int j = 0; j < k && count < MAXEV; j++, count++)
            assert_memory_equal(&ev[j], &got[count], sizeof ev[j]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(notes_and_velocity_zero), cmocka_unit_test(running_status),
        cmocka_unit_test(realtime_anywhere),       cmocka_unit_test(sysex_skipped),
        cmocka_unit_test(system_common),           cmocka_unit_test(one_byte_messages),
        cmocka_unit_test(cc14_pairs),              cmocka_unit_test(generated_streams),
        cmocka_unit_test(garbage_in_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
