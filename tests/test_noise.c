/* test_noise: properties of the CPU gradient noise and fBm (engine/noise.c): range,
 * continuity, lattice zeros, analytic gradients against finite differences, octaves. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "noise.h"

static uint32_t rng_state = 12345u;

static float rnd(float lo, float hi) /* xorshift32, uniform in [lo, hi) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return lo + (hi - lo) * (float)(rng_state >> 8) * (1.0f / 16777216.0f);
}

static vec3 rnd_point(float r) { return v3(rnd(-r, r), rnd(-r, r), rnd(-r, r)); }

static void test_range(void **state)
{
    (void)state;
    float lo = 1.0f, hi = -1.0f;
    double sum = 0.0, sum2 = 0.0;
    const int n = 400000;
    for (int i = 0; i < n; i++) {
        vec3 p = rnd_point(100.0f);
        float v = noise3(p.x, p.y, p.z);
        assert_true(v >= -1.0f && v <= 1.0f);
        lo = m_min(lo, v);
        hi = m_max(hi, v);
        sum += v;
        sum2 += (double)v * v;
    }
    /* spans most of the documented range, symmetric around zero */
    assert_true(hi > 0.75f);
    assert_true(lo < -0.75f);
    assert_true(m_abs((float)(sum / n)) < 0.01f);
    float sd = m_sqrt((float)(sum2 / n));
    assert_true(sd > 0.1f && sd < 0.5f);
}

/* The documented bound is tight: the peak of the raw sum sits near f = (0.4815, 0.5, 0.6447)
 * when each corner's gradient points its best way. Sampling that spot in many cells finds
 * cells that come close to 1, and none above. */
static void test_range_peak(void **state)
{
    (void)state;
    float hi = 0.0f;
    for (int z = 0; z < 64; z++)
        for (int y = 0; y < 64; y++)
            for (int x = 0; x < 64; x++) {
                /* all 6 axis permutations of the peak offset, both signs via lo/hi */
                static const float o[6][3] = {
                    { 0.4815f, 0.5f, 0.6447f }, { 0.5f, 0.4815f, 0.6447f }, { 0.6447f, 0.5f, 0.4815f },
                    { 0.4815f, 0.6447f, 0.5f }, { 0.5f, 0.6447f, 0.4815f }, { 0.6447f, 0.4815f, 0.5f },
                };
                for (int k = 0; k < 6; k++) {
                    float v = noise3((float)x + o[k][0], (float)y + o[k][1], (float)z + o[k][2]);
                    assert_true(v >= -1.0f && v <= 1.0f);
                    hi = m_max(hi, m_abs(v));
                }
            }
    assert_true(hi > 0.85f);
}

static void test_lattice_zero(void **state)
{
    (void)state;
    int nonzero = 0;
    for (int z = -6; z <= 6; z++)
        for (int y = -6; y <= 6; y++)
            for (int x = -6; x <= 6; x++) {
                vec3 g;
                float v = noise3_grad(v3((float)x, (float)y, (float)z), &g);
                assert_true(v == 0.0f);
                /* there the gradient is the corner's own: one of the 12 cube edges, scaled */
                float ax = m_abs(g.x), ay = m_abs(g.y), az = m_abs(g.z);
                int zeros = (ax == 0.0f) + (ay == 0.0f) + (az == 0.0f);
                assert_int_equal(zeros, 1);
                assert_float_equal(ax + ay + az, 2.0f * NOISE_SCALE, 1e-6f);
                /* and half a cell away the noise is generally not zero */
                nonzero += noise3((float)x + 0.5f, (float)y + 0.3f, (float)z + 0.7f) != 0.0f;
            }
    assert_true(nonzero > 13 * 13 * 13 * 9 / 10);
}

/* gradients are picked evenly from the 12 directions */
static void test_gradient_distribution(void **state)
{
    (void)state;
    int count[3][3][3] = { { { 0 } } };
    const int n = 24000;
    for (int i = 0; i < n; i++) {
        vec3 g;
        noise3_grad(v3((float)(i % 40 - 20), (float)(i / 40 % 30 - 15), (float)(i / 1200 - 10)), &g);
        int cx = g.x > 0.0f ? 2 : g.x < 0.0f ? 0 : 1;
        int cy = g.y > 0.0f ? 2 : g.y < 0.0f ? 0 : 1;
        int cz = g.z > 0.0f ? 2 : g.z < 0.0f ? 0 : 1;
        count[cx][cy][cz]++;
    }
    int dirs = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 3; c++)
                if (count[a][b][c]) {
                    dirs++;
                    assert_true(count[a][b][c] > n / 12 * 8 / 10 && count[a][b][c] < n / 12 * 12 / 10);
                }
    assert_int_equal(dirs, 12);
}

