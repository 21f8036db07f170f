/* pack: see pack.h. The encoder mirrors engine/unpack.c model for model. Parsing is
 * optimal for a price table: each pass finds the cheapest path of literals and matches
 * through the whole input with the bit prices the previous pass's coding ended with, then
 * codes it with the adaptive models (which is what the decoder replays). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pack.h"
#include "unpack.h"
#include "fsio.h"

enum { MIN_MATCH = 2, NICE = 256, CHAIN = 512, PASSES = 3 };

/* ---- range encoder (LZMA's: carries through a cached byte and a run of 0xff) ---- */

typedef struct enc {
    uint8_t *out;
    size_t len, cap;
    uint64_t low;
    uint32_t range;
    uint8_t cache;
    size_t pending;             /* bytes held back: the cache and the 0xff after it */
    int first, oom;
    double bits;                /* spent since the caller last read it */
    uint16_t p[UNPACK_P_COUNT];
} enc;

static void out_byte(enc *e, uint8_t b)
{
    if (e->first) { /* always 0: the decoder starts with the next four */
        e->first = 0;
        return;
    }
    if (e->len == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 4096;
        uint8_t *o = realloc(e->out, cap);
        if (!o) {
            e->oom = 1;
            return;
        }
        e->out = o, e->cap = cap;
    }
    e->out[e->len++] = b;
}

static void shift_low(enc *e)
{
    if ((uint32_t)e->low < 0xff000000u || (e->low >> 32)) {
        uint8_t carry = (uint8_t)(e->low >> 32), t = e->cache;
        do {
            out_byte(e, (uint8_t)(t + carry));
            t = 0xff;
        } while (--e->pending);
        e->cache = (uint8_t)(e->low >> 24);
    }
    e->pending++;
    e->low = (e->low & 0x00ffffffu) << 8;
}

static double price_tab[1 << UNPACK_PROB_BITS];

static double price(unsigned p, int b) { return price_tab[b ? (1u << UNPACK_PROB_BITS) - p : p]; }

static void put_bit(enc *e, uint16_t *p, int b)
{
    e->bits += price(*p, b);
    uint32_t bound = (e->range >> UNPACK_PROB_BITS) * *p;
    if (b) {
        e->low += bound;
        e->range -= bound;
        *p -= *p >> UNPACK_MOVE_BITS;
    } else {
        e->range = bound;
        *p += ((1u << UNPACK_PROB_BITS) - *p) >> UNPACK_MOVE_BITS;
    }
    while (e->range < UNPACK_TOP) {
        e->range <<= 8;
        shift_low(e);
    }
}

static void put_gamma(enc *e, uint16_t *p, unsigned v)
{
    int top = 31;
    while (!(v >> top))
        top--;
    unsigned sofar = 1;
    for (int i = top - 1, k = 0; i >= 0; i--, k++) {
        unsigned c = unpack_gamma_ctx(sofar, (unsigned)k), b = v >> i & 1;
        put_bit(e, p + 2 * c, 1);
        put_bit(e, p + 2 * c + 1, (int)b);
        sofar = 2 * sofar + b;
    }
    put_bit(e, p + 2 * unpack_gamma_ctx(sofar, (unsigned)top), 0);
}

/* ---- prices from a model's probabilities ---- */

static double gamma_price(const uint16_t *p, unsigned v)
{
    int top = 31;
    while (!(v >> top))
        top--;
    double s = 0;
    unsigned sofar = 1;
    for (int i = top - 1, k = 0; i >= 0; i--, k++) {
        unsigned c = unpack_gamma_ctx(sofar, (unsigned)k), b = v >> i & 1;
        s += price(p[2 * c], 1) + price(p[2 * c + 1], (int)b);
        sofar = 2 * sofar + b;
    }
    return s + price(p[2 * unpack_gamma_ctx(sofar, (unsigned)top)], 0);
}

/* m: the match byte after a match, -1 otherwise */
static double lit_price(const uint16_t *p, int prev, uint8_t c, int m)
{
    const uint16_t *t = p + UNPACK_P_LIT + (prev >> (8 - UNPACK_LC)) * 768;
    double s = 0;
    int matching = m >= 0;
    for (unsigned k = 1, i = 8; i--;) {
        unsigned b = c >> i & 1, mb = (unsigned)m >> i & 1;
        s += price(t[unpack_lit_model(k, matching, mb)], (int)b);
        k = 2 * k + b;
        matching &= b == mb;
    }
    return s;
}

