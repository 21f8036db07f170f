/* test_render: the bundled demo rendered through EGL: every scene at several times
 * is non-blank, scenes differ, frame(t) is exact (same t twice gives the same bytes,
 * a seek equals playing up to t), and frames match the golden images within a
 * stated tolerance. HOTLOOP_GOLDEN_UPDATE=1 (make golden) rewrites the goldens. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "demo.h"
#include "platform/fsio.h"
#include "platform/image.h"
#include "platform/offscreen.h"
#include "live/cscene.h"

#define W 160
#define H 90
/* golden tolerance: a pixel counts as different when a channel is off by more than
 * GOLDEN_TOL; at most GOLDEN_MAX_OVER of the pixels may differ */
#define GOLDEN_TOL 24
#define GOLDEN_MAX_OVER 0.02

static offscreen *off;
static demo *dm;
static uint8_t *px, *px2;

static int setup(void **state)
{
    (void)state;
    off = offscreen_create(W, H, 0);
    if (!off)
        return -1;
    demo_desc d = { .root = ".", .read = fsio_read, .width = W, .height = H };
    dm = cscene_demo_open(&d);
    px = malloc(W * H * 4);
    px2 = malloc(W * H * 4);
    return dm && px && px2 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    demo_close(dm);
    offscreen_destroy(off);
    free(px);
    free(px2);
    return 0;
}

static void frame(demo *d, float t, uint8_t *out)
{
    offscreen_bind(off);
    demo_frame(d, t);
    offscreen_read(off, out);
}

/* share of pixels that differ from the frame's mean colour by more than 12 */
static double busy(const uint8_t *p)
{
    double mean[3] = { 0 };
    for (int i = 0; i < W * H; i++)
        for (int c = 0; c < 3; c++)
            mean[c] += p[i * 4 + c];
    for (int c = 0; c < 3; c++)
        mean[c] /= W * H;
    long n = 0;
    for (int i = 0; i < W * H; i++) {
        double d = 0;
        for (int c = 0; c < 3; c++)
            d += (p[i * 4 + c] - mean[c]) * (p[i * 4 + c] - mean[c]);
        n += d > 144.0;
    }
    return (double)n / (W * H);
}

/* sample times inside scene i, away from the fades */
static float scene_time(int i, float frac)
{
    scene_ctx *c = demo_scene(dm, i);
    return c->start + c->length * (0.1f + 0.8f * frac);
}

static void every_scene_renders_non_blank(void **state)
{
    (void)state;
    for (int i = 0; i < demo_scene_count(dm); i++)
        for (int k = 0; k < 4; k++) {
            float t = scene_time(i, k / 3.0f);
            frame(dm, t, px);
            double b = busy(px);
            if (b < 0.03)
                fail_msg("scene %s at t=%.2f is nearly blank (%.1f%% of pixels off the mean)",
                         demo_scene(dm, i)->name, t, b * 100);
        }
}

static void scenes_differ(void **state)
{
    (void)state;
    int n = demo_scene_count(dm);
    assert_true(n >= 4);
    uint8_t *frames = malloc((size_t)n * W * H * 4);
    for (int i = 0; i < n; i++)
        frame(dm, scene_time(i, 0.5f), frames + (size_t)i * W * H * 4);
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            image_diff d = image_compare(frames + (size_t)i * W * H * 4, frames + (size_t)j * W * H * 4, W, H, 16);
            printf("scenes %s and %s: %.0f%% of pixels differ by more than 16, mean difference %.1f\n",
                   demo_scene(dm, i)->name, demo_scene(dm, j)->name, 100.0 * d.over / (W * H), d.mean);
            if (d.over < W * H / 5 && d.mean < 12.0)
                fail_msg("scenes %d and %d look alike", i, j);
        }
    free(frames);
}

static void same_time_same_bytes(void **state)
{
    (void)state;
    for (int i = 0; i < demo_scene_count(dm); i++) {
        float t = scene_time(i, 0.6f);
        frame(dm, t, px);
        frame(dm, scene_time((i + 1) % demo_scene_count(dm), 0.3f), px2); /* something else in between */
        frame(dm, t, px2);
        if (memcmp(px, px2, W * H * 4))
            fail_msg("scene %s: two renders of t=%.3f differ", demo_scene(dm, i)->name, t);
    }
}

/* playing the physics scene frame by frame up to t gives the same pixels as jumping to t */
static void seek_equals_play(void **state)
{
    (void)state;
    int phys = -1;
    for (int i = 0; i < demo_scene_count(dm); i++)
        if (!strcmp(demo_scene(dm, i)->name, "physics"))
            phys = i;
    assert_true(phys >= 0);
    scene_ctx *c = demo_scene(dm, phys);
    float target = c->start + c->length * 0.55f;

    demo_desc d = { .root = ".", .read = fsio_read, .width = W, .height = H };
    demo *fresh = cscene_demo_open(&d);
    assert_non_null(fresh);
    frame(fresh, target, px); /* a cold seek, straight to target */
    demo_close(fresh);

    fresh = cscene_demo_open(&d);
    assert_non_null(fresh);
    int steps = 0;
    for (float t = c->start; t < target; t += 1.0f / 30.0f, steps++)
        frame(fresh, t, px2); /* play */
    frame(fresh, target, px2);
    demo_close(fresh);
    assert_true(steps > 100);
    assert_memory_equal(px, px2, W * H * 4);

    /* and backwards: after playing to the end, a seek back lands on the same frame */
    frame(dm, c->start + c->length - 0.1f, px2);
    frame(dm, target, px2);
    assert_memory_equal(px, px2, W * H * 4);
}

static void matches_golden(void **state)
{
    (void)state;
    int update = getenv("HOTLOOP_GOLDEN_UPDATE") != NULL;
    for (int i = 0; i < demo_scene_count(dm); i++)
        for (int k = 0; k < 2; k++) {
            float t = scene_time(i, k ? 0.75f : 0.25f);
            char path[256];
            snprintf(path, sizeof path, "tests/golden/%s_%d.png", demo_scene(dm, i)->name, k);
            frame(dm, t, px);
            if (update) {
                assert_int_equal(image_write_png(path, px, W, H), 0);
                printf("wrote %s (t = %.2f)\n", path, t);
                continue;
            }
            int gw, gh;
            uint8_t *g = image_read_png(path, &gw, &gh);
            if (!g)
                fail_msg("%s is missing: run 'make golden' and look at it before committing", path);
            assert_int_equal(gw, W);
            assert_int_equal(gh, H);
            image_diff d = image_compare(px, g, W, H, GOLDEN_TOL);
            free(g);
            if (d.over > (long)(GOLDEN_MAX_OVER * W * H))
                fail_msg("%s: %ld pixels differ by more than %d (max %d, mean %.2f)", path, d.over, GOLDEN_TOL,
                         d.max_delta, d.mean);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_scene_renders_non_blank),
        cmocka_unit_test(scenes_differ),
        cmocka_unit_test(same_time_same_bytes),
        cmocka_unit_test(seek_equals_play),
        cmocka_unit_test(matches_golden),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
