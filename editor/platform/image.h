/* image: PNG output and small RGBA image operations for the renderer and tests. */
#ifndef HL_IMAGE_H
#define HL_IMAGE_H

#include <stdint.h>

/* writes RGBA (top row first) as a PNG; 0, or -1 with errno saying why, printing nothing. A
 * file is written beside path and renamed over it once whole and closed, so a failure (a
 * full disk) leaves what was at path and no partial file; what exists and is no regular
 * file (a device or FIFO: /dev/stdout) is written in place. */
int image_save_png(const char *path, const uint8_t *rgba, int w, int h);
/* the same, and on failure prints "PATH: error: cannot write PATH: REASON" to stderr (for
 * the Linux player and tests, where diag is not there) */
int image_write_png(const char *path, const uint8_t *rgba, int w, int h);
/* reads a PNG into malloc'd RGBA; NULL if missing or unreadable */
uint8_t *image_read_png(const char *path, int *w, int *h);
/* copies src (sw x sh) into dst (dw wide) at (x, y) */
void image_blit(uint8_t *dst, int dw, int dh, const uint8_t *src, int sw, int sh, int x, int y);

/* comparison with a tolerance: counts pixels where any channel differs by more
 * than `tol`, and returns the largest channel difference seen */
typedef struct image_diff { int max_delta; long over; double mean; } image_diff;
image_diff image_compare(const uint8_t *a, const uint8_t *b, int w, int h, int tol);

#endif
