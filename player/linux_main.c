/* linux_main: the frozen demo on Linux, built from the same frozen.c and HL_PLAYER engine
 * as demo.exe, so the release's data can be checked here: frames drawn headless (EGL) into
 * PNGs, and the frozen song rendered to a WAV. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "demo.h"
#include "frozen.h"
#include "platform/image.h"
#include "platform/offscreen.h"
#include "synth.h"
#include "wav.h"

static const char usage[] =
    "usage: demo --time T [--frames N] [--fps F] [--size WxH] [--samples S] --out DIR\n"
    "       demo --wav FILE.wav\n"
    "  frames DIR/frame_00000.png ... at T, T + 1/F, ... (no --fps: N frames at T);\n"
    "  size 640x360 and 4 samples by default, as `hotloop render`\n";

static int fail(const char *what, const char *arg)
{
    fprintf(stderr, "demo: error: %s%s\n%s", what, arg, usage);
    return 2;
}

/* the song from its frozen binary form, 16-bit as `hotloop render --wav` and demo.exe write it */
static int write_wav(const char *path)
{
    song *s = calloc(1, sizeof *s);
    synth *sy = calloc(1, sizeof *sy);
    if (!s || !sy || !frozen.song || song_from_binary(s, frozen.song, (size_t)frozen.song_size)) {
        fprintf(stderr, "demo: error: no song in the frozen data\n");
        free(s);
        free(sy);
        return 1;
    }
    synth_init(sy, s);
    int n = synth_length(s);
    FILE *f = fopen(path, "wb");
    if (!f) {
        fprintf(stderr, "%s: error: cannot write\n", path);
        free(s);
        free(sy);
        return 1;
    }
    uint8_t h[44];
    wav_header(h, (uint32_t)n);
    int ok = fwrite(h, 1, sizeof h, f) == sizeof h;
    float buf[2 * 1024];
    uint8_t pcm[4 * 1024];
    for (int done = 0; done < n && ok; done += 1024) {
        int k = n - done < 1024 ? n - done : 1024;
        synth_render(sy, buf, k);
        for (int i = 0; i < 2 * k; i++) {
            uint16_t v = (uint16_t)wav_sample(buf[i]);
            pcm[2 * i] = (uint8_t)v;
            pcm[2 * i + 1] = (uint8_t)(v >> 8);
        }
        ok = fwrite(pcm, 4, (size_t)k, f) == (size_t)k;
    }
    int rc = fclose(f) || !ok ? 1 : 0;
    if (rc)
        fprintf(stderr, "%s: error: cannot write\n", path);
    free(s);
    free(sy);
    return rc;
}

int main(int argc, char **argv)
{
    double t0 = -1, fps = 0;
    int frames = 1, w = 640, h = 360, samples = 4;
    const char *out = NULL, *wav = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v)
            return fail("missing value or unknown option: ", a);
        i++;
        if (!strcmp(a, "--time"))
            t0 = atof(v);
        else if (!strcmp(a, "--frames"))
            frames = atoi(v);
        else if (!strcmp(a, "--fps"))
            fps = atof(v);
        else if (!strcmp(a, "--samples"))
            samples = atoi(v);
        else if (!strcmp(a, "--size")) {
            if (sscanf(v, "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 8192 || h > 8192)
                return fail("--size wants WxH, got ", v);
        } else if (!strcmp(a, "--out"))
            out = v;
        else if (!strcmp(a, "--wav"))
            wav = v;
        else
            return fail("unknown option ", a);
    }
    if (wav)
        return write_wav(wav);
    if (t0 < 0 || !out || frames < 1)
        return fail("needs --time T and --out DIR", "");
    offscreen *off = offscreen_create(w, h, samples);
    if (!off)
        return 1;
    demo *dm = demo_open(&(demo_desc){ .width = w, .height = h });
    uint8_t *px = malloc((size_t)w * (size_t)h * 4);
    if (!dm || !px) {
        fprintf(stderr, "demo: error: the frozen demo does not open (a shader failed to build?)\n");
        return 1;
    }
    int rc = 0;
    for (int i = 0; i < frames && !rc; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/frame_%05d.png", out, i);
        offscreen_bind(off);
        demo_frame(dm, (float)(t0 + (fps > 0 ? i / fps : 0.0)));
        offscreen_read(off, px);
        rc = image_write_png(path, px, w, h) ? 1 : 0;
    }
    free(px);
    demo_close(dm);
    offscreen_destroy(off);
    return rc;
}
