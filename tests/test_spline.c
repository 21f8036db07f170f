/* test_spline: the B-spline against an explicit matrix product (thesis eq. 6), C2 joins,
 * derivatives, rotation-minimizing frames (no flips where Frenet frames flip), closure,
 * arc-length parameterisation and spline_spiral. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "spline.h"

static uint32_t rng_state = 777u;

static float rnd(float lo, float hi)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return lo + (hi - lo) * (float)(rng_state >> 8) * (1.0f / 16777216.0f);
}

static float dist3(vec3 a, vec3 b) { return v3_len(v3_sub(a, b)); }

static float angle(vec3 a, vec3 b)
{
    return m_atan2(v3_len(v3_cross(a, b)), v3_dot(a, b));
}

/* P(t) = [t^3 t^2 t 1] * (1/6) M * [c0 c1 c2 c3]^T, literally; order 1 and 2 use the
 * differentiated monomial row [3t^2 2t 1 0] and [6t 2 0 0] */
static vec3 matrix_form(const vec3 c[4], float t, int order)
{
    static const float M[4][4] = {
        { -1, 3, -3, 1 },
        { 3, -6, 3, 0 },
        { -3, 0, 3, 0 },
        { 1, 4, 1, 0 },
    };
    float T[4];
    if (order == 0) {
        T[0] = t * t * t, T[1] = t * t, T[2] = t, T[3] = 1.0f;
    } else if (order == 1) {
        T[0] = 3.0f * t * t, T[1] = 2.0f * t, T[2] = 1.0f, T[3] = 0.0f;
    } else {
        T[0] = 6.0f * t, T[1] = 2.0f, T[2] = 0.0f, T[3] = 0.0f;
    }
    float w[4];
    for (int j = 0; j < 4; j++) {
        w[j] = 0.0f;
        for (int i = 0; i < 4; i++)
            w[j] += T[i] * M[i][j] / 6.0f;
    }
    vec3 r = v3(0, 0, 0);
    for (int j = 0; j < 4; j++)
        r = v3(r.x + w[j] * c[j].x, r.y + w[j] * c[j].y, r.z + w[j] * c[j].z);
    return r;
}

static void random_points(vec3 *p, int n)
{
    for (int i = 0; i < n; i++)
        p[i] = v3(rnd(-5, 5), rnd(-5, 5), rnd(-5, 5));
}

static void test_segments(void **state)
{
    (void)state;
    vec3 p[8];
    random_points(p, 8);
    assert_int_equal(spline_segments(&(spline){ p, 8, 0 }), 5);
    assert_int_equal(spline_segments(&(spline){ p, 8, 1 }), 8);
    assert_int_equal(spline_segments(&(spline){ p, 4, 0 }), 1);
    assert_int_equal(spline_segments(&(spline){ p, 3, 0 }), 0);
    assert_int_equal(spline_segments(&(spline){ p, 3, 1 }), 3);
    assert_int_equal(spline_segments(&(spline){ p, 2, 1 }), 0);
    /* no segments: zeros, no reads past the points */
    vec3 z = spline_point(&(spline){ p, 2, 0 }, 0.5f);
    assert_true(z.x == 0.0f && z.y == 0.0f && z.z == 0.0f);
}

