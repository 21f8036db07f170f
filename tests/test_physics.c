/* test_physics: conservation laws, restitution, tunnelling, resting contact, piles and
 * determinism of the ball world, each checked against an independent formula or bound. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "physics.h"

#define DT (1.0f / 60.0f)

static int finite_f(float x) { return x == x && x < 1e30f && x > -1e30f; }

static double kinetic(const phys_world *w)
{
    double e = 0.0;
    for (int i = 0; i < w->nballs; i++) {
        const phys_ball *b = &w->balls[i];
        if (b->alive)
            e += 0.5 * b->m * ((double)b->v.x * b->v.x + (double)b->v.y * b->v.y + (double)b->v.z * b->v.z);
    }
    return e;
}

/* potential energy relative to each ball resting on the floor */
static double potential(const phys_world *w)
{
    double e = 0.0;
    for (int i = 0; i < w->nballs; i++) {
        const phys_ball *b = &w->balls[i];
        if (b->alive)
            e -= b->m * ((double)w->gravity.x * b->p.x + (double)w->gravity.y * (b->p.y - w->floor_y - b->r) +
                         (double)w->gravity.z * b->p.z);
    }
    return e;
}

static void momentum(const phys_world *w, double out[3], double *mag)
{
    out[0] = out[1] = out[2] = 0.0;
    *mag = 0.0;
    for (int i = 0; i < w->nballs; i++) {
        const phys_ball *b = &w->balls[i];
        out[0] += b->m * (double)b->v.x;
        out[1] += b->m * (double)b->v.y;
        out[2] += b->m * (double)b->v.z;
        *mag += b->m * (double)v3_len(b->v);
    }
}

/* a world far above the floor with no gravity: only the balls interact */
static void free_world(phys_world *w, float ball_e)
{
    phys_init(w, &(phys_desc){ .ball_restitution = ball_e });
    w->gravity = v3(0.0f, 0.0f, 0.0f);
}

static void test_momentum_unequal_masses(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    free_world(w, 0.7f);
    phys_add_ball(w, v3(-2.0f, 10.0f, 0.0f), v3(3.0f, 0.4f, 0.0f), 0.5f, 1.0f);
    phys_add_ball(w, v3(1.0f, 10.3f, 0.1f), v3(-1.0f, 0.0f, 0.2f), 0.3f, 4.0f);
    double p0[3], p1[3], mag0, mag1;
    momentum(w, p0, &mag0);
    vec3 v0 = w->balls[0].v;
    for (int i = 0; i < 120; i++)
        phys_step(w, DT);
    momentum(w, p1, &mag1);
    assert_true(w->balls[0].v.x != v0.x); /* they did collide */
    for (int k = 0; k < 3; k++)
        assert_true(p1[k] - p0[k] < 1e-4 * mag0 && p0[k] - p1[k] < 1e-4 * mag0);
    free(w);
}

/* 1-D elastic collision: v1' = ((m1 - m2) v1 + 2 m2 v2) / (m1 + m2), and the same for v2 */
static void test_elastic_unequal_masses_formula(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    free_world(w, 1.0f);
    float m1 = 1.0f, m2 = 3.0f, u1 = 4.0f, u2 = -1.0f;
    phys_add_ball(w, v3(-1.0f, 5.0f, 0.0f), v3(u1, 0.0f, 0.0f), 0.2f, m1);
    phys_add_ball(w, v3(1.0f, 5.0f, 0.0f), v3(u2, 0.0f, 0.0f), 0.2f, m2);
    for (int i = 0; i < 60; i++)
        phys_step(w, DT);
    float e1 = ((m1 - m2) * u1 + 2.0f * m2 * u2) / (m1 + m2);
    float e2 = ((m2 - m1) * u2 + 2.0f * m1 * u1) / (m1 + m2);
    assert_float_equal(w->balls[0].v.x, e1, 1e-4);
    assert_float_equal(w->balls[1].v.x, e2, 1e-4);
    assert_float_equal(w->balls[0].v.y, 0.0f, 1e-6);
    free(w);
}

