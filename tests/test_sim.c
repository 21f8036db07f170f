/* test_sim: seeking (forward, back, at random, by time) gives the bytes that playing
 * gives, checkpoints bound the cost of a seek, and invalidation re-simulates. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "physics.h"
#include "sim.h"

/* a cheap state where every step depends on all earlier ones and on its index */
typedef struct toy {
    uint32_t h;
    float x, v;
    int last_index;
} toy;

typedef struct toy_user {
    int steps_run;
    int inits_run;
    uint32_t salt;       /* an input the caller may change, for invalidation */
    int salt_from;       /* ...applied from this step on */
} toy_user;

static void toy_init(void *state, void *user)
{
    toy *t = state;
    toy_user *u = user;
    u->inits_run++;
    t->h = 2166136261u;
    t->x = 1.0f;
    t->last_index = -1;
}

static void toy_step(void *state, int index, void *user)
{
    toy *t = state;
    toy_user *u = user;
    u->steps_run++;
    uint32_t in = (uint32_t)index ^ (index >= u->salt_from ? u->salt : 0u);
    t->h = (t->h ^ in) * 16777619u;
    t->v += 0.01f * t->x - 0.001f * (float)(t->h & 255);
    t->x += t->v * 0.01f;
    t->last_index = index;
}

static toy play_to(int n, uint32_t salt, int salt_from)
{
    toy t;
    toy_user u = { .salt = salt, .salt_from = salt_from };
    memset(&t, 0, sizeof t);
    toy_init(&t, &u);
    for (int i = 0; i < n; i++)
        toy_step(&t, i, &u);
    return t;
}

static sim *toy_sim(toy_user *u, int max_steps, int k)
{
    return sim_create(&(sim_desc){ .state_size = sizeof(toy), .init = toy_init, .step = toy_step,
                                   .user = u, .max_steps = max_steps, .checkpoint_every = k });
}

static void test_seek_matches_play(void **state)
{
    (void)state;
    toy_user u = { 0 };
    sim *s = toy_sim(&u, 1000, 16);
    assert_non_null(s);
    int order[] = { 0, 5, 5, 6, 100, 17, 16, 15, 999, 1000, 1000, 3, 512, 511, 513, 64, 0, 700 };
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
        toy want = play_to(order[i], 0, 0);
        const toy *got = sim_seek(s, order[i]);
        assert_memory_equal(got, &want, sizeof want);
        assert_int_equal(sim_current_step(s), order[i]);
    }
    /* clamped at both ends */
    toy last = play_to(1000, 0, 0);
    assert_memory_equal(sim_seek(s, 5000), &last, sizeof last);
    toy first = play_to(0, 0, 0);
    assert_memory_equal(sim_seek(s, -3), &first, sizeof first);
    sim_destroy(s);
}

static void test_seek_cost_is_bounded(void **state)
{
    (void)state;
    toy_user u = { 0 };
    const int k = 20;
    sim *s = toy_sim(&u, 2000, k);
    sim_seek(s, 2000);
    assert_int_equal(u.steps_run, 2000);
    /* every checkpoint was recorded on the way: a seek back costs under K steps */
    uint32_t seed = 1;
    for (int i = 0; i < 200; i++) {
        seed = seed * 1664525u + 1013904223u;
        int target = (int)(seed >> 8) % 2001;
        int before = u.steps_run;
        sim_seek(s, target);
        assert_true(u.steps_run - before < k);
    }
    /* playing forward frame by frame costs at most one step per frame (a recorded
     * checkpoint is copied instead of stepping onto it) */
    sim_seek(s, 100);
    int before = u.steps_run;
    for (int f = 101; f <= 300; f++) {
        int b = u.steps_run;
        sim_seek(s, f);
        assert_true(u.steps_run - b == (f % k == 0 ? 0 : 1));
    }
    assert_int_equal(u.steps_run - before, 200 - 200 / k);
    /* a jump forward past recorded checkpoints starts from the latest one */
    sim_seek(s, 10);
    before = u.steps_run;
    sim_seek(s, 1500);
    assert_true(u.steps_run - before < k);
    assert_int_equal(u.inits_run, 1);
    sim_destroy(s);
}

static void test_invalidate(void **state)
{
    (void)state;
    toy_user u = { 0 };
    sim *s = toy_sim(&u, 500, 32);
    sim_seek(s, 400);
    assert_int_equal(sim_recorded(s), 384); /* checkpoints every 32 steps */
    assert_int_equal(sim_cost(s, 400), 0);
    assert_int_equal(sim_cost(s, 410), 10);  /* on from the working state */
    assert_int_equal(sim_cost(s, 100), 4);   /* from the checkpoint at 96 */
    /* the input changes from step 250 on */
    u.salt = 0xdeadbeefu;
    u.salt_from = 250;
    sim_invalidate(s, 250);
    assert_int_equal(sim_recorded(s), 224); /* what precedes 250 stays */
    assert_int_equal(sim_cost(s, 400), 400 - 224);
    toy want = play_to(400, u.salt, 250);
    assert_memory_equal(sim_seek(s, 400), &want, sizeof want);
    toy early = play_to(240, u.salt, 250);
    assert_memory_equal(sim_seek(s, 240), &early, sizeof early);
    /* everything: init runs again */
    int inits = u.inits_run;
    u.salt_from = 0;
    sim_invalidate(s, -1);
    assert_int_equal(sim_recorded(s), -1);
    assert_int_equal(sim_cost(s, 77), 77);
    toy all = play_to(77, u.salt, 0);
    assert_memory_equal(sim_seek(s, 77), &all, sizeof all);
    assert_int_equal(u.inits_run, inits + 1);
    sim_destroy(s);
}