static void test_matrix_form(void **state)
{
    (void)state;
    enum { N = 9 };
    vec3 p[N];
    random_points(p, N);
    for (int closed = 0; closed <= 1; closed++) {
        spline s = { p, N, closed };
        int segs = spline_segments(&s);
        for (int i = 0; i < segs; i++) {
            vec3 c[4];
            for (int k = 0; k < 4; k++)
                c[k] = p[(i + k) % N];
            for (int j = 0; j < 20; j++) {
                float t = j == 0 ? 0.0f : rnd(0.0f, 1.0f);
                float u = (float)i + t;
                assert_true(dist3(spline_point(&s, u), matrix_form(c, t, 0)) < 1e-5f);
                assert_true(dist3(spline_tangent(&s, u), matrix_form(c, t, 1)) < 1e-4f);
                assert_true(dist3(spline_accel(&s, u), matrix_form(c, t, 2)) < 1e-4f);
            }
        }
        /* the end u = segs is the last segment at t = 1 (open) or the start again (closed) */
        vec3 c[4];
        for (int k = 0; k < 4; k++)
            c[k] = p[(closed ? k : segs - 1 + k) % N];
        assert_true(dist3(spline_point(&s, (float)segs), matrix_form(c, closed ? 0.0f : 1.0f, 0)) < 1e-5f);
    }
    /* open curves clamp, closed ones wrap */
    spline so = { p, N, 0 }, sc = { p, N, 1 };
    assert_true(dist3(spline_point(&so, -3.0f), spline_point(&so, 0.0f)) == 0.0f);
    assert_true(dist3(spline_point(&so, 100.0f), spline_point(&so, 6.0f)) == 0.0f);
    for (int j = 0; j < 50; j++) {
        float u = rnd(0.0f, (float)N);
        assert_true(dist3(spline_point(&sc, u + (float)N), spline_point(&sc, u)) < 1e-4f);
        assert_true(dist3(spline_point(&sc, u - (float)N), spline_point(&sc, u)) < 1e-4f);
    }
}

static void test_c2_joins(void **state)
{
    (void)state;
    enum { N = 10 };
    vec3 p[N];
    random_points(p, N);
    for (int closed = 0; closed <= 1; closed++) {
        spline s = { p, N, closed };
        int segs = spline_segments(&s);
        for (int j = closed ? 0 : 1; j < segs; j++) {
            /* exact: the left segment at t = 1 meets the right one at t = 0 */
            vec3 l[4], r[4];
            for (int k = 0; k < 4; k++) {
                l[k] = p[(j - 1 + k + N) % N];
                r[k] = p[(j + k) % N];
            }
            for (int order = 0; order <= 2; order++)
                assert_true(dist3(matrix_form(l, 1.0f, order), matrix_form(r, 0.0f, order)) < 1e-4f);
            /* the third derivative does jump (it is a cubic B-spline, not smoother):
             * P''' = -c0 + 3c1 - 3c2 + c3 per segment */
            vec3 jl = v3_add(v3_sub(v3_scale(l[1], 3), l[0]), v3_sub(l[3], v3_scale(l[2], 3)));
            vec3 jr = v3_add(v3_sub(v3_scale(r[1], 3), r[0]), v3_sub(r[3], v3_scale(r[2], 3)));
            assert_true(dist3(jl, jr) > 1e-2f);
            /* through the API: approaching the join from both sides */
            float e = 1e-3f, u = (float)j;
            assert_true(dist3(spline_point(&s, u - e), spline_point(&s, u + e)) <
                        2.5f * e * v3_len(spline_tangent(&s, u)) + 1e-4f);
            assert_true(dist3(spline_tangent(&s, u - e), spline_tangent(&s, u + e)) <
                        2.5f * e * v3_len(spline_accel(&s, u)) + 1e-4f);
            assert_true(dist3(spline_accel(&s, u - e), spline_accel(&s, u + e)) <
                        1.01f * e * (v3_len(jl) + v3_len(jr)) + 1e-4f);
        }
    }
}

static void test_derivatives_fd(void **state)
{
    (void)state;
    enum { N = 12 };
    vec3 p[N];
    random_points(p, N);
    spline s = { p, N, 0 };
    const float h = 1e-3f;
    for (int j = 0; j < 500; j++) {
        float u = rnd(0.01f, (float)spline_segments(&s) - 0.01f);
        vec3 fd1 = v3_scale(v3_sub(spline_point(&s, u + h), spline_point(&s, u - h)), 0.5f / h);
        vec3 fd2 = v3_scale(v3_sub(spline_tangent(&s, u + h), spline_tangent(&s, u - h)), 0.5f / h);
        assert_true(dist3(spline_tangent(&s, u), fd1) < 1e-2f);
        assert_true(dist3(spline_accel(&s, u), fd2) < 1e-2f);
    }
}