static void test_continuity(void **state)
{
    (void)state;
    const float h = 1e-3f;
    float maxd = 0.0f;
    for (int i = 0; i < 100000; i++) {
        /* include points near 0 where the lattice index changes sign */
        vec3 p = rnd_point(i & 1 ? 2.0f : 50.0f);
        vec3 d = v3_norm(rnd_point(1.0f));
        vec3 q = v3_madd(p, d, h);
        float dv = m_abs(noise3(q.x, q.y, q.z) - noise3(p.x, p.y, p.z));
        assert_true(dv <= NOISE_LIPSCHITZ * h + 1e-5f);
        maxd = m_max(maxd, dv);

        vec3 g;
        noise3_grad(p, &g);
        assert_true(m_abs(g.x) <= NOISE_DERIV_BOUND && m_abs(g.y) <= NOISE_DERIV_BOUND &&
                    m_abs(g.z) <= NOISE_DERIV_BOUND);
    }
    /* and it does vary: the bound is not vacuous */
    assert_true(maxd > 0.3f * NOISE_LIPSCHITZ * h);
}

/* central differences in float: truncation ~h^2, rounding ~1e-7/h */
static vec3 fd_noise(vec3 p, float h)
{
    return v3((noise3(p.x + h, p.y, p.z) - noise3(p.x - h, p.y, p.z)) / (2.0f * h),
              (noise3(p.x, p.y + h, p.z) - noise3(p.x, p.y - h, p.z)) / (2.0f * h),
              (noise3(p.x, p.y, p.z + h) - noise3(p.x, p.y, p.z - h)) / (2.0f * h));
}

static void test_gradient_matches_fd(void **state)
{
    (void)state;
    const float h = 2e-3f;
    for (int i = 0; i < 20000; i++) {
        vec3 p = rnd_point(8.0f), g;
        float v = noise3_grad(p, &g);
        assert_true(v == noise3(p.x, p.y, p.z));
        vec3 fd = fd_noise(p, h);
        assert_true(v3_len(v3_sub(g, fd)) < 2e-3f);
    }
}

static void test_fbm_one_octave_is_noise(void **state)
{
    (void)state;
    for (int i = 0; i < 5000; i++) {
        vec3 p = rnd_point(30.0f), g1, g2;
        float n = noise3_grad(p, &g1);
        float f = noise_fbm3_grad(p, 1, rnd(0.0f, 1.0f), rnd(1.5f, 3.0f), &g2);
        assert_true(f == n);
        assert_true(g1.x == g2.x && g1.y == g2.y && g1.z == g2.z);
        assert_true(noise_fbm3(p, 1, 0.5f, 2.0f) == n);
        assert_true(noise_fbm3(p, 0, 0.5f, 2.0f) == 0.0f);
        /* persistence 0 silences every octave but the first */
        assert_true(noise_fbm3(p, 6, 0.0f, 2.0f) == n);
    }
}

static void test_fbm_persistence(void **state)
{
    (void)state;
    const vec3 shift = v3(NOISE_OCTAVE_SHIFT_X, NOISE_OCTAVE_SHIFT_Y, NOISE_OCTAVE_SHIFT_Z);
    for (int i = 0; i < 5000; i++) {
        vec3 p = rnd_point(20.0f);
        float pers = rnd(0.2f, 0.8f);
        /* the k-th octave enters with weight pers^k at frequency lacunarity^k */
        float f1 = noise_fbm3(p, 1, pers, 2.0f);
        float f2 = noise_fbm3(p, 2, pers, 2.0f);
        float f3 = noise_fbm3(p, 3, pers, 2.0f);
        vec3 q1 = v3_add(v3_scale(p, 2.0f), shift);
        vec3 q2 = v3_madd(v3_scale(p, 4.0f), shift, 2.0f);
        assert_float_equal(f2 - f1, pers * noise3(q1.x, q1.y, q1.z), 1e-5f);
        assert_float_equal(f3 - f2, pers * pers * noise3(q2.x, q2.y, q2.z), 1e-5f);
        /* lacunarity 0 means the default */
        assert_true(noise_fbm3(p, 4, pers, 0.0f) == noise_fbm3(p, 4, pers, NOISE_LACUNARITY));
        /* the documented bound holds */
        float b = noise_fbm3_bound(5, pers);
        assert_float_equal(b, (1.0f - m_pow(pers, 5.0f)) / (1.0f - pers), 1e-4f);
        assert_true(m_abs(noise_fbm3(p, 5, pers, 2.0f)) <= b);
    }
    /* higher persistence means rougher: the mean gradient grows with it */
    double g_lo = 0.0, g_hi = 0.0;
    for (int i = 0; i < 5000; i++) {
        vec3 p = rnd_point(20.0f), g;
        noise_fbm3_grad(p, 6, 0.3f, 2.0f, &g);
        g_lo += v3_len(g);
        noise_fbm3_grad(p, 6, 0.7f, 2.0f, &g);
        g_hi += v3_len(g);
    }
    assert_true(g_hi > 2.0 * g_lo);
}