static void test_step_of_time(void **state)
{
    (void)state;
    toy_user u = { 0 };
    sim *s = sim_create(&(sim_desc){ .state_size = sizeof(toy), .step = toy_step, .user = &u,
                                     .max_steps = 400000, .dt = 1.0f / 60.0f });
    assert_non_null(s);
    /* frame k at 60 fps, as a float time, maps to step k for an hour of frames */
    for (int k = 0; k <= 216000; k++) {
        float t = (float)k / 60.0f;
        assert_int_equal(sim_step_of_time(s, t), k);
        float t2 = (float)k * (1.0f / 60.0f);
        assert_int_equal(sim_step_of_time(s, t2), k);
    }
    /* halfway between frames floors */
    assert_int_equal(sim_step_of_time(s, 10.5f / 60.0f), 10);
    assert_int_equal(sim_step_of_time(s, -1.0f), 0);
    assert_int_equal(sim_step_of_time(s, 1e9f), 400000);
    float nan = 0.0f / 0.0f;
    assert_int_equal(sim_step_of_time(s, nan), 0);
    sim_destroy(s);
}

static void test_create_rejects_bad_desc(void **state)
{
    (void)state;
    assert_null(sim_create(NULL));
    assert_null(sim_create(&(sim_desc){ .state_size = 4, .max_steps = 10 })); /* no step */
    assert_null(sim_create(&(sim_desc){ .state_size = 0, .step = toy_step, .max_steps = 10 }));
    assert_null(sim_create(&(sim_desc){ .state_size = 4, .step = toy_step, .max_steps = 0 }));
    assert_null(sim_create(&(sim_desc){ .state_size = (size_t)-1 / 2, .step = toy_step, .max_steps = 10 }));
}

/* the physics scene as a sim state: cylinders grow, then emit 300 balls */
static void phys_scene_init(void *state, void *user)
{
    (void)user;
    phys_world *w = state;
    phys_init(w, &(phys_desc){ .friction = 0.2f });
    for (int c = 0; c < 6; c++) {
        float a = (float)c * (M_TAU_F / 6.0f);
        phys_add_cyl(w, v3(2.0f * m_cos(a), 0.0f, 2.0f * m_sin(a)), 0.12f, 0.0f, 0.2f);
    }
}

static void phys_scene_step(void *state, int step, void *user)
{
    (void)user;
    phys_world *w = state;
    for (int c = 0; c < w->ncyls; c++)
        w->cyls[c].h = (0.6f + 0.25f * (float)c) * m_min(1.0f, (float)step / 60.0f);
    if (step >= 60 && step % 2 == 0) {
        for (int c = 0; c < w->ncyls && w->nballs < 300; c++) {
            const phys_cyl *cy = &w->cyls[c];
            int k = w->nballs;
            vec3 p = v3(cy->base.x, cy->base.y + cy->h + cy->cap_r + 0.09f, cy->base.z);
            float up = 3.0f + 2.0f * (2.0f - cy->h) + m_sin((float)k * 1.3f);
            phys_add_ball(w, p, v3(2.0f * m_cos((float)k * 0.7f), up, 2.0f * m_sin((float)k * 0.7f)),
                          0.06f + 0.02f * (float)(k % 3), 1.0f + (float)(k % 4));
        }
    }
    phys_step(w, 1.0f / 60.0f);
}

static void test_physics_seek_matches_play(void **state)
{
    (void)state;
    enum { STEPS = 2000, KEEP = 24 };
    int targets[KEEP];
    uint32_t seed = 12345;
    for (int i = 0; i < KEEP; i++) {
        seed = seed * 1664525u + 1013904223u;
        targets[i] = (int)(seed >> 8) % (STEPS + 1);
    }
    targets[0] = 0;
    targets[1] = STEPS;
    targets[2] = 61;
    phys_world *kept = malloc(sizeof(phys_world) * KEEP);
    phys_world *w = malloc(sizeof *w);
    memset(w, 0, sizeof *w);
    phys_scene_init(w, NULL);
    for (int n = 0; n <= STEPS; n++) {
        for (int i = 0; i < KEEP; i++)
            if (targets[i] == n)
                memcpy(&kept[i], w, sizeof *w);
        if (n < STEPS)
            phys_scene_step(w, n, NULL);
    }
    assert_int_equal(w->nballs, 300);

    sim *s = sim_create(&(sim_desc){ .state_size = sizeof(phys_world), .init = phys_scene_init,
                                     .step = phys_scene_step, .max_steps = STEPS, .checkpoint_every = 30 });
    assert_non_null(s);
    /* straight jumps in random order (back and forth) */
    for (int i = KEEP - 1; i >= 0; i--)
        assert_memory_equal(sim_seek(s, targets[i]), &kept[i], sizeof(phys_world));
    /* forward frame by frame from a checkpoint boundary, and by time */
    sim_seek(s, 0);
    for (int f = 1; f <= STEPS; f++)
        sim_seek(s, f);
    assert_memory_equal(sim_seek(s, STEPS), &kept[1], sizeof(phys_world));
    assert_memory_equal(sim_seek_time(s, 61.0f / 60.0f), &kept[2], sizeof(phys_world));
    for (int i = 3; i < KEEP; i++)
        assert_memory_equal(sim_seek_time(s, (float)targets[i] / 60.0f), &kept[i], sizeof(phys_world));
    sim_destroy(s);
    free(w);
    free(kept);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seek_matches_play),
        cmocka_unit_test(test_seek_cost_is_bounded),
        cmocka_unit_test(test_invalidate),
        cmocka_unit_test(test_step_of_time),
        cmocka_unit_test(test_create_rejects_bad_desc),
        cmocka_unit_test(test_physics_seek_matches_play),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