static void check_orthonormal(const vec3 *t, const vec3 *n, const vec3 *b, int count)
{
    for (int k = 0; k < count; k++) {
        assert_float_equal(v3_len(t[k]), 1.0f, 1e-4f);
        assert_float_equal(v3_len(n[k]), 1.0f, 1e-4f);
        assert_float_equal(v3_len(b[k]), 1.0f, 1e-4f);
        assert_true(m_abs(v3_dot(t[k], n[k])) < 1e-4f);
        assert_true(m_abs(v3_dot(t[k], b[k])) < 1e-4f);
        assert_true(m_abs(v3_dot(n[k], b[k])) < 1e-4f);
        assert_true(dist3(v3_cross(t[k], n[k]), b[k]) < 1e-4f); /* right-handed */
    }
}

/* Rotation minimizing: from one sample to the next the normal turns no more than the
 * tangent does, and it does not spin about the tangent (its change has no binormal part
 * beyond second order). Returns the largest step angle of the normal. */
static float check_rmf(const vec3 *t, const vec3 *n, const vec3 *b, int count)
{
    float worst = 0.0f;
    for (int k = 0; k + 1 < count; k++) {
        float an = angle(n[k], n[k + 1]), at = angle(t[k], t[k + 1]);
        assert_true(an <= at + 2e-3f);
        float spin = v3_dot(v3_sub(n[k + 1], n[k]), v3_scale(v3_add(b[k], b[k + 1]), 0.5f));
        assert_true(m_abs(spin) < 0.02f * at + 1e-4f);
        worst = m_max(worst, an);
    }
    return worst;
}

static void test_frames_helix(void **state)
{
    (void)state;
    enum { P = 40, S = 400 };
    vec3 p[P], pos[S], tan[S], nrm[S], bin[S];
    assert_int_equal(spline_spiral(p, P, 3.0f, 2.0f, 4.0f), P);
    spline s = { p, P, 0 };
    spline_frames(&s, S, pos, tan, nrm, bin);
    check_orthonormal(tan, nrm, bin, S);
    float segs = (float)spline_segments(&s);
    for (int k = 0; k < S; k++) {
        float u = segs * (float)k / (float)(S - 1);
        assert_true(dist3(pos[k], spline_point(&s, u)) < 1e-5f);
        assert_true(dist3(tan[k], v3_norm(spline_tangent(&s, u))) < 1e-5f);
    }
    float worst = check_rmf(tan, nrm, bin, S);
    assert_true(worst < 0.1f);
    /* the default initial normal is world up made perpendicular to the tangent */
    vec3 up = v3_norm(v3_madd(v3(0, 1, 0), tan[0], -tan[0].y));
    assert_true(dist3(nrm[0], up) < 1e-5f);

    /* the Frenet frame of a helix twists about the tangent by the torsion each step;
     * ours does not, so the two drift apart: over 4 turns they end far from each other
     * relative to where they started */
    vec3 f0 = v3_norm(v3_madd(spline_accel(&s, 0.0f), tan[0], -v3_dot(spline_accel(&s, 0.0f), tan[0])));
    vec3 f1 = v3_norm(v3_madd(spline_accel(&s, segs), tan[S - 1], -v3_dot(spline_accel(&s, segs), tan[S - 1])));
    float a0 = m_atan2(v3_dot(v3_cross(nrm[0], f0), tan[0]), v3_dot(nrm[0], f0));
    float a1 = m_atan2(v3_dot(v3_cross(nrm[S - 1], f1), tan[S - 1]), v3_dot(nrm[S - 1], f1));
    float d = m_abs(m_fmod(a1 - a0 + 3.0f * M_PI_F, M_TAU_F) - M_PI_F);
    assert_true(d > 0.3f);
}

/* The RMF is a property of the curve, not of the sampling: double reflection converges
 * fast (4th order), so 41 samples over 4 turns already agree with 4001 at the shared
 * points. Cruder rules (projecting the previous normal, a single reflection) drift by
 * whole radians here. */
