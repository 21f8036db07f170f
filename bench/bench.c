/* bench: figures for docs/perf.md, printed, never asserted: milliseconds per frame
 * of each scene at 640x360 and 1280x720, the worst-case seek, and compile + link
 * time of every program (Mesa's shader cache off, so compiles are cold). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "clock.h"
#include "demo.h"
#include "platform/fsio.h"
#include "gl.h"
#include "platform/offscreen.h"
#include "live/cscene.h"

static double median(double *v, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return n ? v[n / 2] : 0.0;
}

static void frame(offscreen *o, demo *dm, float t)
{
    offscreen_bind(o);
    demo_frame(dm, t);
    gl.Finish();
}

static void frames_at(int w, int h, int samples)
{
    offscreen *o = offscreen_create(w, h, samples);
    demo_desc d = { .root = fsio_default_project(), .read = fsio_read, .width = w, .height = h };
    demo *dm = o ? cscene_demo_open(&d) : NULL;
    if (!dm) {
        offscreen_destroy(o);
        return;
    }
    printf("\n%dx%d, %s: ms per frame (median of 8 times spread over the scene, after one warm-up)\n", w, h,
           samples > 1 ? "4x MSAA" : "no MSAA");
    for (int i = 0; i < demo_scene_count(dm); i++) {
        scene_ctx *c = demo_scene(dm, i);
        double ms[8], worst = 0;
        frame(o, dm, c->start + 2.0f); /* first draw JITs the shaders */
        for (int k = 0; k < 8; k++) {
            /* a playing frame: the one after t, so a simulation is one step ahead, not a seek */
            float t = c->start + 2.0f + (c->length - 4.0f) * (float)k / 7.0f;
            frame(o, dm, t);
            t += 1.0f / 60.0f;
            double t0 = clock_ms();
            frame(o, dm, t);
            ms[k] = clock_ms() - t0;
            if (ms[k] > worst)
                worst = ms[k];
        }
        printf("  %-10s median %7.1f  worst %7.1f\n", c->name, median(ms, 8), worst);
    }
    demo_close(dm);
    offscreen_destroy(o);
}

int main(void)
{
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    offscreen *o = offscreen_create(640, 360, 0);
    if (!o)
        return 1;
    printf("renderer: %s\n", offscreen_renderer(o));

    /* compile + link: opening the demo builds every program once */
    demo_desc d = { .root = fsio_default_project(), .read = fsio_read, .width = 640, .height = 360 };
    double t0 = clock_ms();
    demo *dm = cscene_demo_open(&d);
    double open_ms = clock_ms() - t0;
    if (!dm)
        return 1;
    printf("\nshader compile + link, ms per program (cold, no Mesa cache)\n");
    for (int i = 0; i < demo_scene_count(dm); i++) {
        scene_ctx *c = demo_scene(dm, i);
        for (int p = 0; p < c->nprogs; p++) {
            const char *fs = strrchr(c->progs[p].path[STAGE_FRAGMENT], '/');
            const char *vs = strrchr(c->progs[p].path[STAGE_VERTEX], '/');
            printf("  %-10s %-22s %-22s %6.1f\n", c->name, vs ? vs + 1 : "", fs ? fs + 1 : "", c->progs[p].build_ms);
        }
    }
    printf("  opening the whole demo (parse, meshes, programs): %.0f ms\n", open_ms);

    /* worst-case seek: the physics scene re-simulates from its nearest checkpoint.
     * Cold: a fresh demo jumps to the scene's end; warm: scrubbing back and forth. */
    printf("\nseek: a jump to a far time, 640x360 frame included (times visited once before, so\n"
           "llvmpipe's shader variants are compiled; median frame at rest for comparison)\n");
    for (int i = 0; i < demo_scene_count(dm); i++) {
        scene_ctx *c = demo_scene(dm, i);
        float times[12];
        for (int k = 0; k < 12; k++)
            times[k] = c->start + c->length * (k % 2 ? 0.97f - 0.05f * k : 0.05f * k + 0.03f);
        for (int k = 0; k < 12; k++)
            frame(o, dm, times[k]);
        double worst = 0, rest[12];
        for (int k = 0; k < 12; k++) {
            double s0 = clock_ms();
            frame(o, dm, times[11 - k]);
            double ms = clock_ms() - s0;
            if (ms > worst)
                worst = ms;
            s0 = clock_ms();
            frame(o, dm, times[11 - k]); /* the same time again: no seek */
            rest[k] = clock_ms() - s0;
        }
        printf("  %-10s worst jump %7.1f ms   frame at rest %6.1f ms\n", c->name, worst, median(rest, 12));
    }
    demo_close(dm);
    t0 = clock_ms();
    dm = cscene_demo_open(&d);
    double reopen = clock_ms() - t0;
    t0 = clock_ms();
    frame(o, dm, demo_length(dm) * 0.74f); /* deep into the physics scene, first frame after opening */
    printf("  first frame deep into physics after opening: %.1f ms (opening took %.0f ms, simulating the\n"
           "  physics scene once to lay its checkpoints)\n", clock_ms() - t0, reopen);
    demo_close(dm);
    offscreen_destroy(o);

    frames_at(640, 360, 0);
    frames_at(640, 360, 4);
    frames_at(1280, 720, 0);
    return 0;
}
