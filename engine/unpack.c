/* unpack: see unpack.h. Written for bytes of code: it runs once, so speed does not matter. */
#include "unpack.h"

typedef struct rc {
    const uint8_t *in;
    uint32_t range, code;
} rc;

static int bit(rc *r, uint16_t *p)
{
    uint32_t bound = (r->range >> UNPACK_PROB_BITS) * *p;
    int b = r->code >= bound;
    if (b) {
        r->range -= bound;
        r->code -= bound;
        *p -= *p >> UNPACK_MOVE_BITS;
    } else {
        r->range = bound;
        *p += ((1u << UNPACK_PROB_BITS) - *p) >> UNPACK_MOVE_BITS;
    }
    while (r->range < UNPACK_TOP) {
        r->range <<= 8;
        r->code = r->code << 8 | *r->in++;
    }
    return b;
}

/* a number >= 1: its bits after the leading one, each after a "one more" flag */
static unsigned number(rc *r, uint16_t *p)
{
    unsigned v = 1;
    for (unsigned i = 0, c; bit(r, p + 2 * (c = unpack_gamma_ctx(v, i))); i++)
        v = 2 * v + (unsigned)bit(r, p + 2 * c + 1);
    return v;
}

void unpack(unpack_state *st, const uint8_t *in, uint8_t *out, size_t n)
{
    uint16_t *p = st->p;
    for (int i = 0; i < UNPACK_P_COUNT; i++)
        p[i] = 1u << (UNPACK_PROB_BITS - 1);
    rc r = { in, 0xffffffffu, 0 };
    for (int i = 0; i < 4; i++)
        r.code = r.code << 8 | *r.in++;
    size_t pos = 0, dist = 1;
    unsigned state = 0;
    while (pos < n) {
        if (!bit(&r, p + UNPACK_P_MATCH + state)) {
            uint16_t *t = p + UNPACK_P_LIT + (pos ? out[pos - 1] >> (8 - UNPACK_LC) : 0) * 768;
            int matching = state & 1;
            unsigned c = 1, m = matching ? out[pos - dist] : 0;
            for (int i = 7; i >= 0; i--) {
                unsigned mb = m >> i & 1, b = (unsigned)bit(&r, t + unpack_lit_model(c, matching, mb));
                c = 2 * c + b;
                matching &= b == mb;
            }
            out[pos++] = (uint8_t)c;
            state = state * 2 & UNPACK_STATE_MASK;
        } else {
            int rep = bit(&r, p + UNPACK_P_REP + state);
            if (!rep)
                dist = number(&r, p + UNPACK_P_DIST);
            size_t len = number(&r, p + UNPACK_P_LEN + 2 * UNPACK_GAMMA * rep) + 1;
            for (; len-- && pos < n; pos++)
                out[pos] = out[pos - dist];
            state = (state * 2 + 1) & UNPACK_STATE_MASK;
        }
    }
}

void unpack_unfilter_calls(uint8_t *p, size_t n)
{
    for (size_t i = 0; i + 5 <= n; i++)
        if (p[i] == 0xe8) {
            uint32_t v = (uint32_t)p[i + 1] | (uint32_t)p[i + 2] << 8 | (uint32_t)p[i + 3] << 16 |
                         (uint32_t)p[i + 4] << 24;
            v -= (uint32_t)(i + 5);
            for (int k = 1; k <= 4; k++, v >>= 8)
                p[i + k] = (uint8_t)v;
            i += 4;
        }
}