static void test_equal_mass_head_on_exchanges(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    free_world(w, 1.0f);
    phys_add_ball(w, v3(-1.0f, 5.0f, 2.0f), v3(0.0f, 0.0f, 0.0f), 0.25f, 2.0f);
    phys_add_ball(w, v3(1.0f, 5.0f, 2.0f), v3(-3.0f, 0.0f, 0.0f), 0.25f, 2.0f);
    for (int i = 0; i < 60; i++)
        phys_step(w, DT);
    assert_float_equal(w->balls[0].v.x, -3.0f, 1e-5);
    assert_float_equal(w->balls[1].v.x, 0.0f, 1e-5);
    /* the moving ball stopped where they met, touching the struck one's start */
    assert_float_equal(w->balls[1].p.x, -0.5f, 0.03f);
    free(w);
}

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static float frand(uint32_t *s, float lo, float hi) { return lo + (hi - lo) * (float)lcg(s) / 16777216.0f; }

/* many collisions between random masses and radii, in zero gravity (KE is all there is) */
static void test_collisions_never_add_kinetic_energy(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    uint32_t seed = 7;
    for (int round = 0; round < 4; round++) {
        free_world(w, round == 0 ? 1.0f : frand(&seed, 0.05f, 1.0f));
        w->restitution = round == 1 ? 1.0f : 0.5f;
        for (int i = 0; i < 120; i++) {
            vec3 p = v3(frand(&seed, -3, 3), frand(&seed, 0.5f, 5), frand(&seed, -3, 3));
            vec3 v = v3_scale(v3(-p.x, 2.5f - p.y, -p.z), frand(&seed, 0.2f, 2.0f)); /* towards the middle */
            phys_add_ball(w, p, v, frand(&seed, 0.05f, 0.3f), frand(&seed, 0.1f, 10.0f));
        }
        double before = kinetic(w);
        for (int s = 0; s < 240; s++) {
            phys_step(w, DT);
            double after = kinetic(w);
            assert_true(after <= before * (1.0 + 1e-5));
            before = after;
        }
    }
    free(w);
}

static void test_floor_restitution(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    /* without gravity the normal speed after the bounce is exactly e times the speed before */
    phys_init(w, &(phys_desc){ .restitution = 0.5f });
    w->gravity = v3(0.0f, 0.0f, 0.0f);
    phys_add_ball(w, v3(0.0f, 1.0f, 0.0f), v3(1.0f, -5.0f, 0.0f), 0.1f, 1.0f);
    for (int i = 0; i < 30; i++)
        phys_step(w, DT);
    assert_float_equal(w->balls[0].v.y / 5.0f, 0.5f, 1e-5);
    assert_float_equal(w->balls[0].v.x, 1.0f, 1e-6); /* no friction: tangent untouched */
    double e_ratio = (0.5 * w->balls[0].v.y * w->balls[0].v.y) / (0.5 * 25.0);
    assert_float_equal(e_ratio, 0.25, 1e-5);

    /* under gravity the apex after the bounce is at e^2 of the drop height */
    phys_init(w, &(phys_desc){ .restitution = 0.7f });
    phys_add_ball(w, v3(0.0f, 3.1f, 0.0f), v3(0.0f, 0.0f, 0.0f), 0.1f, 1.0f);
    float apex = 0.0f;
    int bounced = 0;
    for (int i = 0; i < 150; i++) {
        phys_step(w, DT);
        if (w->balls[0].v.y > 0.0f)
            bounced = 1;
        if (bounced)
            apex = m_max(apex, w->balls[0].p.y - 0.1f);
    }
    assert_true(bounced);
    assert_float_equal(apex / 3.0f, 0.49f, 0.49f * 0.02f);
    free(w);
}

static void test_no_tunnelling_floor(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, &(phys_desc){ .restitution = 0.5f });
    w->gravity = v3(0.0f, 0.0f, 0.0f);
    phys_add_ball(w, v3(0.0f, 1.0f, 0.0f), v3(0.0f, -200.0f, 0.0f), 0.05f, 1.0f);
    phys_step(w, DT);
    const phys_ball *b = &w->balls[0];
    /* it reaches the floor after 0.95 of its 3.33 travel and goes back up at e x 200 */
    float expect = 0.05f + 0.5f * (200.0f * DT - 0.95f);
    assert_true(b->v.y > 0.0f);
    assert_float_equal(b->p.y, expect, 0.05f);
    assert_true(w->last_substeps > 1);
    free(w);
}