static void test_frames_converge(void **state)
{
    (void)state;
    enum { P = 40, C = 41, F = 4001 };
    vec3 p[P];
    static vec3 nc[C], nf[F];
    spline_spiral(p, P, 3.0f, 2.0f, 4.0f);
    spline s = { p, P, 0 };
    spline_frames(&s, C, NULL, NULL, nc, NULL);
    spline_frames(&s, F, NULL, NULL, nf, NULL);
    for (int k = 0; k < C; k++)
        assert_true(angle(nc[k], nf[k * (F - 1) / (C - 1)]) < 1e-3f);

    /* and on a curve with no symmetry to help (a helix maps tangent onto tangent by the
     * first reflection alone) */
    enum { Q = 12, C2 = 37, F2 = 9001 };
    vec3 q[Q];
    static vec3 mc[C2], mf[F2];
    for (int i = 0; i < Q; i++) {
        float x = (float)(i * i) * 0.3f;
        q[i] = v3(x, m_sin(x) * 2.0f, (float)(i % 3) + m_cos((float)i * 1.7f));
    }
    spline s2 = { q, Q, 0 };
    spline_frames(&s2, C2, NULL, NULL, mc, NULL);
    spline_frames(&s2, F2, NULL, NULL, mf, NULL);
    for (int k = 0; k < C2; k++)
        assert_true(angle(mc[k], mf[k * (F2 - 1) / (C2 - 1)]) < 5e-4f);
}

/* planar S: two arcs of opposite bending joined at an inflection point, in the xz plane */
static int s_curve(vec3 *p)
{
    int n = 0;
    for (int i = 0; i <= 8; i++) { /* left arc, centre (0, 0, 0), bending left */
        float a = M_PI_F * (float)i / 8.0f;
        p[n++] = v3(-m_cos(a) * 2.0f, 0.0f, m_sin(a) * 2.0f);
    }
    for (int i = 1; i <= 8; i++) { /* right arc, centre (4, 0, 0), bending right */
        float a = M_PI_F * (float)i / 8.0f;
        p[n++] = v3(4.0f - m_cos(a) * 2.0f, 0.0f, -m_sin(a) * 2.0f);
    }
    return n;
}

static void test_frames_inflection(void **state)
{
    (void)state;
    enum { S = 300 };
    vec3 p[32], pos[S], tan[S], nrm[S], bin[S];
    int n = s_curve(p);
    spline s = { p, n, 0 };
    float segs = (float)spline_segments(&s);

    /* Frenet normal: the part of P'' across the tangent. At the inflection it flips. */
    int frenet_flips = 0;
    vec3 prev = v3(0, 0, 0);
    for (int k = 0; k < S; k++) {
        float u = segs * (float)k / (float)(S - 1);
        vec3 t = v3_norm(spline_tangent(&s, u)), a = spline_accel(&s, u);
        vec3 fn = v3_madd(a, t, -v3_dot(a, t));
        if (v3_len(fn) < 1e-3f)
            continue; /* exactly at the inflection the Frenet frame is undefined */
        fn = v3_norm(fn);
        if (v3_len(prev) > 0.0f && v3_dot(fn, prev) < -0.9f)
            frenet_flips++;
        prev = fn;
    }
    assert_true(frenet_flips >= 1);

    /* ours: up (0,1,0) is the plane normal, so the frame carries it unchanged */
    spline_frames(&s, S, pos, tan, nrm, bin);
    check_orthonormal(tan, nrm, bin, S);
    check_rmf(tan, nrm, bin, S);
    for (int k = 0; k < S; k++)
        assert_true(dist3(nrm[k], v3(0, 1, 0)) < 1e-4f);

    /* with an in-plane initial normal the frame turns with the tangent and still never flips */
    float u[S];
    for (int k = 0; k < S; k++)
        u[k] = segs * (float)k / (float)(S - 1);
    spline_frames_at(&s, &(spline_frame_desc){ .up = v3(1, 0, 0) }, u, S, pos, tan, nrm, bin);
    check_orthonormal(tan, nrm, bin, S);
    float worst = check_rmf(tan, nrm, bin, S);
    assert_true(worst < 0.1f);
    for (int k = 0; k < S; k++) {
        assert_true(m_abs(nrm[k].y) < 1e-4f);               /* stays in the plane */
        assert_true(dist3(bin[k], bin[0]) < 1e-4f);         /* the binormal is the plane normal */
    }
}

