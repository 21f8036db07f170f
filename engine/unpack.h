/* unpack: the release's decompressor. The packed player (player/stub_win32.c) carries the
 * real one compressed by editor/pack.c: LZ77 with a binary range coder and adaptive bit
 * models (the scheme of LZMA, smaller: one repeated distance, interleaved Elias-gamma
 * numbers), and an x86 call filter. Freestanding:
 * no C library, no allocation (the models live in the caller's unpack_state). */
#ifndef HL_UNPACK_H
#define HL_UNPACK_H

#include <stddef.h>
#include <stdint.h>

/* bit model layout, shared with the encoder */
#define UNPACK_LC 5                   /* literals in the context of the previous byte's top 5 bits */
#define UNPACK_LIT_CTX (1 << UNPACK_LC)
#define UNPACK_GAMMA 64         /* contexts of one gamma-coded number (pairs of models each) */
#define UNPACK_HISTORY 3              /* match flags in the context of the last 3 steps' kinds */
#define UNPACK_STATE_MASK ((1u << UNPACK_HISTORY) - 1)
enum {
    UNPACK_P_MATCH = 0,                                    /* [8]: literal 0, match 1, last in bit 0 */
    UNPACK_P_REP = UNPACK_P_MATCH + (1 << UNPACK_HISTORY), /* [8] */
    UNPACK_P_LIT = UNPACK_P_REP + (1 << UNPACK_HISTORY), /* [ctx][768] bit trees, below */
    UNPACK_P_DIST = UNPACK_P_LIT + UNPACK_LIT_CTX * 768, /* [64][2] */
    UNPACK_P_LEN = UNPACK_P_DIST + 2 * UNPACK_GAMMA,     /* [2][64][2]: after a new distance, a repeat */
    UNPACK_P_COUNT = UNPACK_P_LEN + 4 * UNPACK_GAMMA,
};
#define UNPACK_PROB_BITS 11
#define UNPACK_MOVE_BITS 5
#define UNPACK_TOP (1u << 24)

typedef struct unpack_state {
    uint16_t p[UNPACK_P_COUNT];
} unpack_state;

/* Decompresses exactly n bytes from in into out. The input is trusted (made by the export). */
void unpack(unpack_state *st, const uint8_t *in, uint8_t *out, size_t n);

/* The x86 call filter: the 32-bit operands after E8 bytes in [p, p + n) hold absolute
 * targets (position + 5 + offset) where the code has relative ones, which repeat more. */
void unpack_unfilter_calls(uint8_t *p, size_t n);

/* A literal's bits: a tree of 256 models; right after a match, while its bits agree with
 * the byte at the match's distance, one of two other trees by that byte's bit. */
static inline unsigned unpack_lit_model(unsigned c, int matching, unsigned match_bit)
{
    return matching ? 256 + 256 * match_bit + c : c;
}

/* What a packed player carries (written by `hotloop pack`): its image from the first
 * section on, to be unpacked at base + first into span bytes of memory reserved at base. */
typedef struct unpack_image {
    uintptr_t base;
    uint32_t span, first, size;
    uint32_t text, text_size;   /* the call filter's range */
    uint32_t imports, entry;    /* RVAs */
} unpack_image;
extern const unpack_image unpack_info;
extern const uint8_t unpack_data[];

/* The context of a gamma-coded number after `steps` steps with the value v so far. */
static inline unsigned unpack_gamma_ctx(unsigned v, unsigned steps) { return v < 32 ? v : 32 + (steps & 31); }

#endif