static void test_no_tunnelling_ball(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    /* a heavy target: the bullet must come back */
    free_world(w, 0.8f);
    phys_add_ball(w, v3(-1.5f, 5.0f, 0.0f), v3(200.0f, 0.0f, 0.0f), 0.05f, 1.0f);
    phys_add_ball(w, v3(0.0f, 5.0f, 0.0f), v3(0.0f, 0.0f, 0.0f), 0.05f, 1000.0f);
    phys_step(w, DT);
    assert_true(w->balls[0].v.x < 0.0f);
    assert_true(w->balls[0].p.x < w->balls[1].p.x);
    /* an equal target: the order along x is kept and the target takes most of the speed */
    free_world(w, 0.8f);
    phys_add_ball(w, v3(-1.5f, 5.0f, 0.0f), v3(200.0f, 0.0f, 0.0f), 0.05f, 1.0f);
    phys_add_ball(w, v3(0.0f, 5.0f, 0.0f), v3(0.0f, 0.0f, 0.0f), 0.05f, 1.0f);
    phys_step(w, DT);
    assert_true(w->balls[0].p.x < w->balls[1].p.x);
    assert_float_equal(w->balls[1].v.x, 0.9f * 200.0f, 0.01f);
    free(w);
}

static void test_no_tunnelling_cylinder(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, NULL);
    w->gravity = v3(0.0f, 0.0f, 0.0f);
    phys_add_cyl(w, v3(0.0f, 0.0f, 0.0f), 0.1f, 2.0f, 0.25f);
    phys_add_ball(w, v3(-2.0f, 1.0f, 0.0f), v3(200.0f, 0.0f, 0.0f), 0.05f, 1.0f); /* side */
    phys_add_ball(w, v3(0.0f, 4.5f, 0.0f), v3(0.0f, -200.0f, 0.0f), 0.05f, 1.0f); /* cap */
    phys_step(w, DT);
    assert_true(w->balls[0].v.x < 0.0f && w->balls[0].p.x < -0.15f);
    assert_float_equal(w->balls[0].v.x, -0.6f * 200.0f, 0.01f);
    assert_true(w->balls[1].v.y > 0.0f && w->balls[1].p.y > 2.3f);
    free(w);
}

static void test_cylinder_side_reflects_radial_velocity(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, &(phys_desc){ .restitution = 1.0f });
    w->gravity = v3(0.0f, 0.0f, 0.0f);
    phys_add_cyl(w, v3(0.0f, 0.0f, 0.0f), 0.3f, 2.0f, 0.0f);
    phys_add_ball(w, v3(-1.0f, 1.0f, -1.0f), v3(1.0f, 0.0f, 1.0f), 0.1f, 1.0f);
    for (int i = 0; i < 120; i++)
        phys_step(w, DT);
    /* head-on at 45 degrees towards the axis: the radial velocity reverses */
    assert_float_equal(w->balls[0].v.x, -1.0f, 1e-4);
    assert_float_equal(w->balls[0].v.z, -1.0f, 1e-4);
    float rho = m_sqrt(w->balls[0].p.x * w->balls[0].p.x + w->balls[0].p.z * w->balls[0].p.z);
    assert_true(rho > 0.4f - 1e-4f);
    free(w);
}

static void test_resting_balls_stay(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, &(phys_desc){ .friction = 0.3f });
    for (int i = 0; i < 16; i++) {
        float r = 0.05f + 0.02f * (float)i;
        phys_add_ball(w, v3(1.0f * (float)i, r, 0.5f * (float)(i % 3)), v3(0.0f, 0.0f, 0.0f), r, 0.5f + (float)i);
    }
    /* two touching balls side by side, and a ball on a flat cylinder top */
    phys_add_ball(w, v3(-2.0f, 0.1f, 0.0f), v3(0.0f, 0.0f, 0.0f), 0.1f, 1.0f);
    phys_add_ball(w, v3(-2.2f, 0.1f, 0.0f), v3(0.0f, 0.0f, 0.0f), 0.1f, 1.0f);
    phys_add_cyl(w, v3(-5.0f, 0.0f, 0.0f), 0.5f, 1.0f, 0.0f);
    phys_add_ball(w, v3(-5.0f, 1.2f, 0.0f), v3(0.0f, 0.0f, 0.0f), 0.2f, 1.0f);
    double e0 = kinetic(w) + potential(w);
    for (int s = 0; s < 10000; s++) {
        phys_step(w, DT);
        assert_true(kinetic(w) + potential(w) <= e0 + 1e-9);
    }
    for (int i = 0; i < w->nballs - 1; i++) {
        assert_true(w->balls[i].p.y == w->balls[i].r);
        assert_true(w->balls[i].v.x == 0.0f && w->balls[i].v.y == 0.0f && w->balls[i].v.z == 0.0f);
    }
    assert_float_equal(w->balls[16].p.x, -2.0f, 1e-6);
    assert_float_equal(w->balls[18].p.y, 1.2f, 1e-5);
    free(w);
}