/* ---- the parse ---- */

typedef struct node {
    double cost;
    uint32_t len, dist;         /* the step that arrives here: len 1 is a literal */
    uint32_t rep;               /* the repeat distance after it */
    uint8_t state;
} node;

typedef struct finder {
    const uint8_t *in;
    size_t n;
    int32_t *head, *prev;       /* 3-byte hash chains */
    int32_t *head2;             /* last position of each 2-byte pair */
} finder;

static unsigned hash3(const uint8_t *p) { return ((unsigned)p[0] << 16 ^ (unsigned)p[1] << 8 ^ p[2]) * 2654435761u >> 16; }

static size_t match_len(const uint8_t *in, size_t n, size_t i, size_t d, size_t cap)
{
    size_t l = 0, max = n - i < cap ? n - i : cap;
    while (l < max && in[i + l] == in[i + l - d])
        l++;
    return l;
}

typedef struct cand {
    uint32_t len, dist;
} cand;

/* matches at i (up to NICE long), longer ones only as the distance grows; the finder is then
 * advanced past i */
static int find(finder *f, size_t i, cand *c, int max)
{
    int k = 0;
    size_t best = MIN_MATCH - 1;
    if (i + 2 <= f->n) {
        unsigned h2 = (unsigned)f->in[i] << 8 | f->in[i + 1];
        int32_t j = f->head2[h2];
        if (j >= 0) {
            size_t l = match_len(f->in, f->n, i, i - (size_t)j, NICE);
            if (l > best && k < max)
                c[k++] = (cand){ (uint32_t)l, (uint32_t)(i - (size_t)j) }, best = l;
        }
        f->head2[h2] = (int32_t)i;
    }
    if (i + 3 <= f->n) {
        unsigned h = hash3(f->in + i);
        int depth = CHAIN;
        for (int32_t j = f->head[h]; j >= 0 && depth-- && best < NICE; j = f->prev[j]) {
            size_t l = match_len(f->in, f->n, i, i - (size_t)j, NICE);
            if (l > best && k < max)
                c[k++] = (cand){ (uint32_t)l, (uint32_t)(i - (size_t)j) }, best = l;
        }
        f->prev[i] = f->head[h];
        f->head[h] = (int32_t)i;
    }
    return k;
}

static void relax(node *nd, size_t to, double cost, uint32_t len, uint32_t dist, uint32_t rep, uint8_t state)
{
    if (cost < nd[to].cost) {
        nd[to].cost = cost;
        nd[to].len = len;
        nd[to].dist = dist;
        nd[to].rep = rep;
        nd[to].state = state;
    }
}

/* the cheapest path under the prices of model p; steps written backwards into nd */
static void parse(const uint8_t *in, size_t n, const uint16_t *p, node *nd, cand *all, uint32_t *ncand, size_t *off)
{
    double lenp[2][NICE + 1];
    for (int r = 0; r < 2; r++)
        for (int l = MIN_MATCH; l <= NICE; l++)
            lenp[r][l] = gamma_price(p + UNPACK_P_LEN + 2 * UNPACK_GAMMA * r, (unsigned)l - 1);
    for (size_t i = 0; i <= n; i++)
        nd[i].cost = 1e300;
    nd[0].cost = 0, nd[0].rep = 1, nd[0].state = 0;
    for (size_t i = 0; i < n; i++) {
        const node *at = &nd[i];
        uint32_t rep = at->rep; /* that of the last match on the path here */
        double base = at->cost;
        unsigned st = at->state;
        double lit = base + price(p[UNPACK_P_MATCH + st], 0) +
                     lit_price(p, i ? in[i - 1] : 0, in[i], st & 1 ? in[i - rep] : -1);
        relax(nd, i + 1, lit, 1, 0, rep, (uint8_t)(st * 2 & UNPACK_STATE_MASK));
        uint8_t mst = (uint8_t)((st * 2 + 1) & UNPACK_STATE_MASK);
        double m = base + price(p[UNPACK_P_MATCH + st], 1);
        size_t rl = rep <= i ? match_len(in, n, i, rep, NICE) : 0;
        const cand *c = all + off[i];
        uint32_t nc = ncand[i];
        /* a match as long as NICE (a run, a copied table) is taken whole and the parse goes on
         * after it: the positions inside it are not worth their time */
        if (rl == NICE || (nc && c[nc - 1].len == NICE)) {
            size_t d = rl == NICE ? rep : c[nc - 1].dist, L = match_len(in, n, i, d, (size_t)-1);
            int r = d == rep;
            double cost = m + price(p[UNPACK_P_REP + st], r) + (r ? 0 : gamma_price(p + UNPACK_P_DIST, (unsigned)d)) +
                          gamma_price(p + UNPACK_P_LEN + 2 * UNPACK_GAMMA * r, (unsigned)L - 1);
            relax(nd, i + L, cost, (uint32_t)L, (uint32_t)d, (uint32_t)d, mst);
            i += L - 1;
            continue;
        }
        double r = m + price(p[UNPACK_P_REP + st], 1);
        for (size_t L = MIN_MATCH; L <= rl; L++)
            relax(nd, i + L, r + lenp[1][L], (uint32_t)L, rep, rep, mst);
        m += price(p[UNPACK_P_REP + st], 0);
        size_t prevlen = MIN_MATCH - 1;
        for (uint32_t k = 0; k < nc; k++) {
            double d = m + gamma_price(p + UNPACK_P_DIST, c[k].dist);
            for (size_t L = prevlen + 1; L <= c[k].len; L++)
                relax(nd, i + L, d + lenp[0][L], (uint32_t)L, c[k].dist, c[k].dist, mst);
            prevlen = c[k].len;
        }
    }
}