/* a closed curve with torsion: its RMF comes back turned, unless the twist is spread */
static void test_frames_closed(void **state)
{
    (void)state;
    enum { P = 24, S = 256 };
    vec3 p[P], pos[S], tan[S], nrm[S], bin[S];
    for (int i = 0; i < P; i++) { /* a trefoil knot */
        float a = M_TAU_F * (float)i / (float)P, r = 3.0f + m_cos(3.0f * a);
        p[i] = v3(r * m_cos(2.0f * a), m_sin(3.0f * a), r * m_sin(2.0f * a));
    }
    spline s = { p, P, 1 };
    float u[S];
    for (int k = 0; k < S; k++)
        u[k] = (float)P * (float)k / (float)S;

    spline_frames_at(&s, &(spline_frame_desc){ .keep_twist = 1 }, u, S, pos, tan, nrm, bin);
    check_orthonormal(tan, nrm, bin, S);
    float step = check_rmf(tan, nrm, bin, S);
    float gap_raw = angle(nrm[S - 1], nrm[0]);
    assert_true(gap_raw > 5.0f * step); /* the pure RMF does not close */

    spline_frames(&s, S, pos, tan, nrm, bin);
    check_orthonormal(tan, nrm, bin, S);
    for (int k = 0; k < S; k++)
        assert_true(dist3(pos[k], spline_point(&s, u[k])) < 1e-5f);
    /* the spread twist is a constant small spin per step, so the frame closes up: the last
     * step back to sample 0 is like every other step */
    float worst = 0.0f;
    for (int k = 0; k < S; k++)
        worst = m_max(worst, angle(nrm[k], nrm[(k + 1) % S]));
    assert_true(angle(nrm[S - 1], nrm[0]) <= 1.2f * worst);
    assert_true(worst < 2.0f * step + gap_raw / (float)S * 2.0f);
}

static void test_frames_degenerate(void **state)
{
    (void)state;
    /* a vertical start (tangent along the default up) and repeated points */
    vec3 p[7] = { { 0, 0, 0 }, { 0, 1, 0 }, { 0, 2, 0 }, { 0, 3, 0 }, { 1, 4, 0 }, { 1, 4, 0 }, { 1, 4, 0 } };
    enum { S = 50 };
    vec3 pos[S], tan[S], nrm[S], bin[S];
    spline s = { p, 7, 0 };
    spline_frames(&s, S, pos, tan, nrm, bin);
    check_orthonormal(tan, nrm, bin, S);
    spline_frames(&s, S, NULL, NULL, nrm, NULL); /* outputs are optional */
    check_orthonormal(tan, nrm, bin, S);
}

static void test_arclen(void **state)
{
    (void)state;
    enum { P = 12, T = 12 * 16 + 1, S = 200 };
    /* unevenly spaced points: equal steps in u give very unequal steps in distance */
    vec3 p[P];
    for (int i = 0; i < P; i++) {
        float x = (float)(i * i) * 0.3f;
        p[i] = v3(x, m_sin(x) * 2.0f, (float)(i % 3));
    }
    spline s = { p, P, 0 };
    float table[T];
    spline_arclen a;
    float total = spline_arclen_init(&a, &s, table, T);
    float segs = (float)spline_segments(&s);

    /* against a fine polyline, computed independently */
    double poly = 0.0;
    vec3 prev = spline_point(&s, 0.0f);
    for (int k = 1; k <= 20000; k++) {
        vec3 q = spline_point(&s, segs * (float)k / 20000.0f);
        poly += dist3(q, prev);
        prev = q;
    }
    assert_true(m_abs(total - (float)poly) < 1e-4f * total);
    assert_float_equal(spline_length_at_param(&a, segs), total, 1e-6f * total);
    assert_true(spline_length_at_param(&a, 0.0f) == 0.0f);

    /* equal distances between consecutive samples at equal arc lengths */
    vec3 q[S];
    float umin = 1e9f, umax = 0.0f;
    for (int k = 0; k < S; k++) {
        float d = total * (float)k / (float)(S - 1);
        float u = spline_param_at_length(&a, d);
        assert_float_equal(spline_length_at_param(&a, u), d, 2e-5f * total);
        q[k] = spline_point(&s, u);
    }
    for (int k = 0; k + 1 < S; k++) {
        float d = dist3(q[k], q[k + 1]);
        umin = m_min(umin, d);
        umax = m_max(umax, d);
    }
    float ideal = total / (float)(S - 1);
    assert_true(umax < ideal * 1.002f && umin > ideal * 0.99f); /* chords are a bit shorter than arcs */
    /* while plain u steps are far from equal (so the table does real work) */
    float vmin = 1e9f, vmax = 0.0f;
    for (int k = 0; k + 1 < S; k++) {
        float d = dist3(spline_point(&s, segs * (float)k / (S - 1)), spline_point(&s, segs * (float)(k + 1) / (S - 1)));
        vmin = m_min(vmin, d);
        vmax = m_max(vmax, d);
    }
    assert_true(vmax > 3.0f * vmin);
    /* clamped ends */
    assert_true(spline_param_at_length(&a, -5.0f) == 0.0f);
    assert_float_equal(spline_param_at_length(&a, total + 5.0f), segs, 1e-5f);
}

