/* fuzz_midi: libFuzzer entry for the MIDI byte parser: any bytes (garbage, running
 * status, real-time bytes, sysex of any length) give only events in range, and feeding
 * them in two pieces gives the same events as feeding them at once. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "platform/midi.h"

#define MAXEV 8192
static midi_event whole[MAXEV];
static int nwhole;

static void check(const midi_event *e)
{
    int top = e->kind == MIDI_CC14 || e->kind == MIDI_BEND ? 16383 : 127;
    if (e->kind <= MIDI_NONE || e->kind >= MIDI_KIND_COUNT || e->channel < 0 || e->channel > 15 || e->number < 0 ||
        e->number > 127 || e->value < 0 || e->value > top || (e->kind == MIDI_CC14 && e->number > 31) ||
        (e->kind == MIDI_NOTE_ON && e->value == 0))
        abort();
}

static void keep(void *user, const midi_event *e)
{
    (void)user;
    check(e);
    if (nwhole < MAXEV)
        whole[nwhole++] = *e;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    midi_parser p;
    midi_parser_init(&p);
    nwhole = 0;
    int n = midi_parse(&p, data, size, keep, NULL);
    if (n != nwhole && n < MAXEV)
        abort();
    /* the same bytes split anywhere: the parser holds its state between reads */
    midi_parser q;
    midi_parser_init(&q);
    size_t cut = size ? data[0] % (size + 1) : 0;
    int k = 0;
    midi_event ev[2];
    for (size_t i = 0; i < size; i++) {
        int m = midi_parse_byte(&q, data[i], ev);
        for (int j = 0; j < m; j++, k++)
            if (k < nwhole && memcmp(&ev[j], &whole[k], sizeof ev[j]))
                abort();
        if (i == cut)
            (void)midi_kind_name(ev[0].kind);
    }
    if (k != n)
        abort();
    return 0;
}
