/* bench_reload: reload latency, from the save of a shader to the end of the first
 * frame drawn with the new program, p50 and p95 over 50 saves, beside the compile +
 * link time of that program: the difference is hotloop's own overhead (the watch,
 * the read, the hash, the bookkeeping). Then the same for a C scene: from the save of
 * scenes/physics.c (the largest bundled scene) to the first frame its new code draws,
 * p50 and p90 over 20 saves, with the compiler it used. Figures, printed, never asserted. */
#define _DEFAULT_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "clock.h"
#include "diag.h"
#include "platform/fsio.h"
#include "gl.h"
#include "live/live.h"
#include "platform/offscreen.h"

#define SAVES 50
#define W 640
#define H 360

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double pct(const double *sorted, int n, double p)
{
    int i = (int)(p * (n - 1) + 0.5);
    return sorted[i < 0 ? 0 : i >= n ? n - 1 : i];
}

static void drop(void *user, diag_level level, const char *line) { (void)user, (void)level, (void)line; }

int main(void)
{
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1); /* cold compiles, as after a real edit */
    offscreen *off = offscreen_create(W, H, 0);
    if (!off)
        return 1;
    char root[] = "/tmp/hl-bench-XXXXXX", cmd[256];
    if (!mkdtemp(root))
        return 1;
    snprintf(cmd, sizeof cmd, "cp -r project.ini scenes shaders %s/", root);
    if (system(cmd))
        return 1;
    live *lv = live_open(root, W, H);
    if (!lv)
        return 1;
    diag_set_sink(drop, NULL); /* the "reload ... ok" lines are stderr's, not the figures' */
    char path[256], tmp[300];
    snprintf(path, sizeof path, "%s/shaders/intro_bg.frag", root);
    snprintf(tmp, sizeof tmp, "%s.tmp-bench", path);
    size_t len;
    char *src = fsio_read(NULL, path, &len);
    demo *dm = live_demo(lv);
    scene_ctx *intro = demo_scene(dm, 0);
    program *bg = NULL;
    for (int p = 0; p < intro->nprogs; p++)
        if (program_uses_file(&intro->progs[p], path))
            bg = &intro->progs[p];
    if (!src || !bg) {
        fprintf(stderr, "bench_reload: no program uses %s\n", path);
        return 1;
    }
    double lat[SAVES], build[SAVES], upd[SAVES], drawn[SAVES], idle[10];
    for (int i = 0; i < 10; i++) { /* a frame with nothing to reload, for comparison */
        double t = clock_ms();
        live_update(lv, t);
        offscreen_bind(off);
        demo_frame(dm, 20.0f);
        gl.Finish();
        idle[i] = clock_ms() - t;
    }
    int frames = 0;
    for (int i = 0; i < SAVES; i++) {
        GLuint old = bg->id;
        FILE *f = fopen(tmp, "wb");
        fprintf(f, "%s\n// save %d\n", src, i); /* new text each time: no cache can help */
        fclose(f);
        double t0 = clock_ms();
        rename(tmp, path);
        for (;;) {
            double u0 = clock_ms();
            live_update(lv, u0);
            double u1 = clock_ms();
            offscreen_bind(off);
            demo_frame(dm, 20.0f);
            gl.Finish();
            upd[i] = u1 - u0;
            drawn[i] = clock_ms() - u1;
            frames++;
            if (bg->id != old)
                break;
            if (clock_ms() - t0 > 5000.0) {
                fprintf(stderr, "bench_reload: save %d never arrived\n", i);
                return 1;
            }
        }
        lat[i] = clock_ms() - t0;
        build[i] = bg->build_ms;
    }
    qsort(lat, SAVES, sizeof lat[0], cmp);
    qsort(build, SAVES, sizeof build[0], cmp);
    qsort(upd, SAVES, sizeof upd[0], cmp);
    qsort(drawn, SAVES, sizeof drawn[0], cmp);
    qsort(idle, 10, sizeof idle[0], cmp);
    printf("reload latency, save to first frame with the new program (%s, %dx%d, %d saves of shaders/intro_bg.frag):\n",
           offscreen_renderer(off), W, H, SAVES);
    printf("  save -> new frame   p50 %7.2f ms   p95 %7.2f ms\n", pct(lat, SAVES, 0.5), pct(lat, SAVES, 0.95));
    printf("  compile + link      p50 %7.2f ms   p95 %7.2f ms\n", pct(build, SAVES, 0.5), pct(build, SAVES, 0.95));
    printf("  live_update         p50 %7.2f ms   p95 %7.2f ms   (watch, read, hash, reload)\n", pct(upd, SAVES, 0.5),
           pct(upd, SAVES, 0.95));
    printf("  first new frame     p50 %7.2f ms   p95 %7.2f ms   (a frame without a reload: p50 %.2f ms;\n"
           "                                                     the driver may finish compiling at first draw)\n",
           pct(drawn, SAVES, 0.5), pct(drawn, SAVES, 0.95), pct(idle, 10, 0.5));
    printf("  hotloop overhead    p50 %7.2f ms   (live_update less compile + link; %.1f frames per save)\n",
           pct(upd, SAVES, 0.5) - pct(build, SAVES, 0.5), (double)frames / SAVES);
    free(src);

    /* a C scene: the save builds it in the background, the frame after the build draws it */
    enum { CSAVES = 20 };
    snprintf(path, sizeof path, "%s/scenes/physics.c", root);
    snprintf(tmp, sizeof tmp, "%s.tmp-bench", path);
    src = fsio_read(NULL, path, &len);
    double clat[CSAVES], cbuild[CSAVES];
    int physics = 2;
    for (int i = 0; i < CSAVES && src; i++) {
        const scene_def *old = demo_scene(dm, physics)->def;
        FILE *f = fopen(tmp, "wb");
        /* new code each time (a comment would not do: the build cache keys the preprocessed text) */
        fprintf(f, "%s\nint hl_bench_save_%d(void);\nint hl_bench_save_%d(void) { return %d; }\n", src, i, i, i);
        fclose(f);
        double t0 = clock_ms();
        rename(tmp, path);
        for (;;) {
            live_update(lv, clock_ms());
            offscreen_bind(off);
            demo_frame(dm, 98.0f);
            gl.Finish();
            if (demo_scene(dm, physics)->def != old)
                break;
            if (clock_ms() - t0 > 20000.0) {
                fprintf(stderr, "bench_reload: C save %d never arrived\n", i);
                return 1;
            }
            usleep(2000);
        }
        clat[i] = clock_ms() - t0;
        cbuild[i] = live_get_status(lv)->last_ms;
    }
    if (src) {
        char cc[128] = "cc";
        FILE *v = popen("${HOTLOOP_CC:-cc} --version 2>/dev/null", "r");
        if (v && fgets(cc, sizeof cc, v))
            cc[strcspn(cc, "\n")] = 0;
        if (v)
            pclose(v);
        qsort(clat, CSAVES, sizeof clat[0], cmp);
        qsort(cbuild, CSAVES, sizeof cbuild[0], cmp);
        printf("C scene reload, save to first frame with the new code (%d saves of scenes/physics.c, %s):\n", CSAVES, cc);
        printf("  save -> new frame   p50 %7.1f ms   p90 %7.1f ms\n", pct(clat, CSAVES, 0.5), pct(clat, CSAVES, 0.9));
        printf("  build (background)  p50 %7.1f ms   p90 %7.1f ms   (preprocess, compile, link, -O1)\n",
               pct(cbuild, CSAVES, 0.5), pct(cbuild, CSAVES, 0.9));
    }
    free(src);
    live_close(lv);
    offscreen_destroy(off);
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    return system(cmd) ? 1 : 0;
}
