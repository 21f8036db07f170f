/* unpack: see unpack.h. */
#include "unpack.h"

/* 1 / (1 + e^-(d / 256)) in 12 bits, interpolated from 33 points */
static int squash(int d)
{
    static const int16_t t[33] = { 1,    2,    3,    6,    10,   16,   27,   45,   73,   120,  194,
                                   310,  488,  747,  1101, 1546, 2047, 2549, 2994, 3348, 3607, 3785,
                                   3901, 3975, 4024, 4050, 4068, 4079, 4085, 4089, 4092, 4093, 4094 };
    if (d > 2047)
        return 4095;
    if (d < -2047)
        return 1;
    int w = d & 127, i = (d >> 7) + 16;
    return (t[i] * (128 - w) + t[i + 1] * w + 64) >> 7;
}

void unpack_model_init(unpack_model *m, uint16_t *tables, unsigned bits, const uint8_t *mask)
{
    m->t = tables;
    m->bits = bits;
    m->hist[0] = m->hist[1] = 0;
    m->c = 1;
    m->wf[0] = m->wf[1] = 1 << 15; /* the mean, to begin with */
    for (int k = 0; k < UNPACK_MODELS; k++)
        m->mask[k] = mask[k];
    for (int i = 0; i < 256; i++)
        for (int k = 0; k < UNPACK_MODELS; k++)
            m->w[i][k] = m->w2[i][k] = 1 << 14;
    /* stretch: squash's inverse, ln(p / (1 - p)) */
    int pi = 0;
    for (int x = -2047; x <= 2047; x++)
        for (int v = squash(x); pi <= v; pi++)
            m->stretch[pi] = (int16_t)x;
    for (; pi < 4096; pi++)
        m->stretch[pi] = 2047;
    unpack_update(m, -1);
}

/* a slot's probability of a 1, 12 bits */
static int prob(uint16_t s) { return (s >> 4) ^ 0x800; }

static int32_t clamp(int32_t x, int32_t lim) { return x < -lim ? -lim : x > lim ? lim : x; }

/* a mixer's output: its weights (16.16) times the stretched inputs */
static int32_t mix(const int32_t *w, const int32_t *x, int n)
{
    int32_t d = 0;
    for (int k = 0; k < n; k++)
        d += w[k] * x[k] >> 8;
    return clamp(d >> 8, 2047);
}

/* its learning: each weight moves by its input times the error, and stays within lim, so
 * the products in mix stay in 32 bits */
static void learn(int32_t *w, const int32_t *x, int n, int err, int shift, int32_t lim)
{
    for (int k = 0; k < n; k++)
        w[k] = clamp(w[k] + (x[k] * err >> shift), lim);
}

int unpack_predict(unpack_model *m)
{
    for (int k = 0; k < UNPACK_MODELS; k++) {
        uint32_t h = (m->ctx[k] + (uint32_t)m->c * 0x2f0b4a27u) * 0x9e3779b1u;
        m->slot[k] = (uint32_t)k << m->bits | h >> (32 - m->bits);
        m->st[k] = m->stretch[prob(m->t[m->slot[k]])];
    }
    /* two mixers, by the byte so far and by the byte before, each learning on its own
     * prediction, and a last one of two weights that joins theirs */
    m->s[0] = mix(m->w[m->c], m->st, UNPACK_MODELS);
    m->s[1] = mix(m->w2[m->hist[0] & 0xff], m->st, UNPACK_MODELS);
    int p = squash(mix(m->wf, m->s, 2));
    return m->p = p < 1 ? 1 : p > 4095 ? 4095 : p;
}

/* bit -1: no bit, just the contexts of the first byte */
void unpack_update(unpack_model *m, int bit)
{
    if (bit >= 0) {
        int y = bit << 12;
        learn(m->w[m->c], m->st, UNPACK_MODELS, y - squash(m->s[0]), UNPACK_MIX_SHIFT, 1 << 20);
        learn(m->w2[m->hist[0] & 0xff], m->st, UNPACK_MODELS, y - squash(m->s[1]), UNPACK_MIX_SHIFT, 1 << 20);
        learn(m->wf, m->s, 2, y - m->p, 13, 1 << 18);
        for (int k = 0; k < UNPACK_MODELS; k++) {
            uint16_t *s = &m->t[m->slot[k]];
            int n = *s & 15, p = prob(*s);
            p += ((bit ? 4095 : 0) - p) * 2 / (2 * n + 3);
            *s = (uint16_t)((p ^ 0x800) << 4 | (n + (n < UNPACK_LIMIT)));
        }
        m->c = 2 * m->c + bit;
        if (m->c < 256)
            return;
        m->hist[1] = m->hist[1] << 8 | m->hist[0] >> 24;
        m->hist[0] = m->hist[0] << 8 | (uint8_t)m->c;
        m->c = 1;
    }
    /* each context: the model's number and the bytes its mask takes, hashed */
    for (int k = 0; k < UNPACK_MODELS; k++) {
        uint32_t h = (uint32_t)k * 0x3c6ef372u + m->mask[k];
        for (int j = 0; j < 8; j++)
            if (m->mask[k] >> j & 1)
                h = (h + (m->hist[j >> 2] >> 8 * (j & 3) & 0xff) + 1) * 0x9e3779b1u;
        m->ctx[k] = h;
    }
}

void unpack(unpack_model *m, const uint8_t *in, uint8_t *out, size_t n)
{
    uint32_t lo = 0, hi = 0xffffffffu, x = 0;
    for (int i = 0; i < 4; i++)
        x = x << 8 | *in++;
    for (size_t i = 0; i < n; i++) {
        int c = 0;
        for (int b = 0; b < 8; b++) {
            uint32_t mid = lo + ((hi - lo) >> 12) * (uint32_t)unpack_predict(m);
            int bit = x <= mid;
            if (bit)
                hi = mid;
            else
                lo = mid + 1;
            unpack_update(m, bit);
            c = 2 * c + bit;
            while (!((lo ^ hi) & 0xff000000u)) {
                lo <<= 8;
                hi = hi << 8 | 255;
                x = x << 8 | *in++;
            }
        }
        out[i] = (uint8_t)c;
    }
}

void unpack_calls(uint8_t *p, size_t n, int dir)
{
    for (size_t i = 0; i + 5 <= n; i++)
        if (p[i] == 0xe8) {
            uint32_t v = (uint32_t)p[i + 1] | (uint32_t)p[i + 2] << 8 | (uint32_t)p[i + 3] << 16 |
                         (uint32_t)p[i + 4] << 24;
            v += dir > 0 ? (uint32_t)(i + 5) : -(uint32_t)(i + 5);
            for (int k = 1; k <= 4; k++, v >>= 8)
                p[i + k] = (uint8_t)v;
            i += 4;
        }
}
