/* hid_learn: reading a control out of a HID input report, and learning where it is.
 * Given a report at rest, the bits that move on their own (noise) and the reports sent
 * while one knob moved, find the byte (or bits, or byte pair) that changed, how to read
 * it (signed, which byte first), and whether it is a position or an encoder's steps. */
#include <string.h>
#include "platform/hid.h"

const char *hid_mode_name(hid_mode m)
{
    switch (m) {
    case HID_ABSOLUTE: return "abs";
    case HID_DELTA: return "delta";
    case HID_WRAP: return "wrap";
    default: return "";
    }
}

static int raw_read(const uint8_t *r, int size, int byte, int bit, int bits, int big_endian, int is_signed)
{
    int v;
    if (byte < 0)
        return 0;
    if (bits == 16) {
        if (byte + 1 >= size)
            return 0;
        int lo = big_endian ? r[byte + 1] : r[byte], hi = big_endian ? r[byte] : r[byte + 1];
        v = hi << 8 | lo;
    } else {
        if (byte >= size || bits < 1 || bits > 8 || bit < 0 || bit + bits > 8)
            return 0;
        v = r[byte] >> bit & ((1 << bits) - 1);
    }
    if (is_signed && bits > 1 && (v >> (bits - 1) & 1))
        v -= 1 << bits;
    return v;
}

int hid_field_read(const hid_field *f, const uint8_t *report, int size)
{
    return raw_read(report, size, f->byte, f->bit, f->bits, f->big_endian, f->is_signed);
}

int hid_field_step(const hid_field *f, int a, int b)
{
    if (f->mode == HID_DELTA)
        return f->invert ? -b : b;
    int range = 1 << (f->bits == 16 ? 16 : f->bits > 0 && f->bits <= 8 ? f->bits : 8);
    int d = (b - a) % range;
    if (d >= range / 2)
        d -= range;
    if (d < -range / 2)
        d += range;
    return f->invert ? -d : d;
}

float hid_field_unit(const hid_field *f, int raw)
{
    if (f->max <= f->min)
        return 0;
    float u = (float)(raw - f->min) / (float)(f->max - f->min);
    u = u < 0 ? 0 : u > 1 ? 1 : u;
    return f->invert ? 1 - u : u;
}

/* how a candidate field reads over the sweep: values v[0] (the baseline) .. v[n] */
typedef struct sweep {
    long tv;          /* total variation: sum of |steps| */
    int lo, hi, at_lo, at_hi;
    int jumps;        /* steps over half the field's range: a wrap */
} sweep;

static sweep measure(const hid_learn_desc *d, const hid_field *f)
{
    sweep s = { 0 };
    int range = 1 << f->bits, prev = hid_field_read(f, d->baseline, d->size);
    s.lo = s.hi = prev;
    for (int k = 0; k < d->count; k++) {
        int v = hid_field_read(f, d->reports + (long)k * d->size, d->size);
        int step = v > prev ? v - prev : prev - v;
        s.tv += step;
        s.jumps += step > range / 2;
        if (v < s.lo)
            s.lo = v, s.at_lo = k + 1;
        if (v > s.hi)
            s.hi = v, s.at_hi = k + 1;
        prev = v;
    }
    return s;
}

/* total variation over the span: 1 for a clean sweep, large when a byte wraps */
static double roughness(const sweep *s)
{
    return s->hi > s->lo ? (double)s->tv / (double)(s->hi - s->lo) : 1e9;
}

int hid_learn(const hid_learn_desc *d, hid_field *out)
{
    if (!d || !d->baseline || !d->reports || d->count <= 0 || d->size <= 0)
        return -1;
    int size = d->size < HID_REPORT_MAX ? d->size : HID_REPORT_MAX;
    uint8_t mask[HID_REPORT_MAX] = { 0 };
    int changes[HID_REPORT_MAX] = { 0 };
    for (int k = 0; k < d->count; k++) {
        const uint8_t *r = d->reports + (long)k * d->size, *prev = k ? r - d->size : d->baseline;
        for (int i = 0; i < size; i++) {
            uint8_t quiet = d->noise ? (uint8_t)~d->noise[i] : 0xFF;
            mask[i] |= (uint8_t)((r[i] ^ d->baseline[i]) & quiet);
            changes[i] += ((r[i] ^ prev[i]) & quiet) != 0;
        }
    }
    int b = -1;
    for (int i = 0; i < size; i++)
        if (mask[i] && (b < 0 || changes[i] > changes[b]))
            b = i;
    if (b < 0)
        return -1;

    /* the byte alone: one bit is a button, a few bits a small field, more the whole byte;
     * a few low bits under bits that are 0 read the same as the whole byte, which also
     * holds an encoder's negative steps */
    int lo = 0, hi = 7;
    while (!(mask[b] >> lo & 1))
        lo++;
    while (!(mask[b] >> hi & 1))
        hi--;
    hid_field best = { .byte = b, .bit = lo, .bits = hi - lo + 1 };
    if (best.bits >= 5 || (lo == 0 && hi > 0 && !(d->baseline[b] >> (hi + 1)))) {
        best.bit = 0;
        best.bits = 8;
    }
    sweep bs = measure(d, &best);
    double br = roughness(&bs);
    /* a byte pair when the neighbour moved too and together they read as one smooth sweep */
    if (best.bits == 8) {
        for (int c = 0; c < 4; c++) {
            int first = c < 2 ? b : b - 1;
            if (first < 0 || first + 1 >= size || !mask[first == b ? b + 1 : b - 1])
                continue;
            hid_field f = { .byte = first, .bits = 16, .big_endian = c & 1 };
            sweep s = measure(d, &f);
            double r = roughness(&s);
            if (r * 1.5 < br) {
                best = f;
                bs = s;
                br = r;
            }
        }
    }
    hid_field sf = best;
    sf.is_signed = 1;
    sweep ss = measure(d, &sf);
    int range = 1 << best.bits;

    /* an encoder's steps: small signed values around a rest at 0, repeated or back to 0 */
    int base_s = hid_field_read(&sf, d->baseline, d->size), small = 1, again = 0, prev = base_s;
    long sum = 0;
    int limit = range / 16 > 1 ? range / 16 : 1;
    for (int k = 0; k < d->count; k++) {
        int v = hid_field_read(&sf, d->reports + (long)k * d->size, d->size);
        small &= (v < 0 ? -v : v) <= limit;
        again += v == 0 || v == prev;
        sum += v;
        prev = v;
    }
    if (best.bits > 1 && base_s == 0 && small && again * 3 >= d->count) {
        *out = sf;
        out->mode = HID_DELTA;
        out->invert = sum < 0;
        return 0;
    }
    if (best.bits > 1 && bs.jumps && ss.jumps) {
        /* wraps whichever way it is read: a position counter that goes round */
        *out = best;
        out->mode = HID_WRAP;
        long net = 0;
        int a = hid_field_read(&best, d->baseline, d->size);
        for (int k = 0; k < d->count; k++) {
            int v = hid_field_read(&best, d->reports + (long)k * d->size, d->size);
            net += hid_field_step(out, a, v);
            a = v;
        }
        out->invert = net < 0;
        return 0;
    }
    if (bs.jumps && !ss.jumps) {  /* only the signed reading is smooth: centred at 0 */
        best = sf;
        bs = ss;
    }
    *out = best;
    out->mode = HID_ABSOLUTE;
    out->min = bs.lo;
    out->max = bs.hi > bs.lo ? bs.hi : bs.lo + 1;
    out->invert = bs.at_hi < bs.at_lo; /* the sweep reached its top before its bottom */
    return 0;
}
