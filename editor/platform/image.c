/* image: stb_image_write / stb_image (Debian libstb-dev) behind a few functions. A write
 * reports through errno; image_write_png's message goes straight to stderr, not through
 * diag: the Linux player links this file too, and there diag compiles away. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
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

/* all of data to fd, then the close; 0, or -1 with errno (the fd is closed either way) */
static int write_all(int fd, const uint8_t *data, size_t len)
{
    while (len) {
        ssize_t n = write(fd, data, len);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            int err = n < 0 ? errno : EIO;
            close(fd);
            errno = err;
            return -1;
        }
        data += n;
        len -= (size_t)n;
    }
    return close(fd);
}

int image_save_png(const char *path, const uint8_t *rgba, int w, int h)
{
    if (w < 1 || h < 1 || w > INT_MAX / 4 / h) {
        errno = EINVAL;
        return -1;
    }
    int len = 0;
    uint8_t *png = stbi_write_png_to_mem(rgba, w * 4, w, h, 4, &len);
    if (!png) {
        errno = ENOMEM;
        return -1;
    }
    /* the file a link names is the one replaced, the link stays */
    char real[PATH_MAX], tmp[PATH_MAX + 32];
    struct stat st, lst;
    const char *target = path;
    if (!lstat(path, &lst) && S_ISLNK(lst.st_mode) && realpath(path, real))
        target = real;
    int rc;
    if (!stat(target, &st) && !S_ISREG(st.st_mode)) {
        int fd = open(target, O_WRONLY | O_TRUNC | O_CLOEXEC);
        rc = fd < 0 ? -1 : write_all(fd, png, (size_t)len);
    } else if (snprintf(tmp, sizeof tmp, "%s.tmp%ld", target, (long)getpid()) >= (int)sizeof tmp) {
        errno = ENAMETOOLONG;
        rc = -1;
    } else {
        int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
        rc = fd < 0 ? -1 : write_all(fd, png, (size_t)len);
        if (!rc)
            rc = rename(tmp, target);
        if (rc && fd >= 0) {
            int err = errno;
            unlink(tmp);
            errno = err;
        }
    }
    free(png);
    return rc;
}

int image_write_png(const char *path, const uint8_t *rgba, int w, int h)
{
    if (image_save_png(path, rgba, w, h)) {
        fprintf(stderr, "%s: error: cannot write %s: %s\n", path, path, strerror(errno));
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