static void test_fbm_gradient_matches_fd(void **state)
{
    (void)state;
    const float h = 5e-4f;
    for (int i = 0; i < 5000; i++) {
        vec3 p = rnd_point(8.0f), g;
        float pers = rnd(0.3f, 0.7f), lac = rnd(1.8f, 2.2f);
        float v = noise_fbm3_grad(p, 5, pers, lac, &g);
        assert_true(v == noise_fbm3(p, 5, pers, lac));
        vec3 fd = v3(
            (noise_fbm3(v3(p.x + h, p.y, p.z), 5, pers, lac) - noise_fbm3(v3(p.x - h, p.y, p.z), 5, pers, lac)),
            (noise_fbm3(v3(p.x, p.y + h, p.z), 5, pers, lac) - noise_fbm3(v3(p.x, p.y - h, p.z), 5, pers, lac)),
            (noise_fbm3(v3(p.x, p.y, p.z + h), 5, pers, lac) - noise_fbm3(v3(p.x, p.y, p.z - h), 5, pers, lac)));
        fd = v3_scale(fd, 0.5f / h);
        /* the top octave has frequency lac^4 ~ 16-23, so scale the tolerance with |g| */
        assert_true(v3_len(v3_sub(g, fd)) < 4e-3f + 4e-3f * v3_len(g));
    }
}

static void test_determinism(void **state)
{
    (void)state;
    /* the same grid twice, in opposite orders: bit-identical (no hidden state) */
    enum { N = 4096 };
    static float a[N];
    for (int i = 0; i < N; i++)
        a[i] = noise_fbm3(v3((float)i * 0.173f - 300.0f, (float)(i % 61) * 0.41f, -(float)i * 0.029f), 4, 0.5f, 2.0f);
    for (int i = N - 1; i >= 0; i--) {
        float b = noise_fbm3(v3((float)i * 0.173f - 300.0f, (float)(i % 61) * 0.41f, -(float)i * 0.029f), 4, 0.5f, 2.0f);
        assert_memory_equal(&a[i], &b, sizeof b);
    }
    /* no short period along an axis: cells 1, 2, 4, ... 256 apart differ */
    for (int k = 1; k <= 256; k *= 2) {
        int same = 0;
        for (int i = 0; i < 64; i++) {
            float x = (float)i * 0.37f + 0.1f;
            same += noise3(x, 0.3f, 0.6f) == noise3(x + (float)k, 0.3f, 0.6f);
        }
        assert_true(same < 4);
    }
    /* the hash mixes: flipping one input bit flips about half the output bits */
    int flips = 0;
    for (uint32_t x = 0; x < 1000; x++)
        for (int b = 0; b < 32; b++) {
            uint32_t d = noise_hash(x) ^ noise_hash(x ^ (1u << b));
            flips += __builtin_popcount(d);
        }
    float mean = (float)flips / (1000.0f * 32.0f);
    assert_true(mean > 15.0f && mean < 17.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_range),
        cmocka_unit_test(test_range_peak),
        cmocka_unit_test(test_lattice_zero),
        cmocka_unit_test(test_gradient_distribution),
        cmocka_unit_test(test_continuity),
        cmocka_unit_test(test_gradient_matches_fd),
        cmocka_unit_test(test_fbm_one_octave_is_noise),
        cmocka_unit_test(test_fbm_persistence),
        cmocka_unit_test(test_fbm_gradient_matches_fd),
        cmocka_unit_test(test_determinism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
