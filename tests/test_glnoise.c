/* test_glnoise: the GLSL noise (shaders/noise.glsl) rendered on the GPU agrees
 * with the C reference (engine/noise.c) at every pixel, within 8-bit output
 * precision. Scenes rely on the two being the same function. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>
#include "platform/fsio.h"
#include "noise.h"
#include "platform/offscreen.h"
#include "program.h"

#define N 64

static void gpu_matches_cpu(void **state)
{
    (void)state;
    offscreen *o = offscreen_create(N, N, 0);
    assert_non_null(o);
    program p = { 0 };
    snprintf(p.path[STAGE_VERTEX], sizeof p.path[0], "engine/shaders/fullscreen.vert");
    snprintf(p.path[STAGE_FRAGMENT], sizeof p.path[0], "tests/data/noise_probe.frag");
    assert_int_equal(program_build(&p, fsio_read, NULL), 0);
    GLuint vao;
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.UseProgram(p.id);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    uint8_t *px = malloc(N * N * 4);
    offscreen_read(o, px);
    int worst = 0;
    double spread_lo = 1, spread_hi = 0;
    for (int y = 0; y < N; y++)
        for (int x = 0; x < N; x++) {
            /* pixel centres; rows come top first, GL's v runs bottom up */
            float u = (x + 0.5f) / N, v = (N - 1 - y + 0.5f) / N;
            vec3 q = v3(u * 6.0f - 3.0f, v * 6.0f - 3.0f, 0.37f);
            float n = noise3(q.x, q.y, q.z) * 0.5f + 0.5f;
            float f = noise_fbm3(q, 4, 0.5f, 2.0f) / 1.875f * 0.5f + 0.5f;
            int dn = abs((int)px[(y * N + x) * 4] - (int)(n * 255.0f + 0.5f));
            int df = abs((int)px[(y * N + x) * 4 + 1] - (int)(f * 255.0f + 0.5f));
            worst = dn > worst ? dn : worst;
            worst = df > worst ? df : worst;
            spread_lo = n < spread_lo ? n : spread_lo;
            spread_hi = n > spread_hi ? n : spread_hi;
        }
    printf("largest difference: %d/255, noise spans %.2f..%.2f\n", worst, spread_lo, spread_hi);
    assert_true(worst <= 1);
    assert_true(spread_hi - spread_lo > 0.5); /* a real noise field, not a constant */
    free(px);
    gl.DeleteVertexArrays(1, &vao);
    program_free(&p);
    offscreen_destroy(o);
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(gpu_matches_cpu) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