static void test_arclen_closed(void **state)
{
    (void)state;
    enum { P = 8, T = 8 * 12 + 1 };
    vec3 p[P];
    for (int i = 0; i < P; i++) {
        float a = M_TAU_F * (float)i / (float)P;
        p[i] = v3(2.0f * m_cos(a), 0.0f, 2.0f * m_sin(a));
    }
    spline s = { p, P, 1 };
    float table[T];
    spline_arclen a;
    float total = spline_arclen_init(&a, &s, table, T);
    /* a closed B-spline on a regular octagon is nearly a circle of radius r (4 + 2 cos(pi/4)) / 6 */
    float r = 2.0f * (4.0f + 2.0f * m_cos(M_TAU_F / 8.0f)) / 6.0f;
    assert_true(m_abs(total - M_TAU_F * r) < 0.02f * total);
    /* periodic: one more lap adds total / segs */
    for (int k = 0; k < 20; k++) {
        float d = rnd(0.0f, total);
        float u = spline_param_at_length(&a, d);
        float u2 = spline_param_at_length(&a, d + total);
        assert_float_equal(u2 - u, (float)P, 1e-3f);
        assert_float_equal(spline_length_at_param(&a, u + (float)P), d + total, 1e-3f);
    }
}

static void test_spiral(void **state)
{
    (void)state;
    enum { P = 3 * 12 + 3 };
    vec3 p[P];
    const float radius = 4.0f, pitch = 1.5f, turns = 3.0f;
    assert_int_equal(spline_spiral(p, 3, radius, pitch, turns), 0);
    assert_int_equal(spline_spiral(p, P, radius, pitch, turns), P);
    spline s = { p, P, 0 };
    int segs = spline_segments(&s);
    vec3 a = spline_point(&s, 0.0f), b = spline_point(&s, (float)segs);
    assert_true(dist3(a, v3(radius, 0, 0)) < 1e-4f);
    assert_true(dist3(b, v3(radius, pitch * turns, 0)) < 1e-3f);
    float prev_angle = 0.0f, wound = 0.0f;
    for (int k = 0; k <= 600; k++) {
        float u = (float)segs * (float)k / 600.0f;
        vec3 q = spline_point(&s, u);
        float rr = m_sqrt(q.x * q.x + q.z * q.z);
        assert_true(m_abs(rr - radius) < 0.003f * radius);
        /* height rises linearly with the angle */
        float ang = m_atan2(-q.z, q.x);
        if (k > 0) {
            float d = ang - prev_angle;
            if (d < -M_PI_F)
                d += M_TAU_F;
            if (d > M_PI_F)
                d -= M_TAU_F;
            assert_true(d > 0.0f); /* counter-clockwise seen from +y */
            wound += d;
            assert_float_equal(q.y, pitch * wound / M_TAU_F, 2e-3f);
        }
        prev_angle = ang;
    }
    assert_float_equal(wound, turns * M_TAU_F, 1e-3f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_segments),
        cmocka_unit_test(test_matrix_form),
        cmocka_unit_test(test_c2_joins),
        cmocka_unit_test(test_derivatives_fd),
        cmocka_unit_test(test_frames_helix),
        cmocka_unit_test(test_frames_converge),
        cmocka_unit_test(test_frames_inflection),
        cmocka_unit_test(test_frames_closed),
        cmocka_unit_test(test_frames_degenerate),
        cmocka_unit_test(test_arclen),
        cmocka_unit_test(test_arclen_closed),
        cmocka_unit_test(test_spiral),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