static void test_dropped_ball_settles(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, &(phys_desc){ .restitution = 0.6f, .friction = 0.4f });
    phys_add_ball(w, v3(0.0f, 2.0f, 0.0f), v3(2.0f, 0.0f, -1.0f), 0.15f, 1.0f);
    for (int s = 0; s < 1200; s++)
        phys_step(w, DT);
    const phys_ball *b = &w->balls[0];
    assert_true(b->p.y == 0.15f);
    assert_true(b->v.x == 0.0f && b->v.y == 0.0f && b->v.z == 0.0f); /* friction stopped it */
    free(w);
}

/* with e = 1 at the floor a bouncing ball keeps its energy: pushing it out of the floor
 * must not add potential energy on top */
static void test_elastic_bounce_gains_no_energy(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, &(phys_desc){ .restitution = 1.0f });
    phys_add_ball(w, v3(0.0f, 2.0f, 0.0f), v3(0.3f, 0.0f, 0.0f), 0.1f, 1.0f);
    phys_add_ball(w, v3(3.0f, 1.37f, 0.0f), v3(0.0f, -4.1f, 0.0f), 0.07f, 2.0f);
    double e0 = kinetic(w) + potential(w);
    for (int s = 0; s < 5000; s++) {
        phys_step(w, DT);
        assert_true(kinetic(w) + potential(w) <= e0 * (1.0 + 1e-6));
    }
    /* and it is not lost wholesale either */
    assert_true(kinetic(w) + potential(w) > 0.8 * e0);
    free(w);
}

/* the physics scene in small: cylinders grow, then emit balls from their caps */
static void scene_step(phys_world *w, int step, int max_balls)
{
    for (int c = 0; c < w->ncyls; c++) {
        float full = 0.6f + 0.25f * (float)c;
        w->cyls[c].h = full * m_min(1.0f, (float)step / 60.0f);
    }
    if (step >= 60 && step % 2 == 0) {
        for (int c = 0; c < w->ncyls && w->nballs < max_balls; c++) {
            int k = w->nballs;
            const phys_cyl *cy = &w->cyls[c];
            vec3 p = v3(cy->base.x, cy->base.y + cy->h + cy->cap_r + 0.09f, cy->base.z);
            float up = 3.0f + 2.0f * (2.0f - cy->h) + m_sin((float)k * 1.3f);
            vec3 v = v3(2.0f * m_cos((float)k * 0.7f), up, 2.0f * m_sin((float)k * 0.7f));
            phys_add_ball(w, p, v, 0.06f + 0.02f * (float)(k % 3), 1.0f + (float)(k % 4));
        }
    }
    phys_step(w, DT);
}

static void scene_init(phys_world *w)
{
    phys_init(w, &(phys_desc){ .friction = 0.2f });
    for (int c = 0; c < 6; c++) {
        float a = (float)c * (M_TAU_F / 6.0f);
        phys_add_cyl(w, v3(2.0f * m_cos(a), 0.0f, 2.0f * m_sin(a)), 0.12f, 0.0f, 0.2f);
    }
}

static void test_determinism(void **state)
{
    (void)state;
    phys_world *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    memset(a, 0x00, sizeof *a);
    memset(b, 0xa5, sizeof *b); /* nothing may depend on what was there before */
    scene_init(a);
    scene_init(b);
    for (int s = 0; s < 2000; s++) {
        scene_step(a, s, 300);
        scene_step(b, s, 300);
    }
    assert_int_equal(a->nballs, 300);
    assert_memory_equal(a, b, sizeof *a);
    for (int i = 0; i < a->nballs; i++)
        assert_true(finite_f(a->balls[i].p.x) && finite_f(a->balls[i].p.y) && finite_f(a->balls[i].v.y));
    free(a);
    free(b);
}