/* codes the path ending at n with fresh adaptive models */
static int code_path(const uint8_t *in, size_t n, node *nd, enc *e, float *cost)
{
    /* the path forwards: reuse rep as the link to the next step */
    size_t steps = 0;
    for (size_t i = n; i; i -= nd[i].len)
        steps++;
    size_t *at = malloc((steps + 1) * sizeof *at);
    if (!at)
        return -1;
    size_t k = steps;
    for (size_t i = n; i; i -= nd[i].len)
        at[--k] = i;
    memset(e, 0, offsetof(enc, p));
    e->range = 0xffffffffu, e->pending = 1, e->first = 1;
    for (int i = 0; i < UNPACK_P_COUNT; i++)
        e->p[i] = 1u << (UNPACK_PROB_BITS - 1);
    uint16_t *p = e->p;
    unsigned state = 0;
    size_t pos = 0, dist = 1;
    for (k = 0; k < steps; k++) {
        const node *s = &nd[at[k]];
        e->bits = 0;
        if (s->len == 1) {
            put_bit(e, p + UNPACK_P_MATCH + state, 0);
            uint16_t *t = p + UNPACK_P_LIT + (pos ? in[pos - 1] >> (8 - UNPACK_LC) : 0) * 768;
            int matching = state & 1;
            unsigned m = matching ? in[pos - dist] : 0;
            for (unsigned c = 1, i = 8; i--;) {
                unsigned b = in[pos] >> i & 1, mb = m >> i & 1;
                put_bit(e, t + unpack_lit_model(c, matching, mb), (int)b);
                c = 2 * c + b;
                matching &= b == mb;
            }
            state = state * 2 & UNPACK_STATE_MASK;
        } else {
            int rep = s->dist == dist;
            put_bit(e, p + UNPACK_P_MATCH + state, 1);
            put_bit(e, p + UNPACK_P_REP + state, rep);
            if (!rep)
                put_gamma(e, p + UNPACK_P_DIST, s->dist);
            put_gamma(e, p + UNPACK_P_LEN + 2 * UNPACK_GAMMA * rep, s->len - 1);
            dist = s->dist;
            state = (state * 2 + 1) & UNPACK_STATE_MASK;
        }
        if (cost)
            for (size_t i = 0; i < s->len; i++)
                cost[pos + i] = (float)(e->bits / s->len);
        pos += s->len;
    }
    for (int i = 0; i < 5; i++)
        shift_low(e);
    free(at);
    return e->oom ? -1 : 0;
}

