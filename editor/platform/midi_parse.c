/* midi_parse: MIDI bytes to events, pure and allocation-free. Handles running status,
 * real-time bytes (0xF8-0xFF) interleaved anywhere, sysex skipped however long, system
 * common messages, data bytes without a status (dropped) and 14-bit CC pairs. */
#include <string.h>
#include "midi.h"

void midi_parser_init(midi_parser *p)
{
    memset(p, 0, sizeof *p);
}

const char *midi_kind_name(midi_kind k)
{
    switch (k) {
    case MIDI_CC: return "cc";
    case MIDI_CC14: return "cc14";
    case MIDI_NOTE_ON: case MIDI_NOTE_OFF: return "note";
    case MIDI_BEND: return "bend";
    default: return "";
    }
}

/* data bytes a channel message takes */
static int data_len(uint8_t status)
{
    uint8_t hi = status & 0xF0;
    return hi == 0xC0 || hi == 0xD0 ? 1 : 2;
}

static int message(midi_parser *p, midi_event out[2])
{
    int ch = p->status & 0x0F, a = p->data[0], b = p->data[1];
    switch (p->status & 0xF0) {
    case 0x80:
        out[0] = (midi_event){ MIDI_NOTE_OFF, ch, a, b };
        return 1;
    case 0x90:
        out[0] = (midi_event){ b ? MIDI_NOTE_ON : MIDI_NOTE_OFF, ch, a, b };
        return 1;
    case 0xB0:
        out[0] = (midi_event){ MIDI_CC, ch, a, b };
        if (a < 32) {
            /* a new MSB: its LSB is 0 until the pair's second half arrives */
            p->msb[ch][a] = (uint8_t)b;
            p->has_msb[ch] |= 1u << a;
            return 1;
        }
        if (a < 64 && (p->has_msb[ch] >> (a - 32) & 1u)) {
            out[1] = (midi_event){ MIDI_CC14, ch, a - 32, p->msb[ch][a - 32] << 7 | b };
            return 2;
        }
        return 1;
    case 0xE0:
        out[0] = (midi_event){ MIDI_BEND, ch, 0, b << 7 | a };
        return 1;
    default:   /* poly and channel pressure, program change: not mapped */
        return 0;
    }
}

int midi_parse_byte(midi_parser *p, uint8_t c, midi_event out[2])
{
    if (c >= 0xF8)
        return 0; /* real-time: clock, start, stop, active sensing, reset; anywhere, no effect */
    if (c & 0x80) {
        p->in_sysex = c == 0xF0;
        p->skip = 0;
        p->ndata = 0;
        if (c < 0xF0) {
            p->status = c;
        } else {
            p->status = 0; /* system messages cancel running status */
            p->skip = c == 0xF2 ? 2 : c == 0xF1 || c == 0xF3 ? 1 : 0;
        }
        return 0;
    }
    if (p->in_sysex)
        return 0;
    if (p->skip) {
        p->skip--;
        return 0;
    }
    if (!p->status)
        return 0; /* data without a status: the start of the stream was missed */
    p->data[p->ndata++] = c;
    if (p->ndata < data_len(p->status))
        return 0;
    p->ndata = 0; /* running status: the next data byte starts the same kind of message */
    return message(p, out);
}

int midi_parse(midi_parser *p, const uint8_t *bytes, size_t n, midi_event_fn fn, void *user)
{
    int count = 0;
    midi_event ev[2];
    for (size_t i = 0; i < n; i++) {
        int k = midi_parse_byte(p, bytes[i], ev);
        for (int j = 0; j < k; j++)
            if (fn)
                fn(user, &ev[j]);
        count += k;
    }
    return count;
}
