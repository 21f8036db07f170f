/* test_timeline: the playhead rules: speed, end stop, loop wrap, frame steps on the
 * grid, loop the scene under the playhead, in/out points and scene jumps. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <cmocka.h>
#include "live/timeline.h"

static project_scene scenes[3] = { { .name = "a", .start = 0, .length = 10, .line = 1 },
                                   { .name = "b", .start = 10, .length = 5, .line = 2 },
                                   { .name = "c", .start = 15, .length = 20, .line = 3 } };
static project proj = { .name = "p", .scenes = scenes, .count = 3, .length = 35 };

static void advance_speed_and_end(void **state)
{
    (void)state;
    timeline tl;
    timeline_init(&tl, 35);
    timeline_advance(&tl, 1.0);
    assert_true(tl.t == 0.0); /* paused */
    timeline_toggle_play(&tl);
    timeline_set_speed(&tl, 2.0);
    timeline_advance(&tl, 1.5);
    assert_true(fabs(tl.t - 3.0) < 1e-12);
    timeline_set_speed(&tl, 100.0);
    assert_true(tl.speed == 4.0);
    timeline_set_speed(&tl, 0.01);
    assert_true(tl.speed == 0.25);
    timeline_set_speed(&tl, 1.0);
    timeline_advance(&tl, 100.0);
    assert_true(tl.t == 35.0);
    assert_false(tl.playing);
    timeline_toggle_play(&tl); /* from the end: starts over */
    assert_true(tl.playing && tl.t == 0.0);
}

static void loop_wraps(void **state)
{
    (void)state;
    timeline tl;
    timeline_init(&tl, 35);
    timeline_seek(&tl, 12.0);
    timeline_loop_scene(&tl, &proj);
    assert_true(tl.loop_on && tl.loop_in == 10.0 && tl.loop_out == 15.0);
    timeline_toggle_play(&tl);
    for (int i = 0; i < 1000; i++) {
        timeline_advance(&tl, 0.37);
        assert_true(tl.t >= 10.0 && tl.t < 15.0);
    }
    /* total played time 370 s from 12: position is 10 + (2 + 370) mod 5 */
    assert_true(fabs(tl.t - (10.0 + fmod(2.0 + 370.0, 5.0))) < 1e-6);
    timeline_loop_scene(&tl, &proj); /* toggles off */
    assert_false(tl.loop_on);
    timeline_loop_scene(&tl, &proj);
    timeline_clear_loop(&tl);
    assert_false(tl.loop_on);
}

static void in_out_points(void **state)
{
    (void)state;
    timeline tl;
    timeline_init(&tl, 35);
    timeline_seek(&tl, 4.0);
    timeline_set_in(&tl);
    assert_true(tl.loop_on && tl.loop_in == 4.0 && tl.loop_out == 35.0);
    timeline_seek(&tl, 6.5);
    timeline_set_out(&tl);
    assert_true(tl.loop_on && tl.loop_in == 4.0 && tl.loop_out == 6.5);
    /* an out before the in: the range starts at 0 */
    timeline_seek(&tl, 2.0);
    timeline_set_out(&tl);
    assert_true(tl.loop_on && tl.loop_in == 0.0 && tl.loop_out == 2.0);
    /* an in at the very end leaves no range */
    timeline_clear_loop(&tl);
    timeline_seek(&tl, 35.0);
    timeline_set_in(&tl);
    assert_false(tl.loop_on);
}

static void steps_are_frames(void **state)
{
    (void)state;
    timeline tl;
    timeline_init(&tl, 35);
    timeline_toggle_play(&tl);
    timeline_seek(&tl, 1.0 + 0.3 / 60.0); /* between frames 60 and 61 */
    timeline_step(&tl, 1);
    assert_false(tl.playing);
    assert_true(tl.t == 61.0 / 60.0);
    timeline_step(&tl, -2);
    assert_true(tl.t == 59.0 / 60.0);
    assert_true(timeline_frame(&tl) == 59.0);
    timeline_seek(&tl, 0);
    timeline_step(&tl, -1);
    assert_true(tl.t == 0.0);
    timeline_seek(&tl, 1e9);
    assert_true(tl.t == 35.0);
    /* a seek is exact, not snapped */
    timeline_seek(&tl, 3.14159);
    assert_true(tl.t == 3.14159);
}

static void key_jumps(void **state)
{
    (void)state;
    timeline tl;
    timeline_init(&tl, 35);
    track_key keys[3] = { { .time = 1.0f }, { .time = 2.5f }, { .time = 4.0f } };
    param p = { .keys = keys, .nkeys = 3 };
    timeline_jump_key(&tl, &p, 10.0, +1); /* the keys of a scene that starts at 10 s */
    assert_true(tl.t == 11.0);
    timeline_jump_key(&tl, &p, 10.0, +1);
    assert_true(tl.t == 12.5);
    timeline_jump_key(&tl, &p, 10.0, +1);
    assert_true(tl.t == 14.0);
    timeline_jump_key(&tl, &p, 10.0, +1); /* none after the last: stays */
    assert_true(tl.t == 14.0);
    timeline_jump_key(&tl, &p, 10.0, -1);
    assert_true(tl.t == 12.5);
    timeline_seek(&tl, 12.5 + 0.004); /* within half a frame of a key: that key is passed */
    timeline_jump_key(&tl, &p, 10.0, -1);
    assert_true(tl.t == 11.0);
    timeline_jump_key(&tl, &p, 10.0, -1); /* none before the first: stays */
    assert_true(tl.t == 11.0);
    param constant = { 0 };
    timeline_jump_key(&tl, &constant, 10.0, +1); /* no keys: stays */
    timeline_jump_key(&tl, NULL, 10.0, +1);
    assert_true(tl.t == 11.0);
}

static void scene_jumps(void **state)
{
    (void)state;
    timeline tl;
    timeline_init(&tl, 35);
    timeline_seek(&tl, 3.0);
    timeline_jump_scene(&tl, &proj, +1);
    assert_true(tl.t == 10.0);
    timeline_jump_scene(&tl, &proj, +1);
    assert_true(tl.t == 15.0);
    timeline_jump_scene(&tl, &proj, +1);
    assert_true(tl.t == 35.0);
    timeline_jump_scene(&tl, &proj, -1); /* at the end: start of the last scene */
    assert_true(tl.t == 15.0);
    timeline_jump_scene(&tl, &proj, -1); /* already at a start: the previous scene */
    assert_true(tl.t == 10.0);
    timeline_seek(&tl, 12.0);
    timeline_jump_scene(&tl, &proj, -1);
    assert_true(tl.t == 10.0);
    timeline_seek(&tl, 0.0);
    timeline_jump_scene(&tl, &proj, -1);
    assert_true(tl.t == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(advance_speed_and_end), cmocka_unit_test(loop_wraps), cmocka_unit_test(in_out_points),
        cmocka_unit_test(steps_are_frames), cmocka_unit_test(scene_jumps), cmocka_unit_test(key_jumps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