/* 450 balls dropped inside a ring of posts: they pile up and settle, finite and apart */
static void test_large_pile_is_stable(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    vec3 *prev = calloc(PHYS_MAX_BALLS, sizeof *prev);
    phys_init(w, &(phys_desc){ .friction = 0.5f, .restitution = 0.3f, .ball_restitution = 0.3f });
    for (int c = 0; c < 28; c++) {
        float a = (float)c * (M_TAU_F / 28.0f);
        phys_add_cyl(w, v3(1.3f * m_cos(a), 0.0f, 1.3f * m_sin(a)), 0.12f, 3.0f, 0.12f);
    }
    uint32_t seed = 99;
    for (int i = 0; i < 450; i++) {
        vec3 p = v3(frand(&seed, -0.8f, 0.8f), 0.3f + 0.02f * (float)i, frand(&seed, -0.8f, 0.8f));
        phys_add_ball(w, p, v3(0.0f, 0.0f, 0.0f), 0.1f, frand(&seed, 0.5f, 2.0f));
    }
    double e0 = kinetic(w) + potential(w), pe_settled = 0.0;
    float jitter = 0.0f;
    for (int s = 0; s < 1800; s++) {
        phys_step(w, DT);
        double e = kinetic(w) + potential(w);
        assert_true(e == e && e <= e0 * (1.0 + 1e-6));
        if (s == 1200)
            pe_settled = potential(w);
        for (int i = 0; i < w->nballs; i++) {
            if (s > 1200)
                jitter = m_max(jitter, v3_len(v3_sub(w->balls[i].p, prev[i])));
            prev[i] = w->balls[i].p;
        }
    }
    /* settled: the pile neither sinks nor climbs, and no ball shakes visibly */
    assert_true(potential(w) < pe_settled * 1.01 && potential(w) > pe_settled * 0.99);
    assert_true(jitter < 0.1f * 0.1f);
    float worst = 0.0f;
    for (int i = 0; i < w->nballs; i++) {
        const phys_ball *b = &w->balls[i];
        assert_true(finite_f(b->p.x) && finite_f(b->p.y) && finite_f(b->p.z) && finite_f(b->v.y));
        assert_true(b->p.y >= b->r - 1e-6f);
        assert_true(b->p.x * b->p.x + b->p.z * b->p.z < 1.3f * 1.3f); /* none escaped */
        for (int j = i + 1; j < w->nballs; j++)
            worst = m_max(worst, b->r + w->balls[j].r - v3_len(v3_sub(b->p, w->balls[j].p)));
    }
    assert_true(worst < 0.5f * 0.1f); /* overlaps stay well under a radius */
    free(prev);
    free(w);
}

static void test_add_ball_limits(void **state)
{
    (void)state;
    phys_world *w = malloc(sizeof *w);
    phys_init(w, NULL);
    for (int i = 0; i < PHYS_MAX_BALLS; i++)
        assert_int_equal(phys_add_ball(w, v3((float)i, 1.0f, 0.0f), v3(0, 0, 0), 0.1f, 1.0f), i);
    assert_int_equal(phys_add_ball(w, v3(0, 1, 0), v3(0, 0, 0), 0.1f, 1.0f), -1);
    phys_remove_ball(w, 7);
    assert_int_equal(phys_add_ball(w, v3(0, 1, 0), v3(0, 0, 0), 0.1f, 1.0f), 7);
    for (int i = 0; i < PHYS_MAX_CYLS; i++)
        assert_int_equal(phys_add_cyl(w, v3(0, 0, 0), 0.1f, 1.0f, 0.0f), i);
    assert_int_equal(phys_add_cyl(w, v3(0, 0, 0), 0.1f, 1.0f, 0.0f), -1);
    free(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_momentum_unequal_masses),
        cmocka_unit_test(test_elastic_unequal_masses_formula),
        cmocka_unit_test(test_equal_mass_head_on_exchanges),
        cmocka_unit_test(test_collisions_never_add_kinetic_energy),
        cmocka_unit_test(test_floor_restitution),
        cmocka_unit_test(test_no_tunnelling_floor),
        cmocka_unit_test(test_no_tunnelling_ball),
        cmocka_unit_test(test_no_tunnelling_cylinder),
        cmocka_unit_test(test_cylinder_side_reflects_radial_velocity),
        cmocka_unit_test(test_resting_balls_stay),
        cmocka_unit_test(test_dropped_ball_settles),
        cmocka_unit_test(test_elastic_bounce_gains_no_energy),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_large_pile_is_stable),
        cmocka_unit_test(test_add_ball_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
