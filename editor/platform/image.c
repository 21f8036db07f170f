/* image: stb_image_write / stb_image (Debian libstb-dev) behind three functions. Its
 * error goes straight to stderr, not through diag: the Linux player links this file
 * too, and there diag compiles away. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "image.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO_SKIP
#include <stb/stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

int image_write_png(const char *path, const uint8_t *rgba, int w, int h)
{
    if (!stbi_write_png(path, w, h, 4, rgba, w * 4)) {
        fprintf(stderr, "%s: error: cannot write PNG\n", path);
        return -1;
    }
    return 0;
}

uint8_t *image_read_png(const char *path, int *w, int *h)
{
    int n;
    return stbi_load(path, w, h, &n, 4);
}

void image_blit(uint8_t *dst, int dw, int dh, const uint8_t *src, int sw, int sh, int x, int y)
{
    for (int r = 0; r < sh; r++) {
        if (y + r < 0 || y + r >= dh)
            continue;
        int x0 = x < 0 ? -x : 0, x1 = x + sw > dw ? dw - x : sw;
        if (x1 > x0)
            memcpy(dst + ((size_t)(y + r) * dw + x + x0) * 4, src + ((size_t)r * sw + x0) * 4, (size_t)(x1 - x0) * 4);
    }
}

image_diff image_compare(const uint8_t *a, const uint8_t *b, int w, int h, int tol)
{
    image_diff d = { 0, 0, 0.0 };
    double sum = 0.0;
    for (long i = 0; i < (long)w * h; i++) {
        int worst = 0;
        for (int c = 0; c < 3; c++) {
            int delta = abs((int)a[i * 4 + c] - (int)b[i * 4 + c]);
            sum += delta;
            if (delta > worst)
                worst = delta;
        }
        if (worst > d.max_delta)
            d.max_delta = worst;
        if (worst > tol)
            d.over++;
    }
    d.mean = w * h > 0 ? sum / ((double)w * h * 3) : 0.0;
    return d;
}
