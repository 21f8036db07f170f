/* fuzz_hid: libFuzzer entry for HID learn: any baseline, noise mask and report
 * sequence either finds nothing or a field that lies inside the report, reads within
 * its width and, for a position, has a range of at least one step. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include "platform/hid.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2)
        return 0;
    int rs = data[0] % HID_REPORT_MAX + 1, use_noise = data[1] & 1;
    data += 2;
    size -= 2;
    if (size < (size_t)rs * 3)
        return 0;
    const uint8_t *base = data, *noise = data + rs, *reps = data + 2 * rs;
    int count = (int)((size - 2 * (size_t)rs) / (size_t)rs);
    hid_learn_desc d = { base, use_noise ? noise : NULL, reps, count, rs };
    hid_field f;
    if (hid_learn(&d, &f) != 0)
        return 0;
    if (f.byte < 0 || f.byte >= rs || !(f.bits == 16 || (f.bits >= 1 && f.bits <= 8)) ||
        (f.bits == 16 && f.byte + 1 >= rs) || (f.bits < 8 && (f.bit < 0 || f.bit + f.bits > 8)) ||
        f.mode <= HID_MODE_NONE || f.mode >= HID_MODE_COUNT || (f.mode == HID_ABSOLUTE && f.min >= f.max))
        abort();
    long lo = f.is_signed ? -(1L << (f.bits - 1)) : 0, hi = f.is_signed ? (1L << (f.bits - 1)) - 1 : (1L << f.bits) - 1;
    int prev = hid_field_read(&f, base, rs);
    for (int k = 0; k < count; k++) {
        int v = hid_field_read(&f, reps + (size_t)k * (size_t)rs, rs);
        if (v < lo || v > hi)
            abort();
        float u = hid_field_unit(&f, v);
        if (!(u >= 0 && u <= 1))
            abort();
        int step = hid_field_step(&f, prev, v);
        if (f.mode == HID_WRAP && (step < -(1 << f.bits) / 2 || step > (1 << f.bits) / 2))
            abort();
        prev = v;
    }
    return 0;
}