int pack_compress(const uint8_t *in, size_t n, uint8_t **out, size_t *out_len, float *cost)
{
    if (price_tab[0] == 0)
        for (unsigned i = 0; i < (1u << UNPACK_PROB_BITS); i++)
            price_tab[i] = -log2((i ? i : 0.5) / (double)(1u << UNPACK_PROB_BITS));
    int rc = -1;
    finder f = { in, n, malloc(65536 * sizeof(int32_t)), malloc((n + 1) * sizeof(int32_t)),
                 malloc(65536 * sizeof(int32_t)) };
    node *nd = malloc((n + 1) * sizeof *nd);
    uint32_t *ncand = malloc((n + 1) * sizeof *ncand);
    size_t *off = malloc((n + 1) * sizeof *off), used = 0, cap = 4 * n + 64;
    cand *all = malloc(cap * sizeof *all);
    enc *e = calloc(1, sizeof *e);
    uint16_t *model = malloc(sizeof e->p);
    if (!f.head || !f.prev || !f.head2 || !nd || !ncand || !off || !all || !e || !model)
        goto done;
    memset(f.head, 0xff, 65536 * sizeof(int32_t));
    memset(f.head2, 0xff, 65536 * sizeof(int32_t));
    /* every position's matches, found once for all passes */
    for (size_t i = 0; i < n; i++) {
        cand c[64];
        int k = find(&f, i, c, 64);
        if (used + (size_t)k > cap) {
            cand *a = realloc(all, (cap *= 2) * sizeof *all);
            if (!a)
                goto done;
            all = a;
        }
        memcpy(all + used, c, (size_t)k * sizeof *c);
        off[i] = used, ncand[i] = (uint32_t)k, used += (size_t)k;
    }
    for (int i = 0; i < UNPACK_P_COUNT; i++)
        model[i] = 1u << (UNPACK_PROB_BITS - 1);
    /* a pass codes with the prices the last one ended with; the shortest result is kept */
    float *c1 = cost ? malloc(n * sizeof *c1 + 1) : NULL;
    if (cost && !c1)
        goto done;
    *out = NULL;
    for (int pass = 0; pass < PASSES; pass++) {
        parse(in, n, model, nd, all, ncand, off);
        e->out = NULL, e->cap = 0;
        if (code_path(in, n, nd, e, c1)) {
            free(e->out);
            break;
        }
        memcpy(model, e->p, sizeof e->p);
        if (*out && e->len >= *out_len) {
            free(e->out);
            continue;
        }
        free(*out);
        *out = e->out, *out_len = e->len;
        if (cost)
            memcpy(cost, c1, n * sizeof *c1);
    }
    free(c1);
    rc = *out ? 0 : -1;
done:
    free(f.head), free(f.prev), free(f.head2), free(nd), free(ncand), free(off), free(all), free(e), free(model);
    return rc;
}

void pack_filter_calls(uint8_t *p, size_t n)
{
    for (size_t i = 0; i + 5 <= n; i++)
        if (p[i] == 0xe8) {
            uint32_t v = (uint32_t)p[i + 1] | (uint32_t)p[i + 2] << 8 | (uint32_t)p[i + 3] << 16 |
                         (uint32_t)p[i + 4] << 24;
            v += (uint32_t)(i + 5);
            for (int k = 1; k <= 4; k++, v >>= 8)
                p[i + k] = (uint8_t)v;
            i += 4;
        }
}

/* ---- the linked player ---- */

static uint32_t rd(const uint8_t *p, int n)
{
    uint32_t v = 0;
    while (n--)
        v = v << 8 | p[n];
    return v;
}

