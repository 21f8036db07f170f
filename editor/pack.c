/* pack: see pack.h. The encoder runs engine/unpack.c's model, the same code the decoder
 * runs, and codes each bit with the arithmetic coder the decoder mirrors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pack.h"
#include "unpack.h"
#include "fsio.h"

int pack_compress(const uint8_t *in, size_t n, uint8_t **out, size_t *out_len, float *cost)
{
    /* arithmetic coding never grows a byte by more than a bit or so */
    size_t cap = n + n / 8 + 16, k = 0;
    uint8_t *o = malloc(cap);
    unpack_model *m = malloc(sizeof *m);
    unsigned bits = unpack_table_bits(n);
    uint16_t *tables = calloc(1, UNPACK_TABLE_BYTES(bits));
    if (!o || !m || !tables) {
        free(o), free(m), free(tables);
        return -1;
    }
    unpack_model_init(m, tables, bits);
    uint32_t lo = 0, hi = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        double spent = 0;
        for (int b = 7; b >= 0; b--) {
            int bit = in[i] >> b & 1, p = unpack_predict(m);
            uint32_t mid = lo + ((hi - lo) >> 12) * (uint32_t)p;
            spent -= log2(bit ? p / 4096.0 : 1 - p / 4096.0);
            if (bit)
                hi = mid;
            else
                lo = mid + 1;
            unpack_update(m, bit);
            while (!((lo ^ hi) & 0xff000000u)) {
                if (k == cap) {
                    uint8_t *g = realloc(o, cap *= 2);
                    if (!g) {
                        free(o), free(m), free(tables);
                        return -1;
                    }
                    o = g;
                }
                o[k++] = (uint8_t)(hi >> 24);
                lo <<= 8;
                hi = hi << 8 | 255;
            }
        }
        if (cost)
            cost[i] = (float)spent;
    }
    /* all of lo: the decoder reads four bytes ahead, and so finds them all here */
    uint8_t *g = k + 4 > cap ? realloc(o, k + 4) : o;
    if (!g) {
        free(o), free(m), free(tables);
        return -1;
    }
    o = g;
    for (int s = 24; s >= 0; s -= 8)
        o[k++] = (uint8_t)(lo >> s);
    free(m), free(tables);
    *out = o, *out_len = k;
    return 0;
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
    if (sec + 40 * (size_t)nsec > len || optsz < 2)
        FAIL("truncated PE headers");
    unsigned magic = rd(opt, 2);
    if (magic != 0x10b && magic != 0x20b)
        FAIL("unknown optional header 0x%x", magic);
    im->pe64 = magic == 0x20b;
    size_t dir0 = im->pe64 ? 112 : 96; /* the data directories, in the optional header */
    if (optsz < dir0)
        FAIL("truncated PE headers");
    const uint8_t *dirs = opt + dir0;
    unsigned ndirs = rd(opt + dir0 - 4, 4);
    if (ndirs > 16 || dir0 + 8 * (size_t)ndirs > optsz)
        FAIL("truncated data directories");
    im->entry = rd(opt + 16, 4);
    im->base = im->pe64 ? (uint64_t)rd(opt + 24, 4) | (uint64_t)rd(opt + 28, 4) << 32 : rd(opt + 28, 4);
    uint32_t image_size = rd(opt + 56, 4);
    im->imports = ndirs > 1 ? rd(dirs + 8, 4) : 0;
    if (ndirs > 5 && rd(dirs + 5 * 8 + 4, 4))
        FAIL("the player has relocations: link it with --disable-reloc-section at a fixed base");
    if (ndirs > 9 && rd(dirs + 9 * 8 + 4, 4))
        FAIL("the player uses thread-local storage, which the stub does not set up");
    if (ndirs > 13 && rd(dirs + 13 * 8 + 4, 4))
        FAIL("the player has delay-loaded imports, which the stub does not resolve");
    if (image_size > PACK_MAX_IMAGE)
        FAIL("an image of %u bytes: more than the packer takes (%d MiB)", image_size, PACK_MAX_IMAGE >> 20);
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
    /* the call filter's range: .text as far as the stored image goes */
    im->text_size = im->text + im->text_size <= im->first + im->size ? im->text_size
                    : im->text < im->first + im->size ? (uint32_t)(im->first + im->size - im->text) : 0;
    if (!im->text_size)
        im->text = im->first;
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
    if (!rc && im.first != 0x1000) {
        snprintf(err, sizeof err, "the first section is at 0x%x: the stub reserves memory from 0x1000 on", im.first);
        free(im.img);
        rc = -1;
    }
    if (rc) {
        fprintf(stderr, "%s: error: %s\n", argv[1], err);
        return 1;
    }
    unpack_calls(im.img + (im.text - im.first), im.text_size, 1);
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
        /* the player's memory, from its first section on: demo.exe's first section (player/stub.ld) */
        fprintf(o, "__asm__(\".section .bss$image,\\\"bw\\\"\\n\\t.space %u\\n\\t.text\\n\");\n\n",
                im.span - im.first);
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