int pack_load_pe(const uint8_t *f, size_t len, pack_image *im, char *err, size_t errn)
{
    memset(im, 0, sizeof *im);
#define FAIL(...) return snprintf(err, errn, __VA_ARGS__), -1
    if (len < 0x40 || f[0] != 'M' || f[1] != 'Z')
        FAIL("not an executable (no MZ header)");
    size_t pe = rd(f + 0x3c, 4);
    if (pe > len - 24 || memcmp(f + pe, "PE\0\0", 4))
        FAIL("not a PE file");
    unsigned nsec = rd(f + pe + 6, 2), optsz = rd(f + pe + 20, 2);
    const uint8_t *opt = f + pe + 24;
    size_t sec = pe + 24 + optsz;
    if (sec + 40 * (size_t)nsec > len || optsz < 96)
        FAIL("truncated PE headers");
    unsigned magic = rd(opt, 2);
    if (magic != 0x10b && magic != 0x20b)
        FAIL("unknown optional header 0x%x", magic);
    im->pe64 = magic == 0x20b;
    const uint8_t *dirs = opt + (im->pe64 ? 112 : 96);
    unsigned ndirs = rd(opt + (im->pe64 ? 108 : 92), 4);
    if (dirs + 8 * (size_t)ndirs > f + sec)
        FAIL("truncated data directories");
    im->entry = rd(opt + 16, 4);
    im->base = im->pe64 ? (uint64_t)rd(opt + 24, 4) | (uint64_t)rd(opt + 28, 4) << 32 : rd(opt + 28, 4);
    uint32_t image_size = rd(opt + 56, 4);
    im->imports = ndirs > 1 ? rd(dirs + 8, 4) : 0;
    if (ndirs > 5 && rd(dirs + 5 * 8 + 4, 4))
        FAIL("the player has relocations: link it with --disable-reloc-section at a fixed base");
    if (ndirs > 9 && rd(dirs + 9 * 8 + 4, 4))
        FAIL("the player uses thread-local storage, which the stub does not set up");
    if (!nsec)
        FAIL("no sections");
    uint32_t first = UINT32_MAX, end = 0;
    for (unsigned i = 0; i < nsec; i++) {
        const uint8_t *s = f + sec + 40 * i;
        uint32_t va = rd(s + 12, 4), vs = rd(s + 8, 4), raw = rd(s + 16, 4), at = rd(s + 20, 4);
        uint32_t data = raw < vs ? raw : vs;
        if ((size_t)at + data > len || va + (uint64_t)(vs > raw ? vs : raw) > image_size)
            FAIL("section %d lies outside the file or the image", i);
        first = va < first ? va : first;
        end = va + data > end ? va + data : end;
        if (!memcmp(s, ".text", 6))
            im->text = va, im->text_size = data;
    }
    if (!im->text_size)
        FAIL("no .text section");
    im->first = first;
    im->span = image_size;
    im->size = end - first;
    if (!(im->img = calloc(1, im->size + 1)))
        FAIL("out of memory");
    for (unsigned i = 0; i < nsec; i++) {
        const uint8_t *s = f + sec + 40 * i;
        uint32_t va = rd(s + 12, 4), vs = rd(s + 8, 4), raw = rd(s + 16, 4), at = rd(s + 20, 4);
        memcpy(im->img + (va - first), f + at, raw < vs ? raw : vs);
    }
    /* the stub's memory comes zeroed: trailing zeros need not be stored */
    while (im->size && !im->img[im->size - 1])
        im->size--;
    return 0;
#undef FAIL
}

int pack_main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: hotloop pack PLAYER.exe OUT.c\n");
        return 2;
    }
    size_t len = 0;
    uint8_t *f = (uint8_t *)fsio_read(NULL, argv[1], &len);
    if (!f) {
        fprintf(stderr, "%s: error: cannot read\n", argv[1]);
        return 1;
    }
    char err[160];
    pack_image im;
    int rc = pack_load_pe(f, len, &im, err, sizeof err);
    free(f);
    if (rc) {
        fprintf(stderr, "%s: error: %s\n", argv[1], err);
        return 1;
    }
    if (im.text + im.text_size > im.first + im.size)
        im.text_size = im.first + (uint32_t)im.size > im.text ? im.first + (uint32_t)im.size - im.text : 0;
    pack_filter_calls(im.img + (im.text - im.first), im.text_size);
    uint8_t *out = NULL;
    size_t n = 0;
    if (pack_compress(im.img, im.size, &out, &n, NULL)) {
        free(im.img);
        fprintf(stderr, "%s: error: out of memory\n", argv[1]);
        return 1;
    }
    FILE *o = fopen(argv[2], "w");
    if (o) {
        fprintf(o, "/* %s packed by hotloop pack: %zu bytes of image in %zu */\n#include \"unpack.h\"\n\n", argv[1],
                im.size, n);
        fprintf(o, "const unpack_image unpack_info = { %#llxu, %uu, %uu, %zuu, %uu, %uu, %uu, %uu };\n",
                (unsigned long long)im.base, im.span, im.first, im.size, im.text, im.text_size, im.imports, im.entry);
        fprintf(o, "const uint8_t unpack_data[%zu] = {", n);
        for (size_t i = 0; i < n; i++)
            fprintf(o, "%s%u,", i % 24 ? "" : "\n", out[i]);
        fprintf(o, "\n};\n");
    }
    if (!o || fclose(o)) {
        fprintf(stderr, "%s: error: cannot write\n", argv[2]);
        rc = 1;
    }
    free(out);
    free(im.img);
    return rc;
}
