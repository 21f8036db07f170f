/* test_undo: gestures merge into one entry, undo/redo walk the history, a new edit
 * drops the redo branch, and the oldest entries fall off past UNDO_MAX. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>
#include "live/undo.h"

static undo_entry edit(int scene, int param, float before, float after)
{
    undo_entry e = { .scene = scene, .param = param };
    e.before[0] = before;
    e.after[0] = after;
    return e;
}

static undo_stack u; /* too large for a test's stack frame */

static void gesture_merges(void **state)
{
    (void)state;
    undo_clear(&u);
    undo_begin_gesture(&u);
    for (int i = 1; i <= 50; i++) {
        undo_entry e = edit(0, 3, (float)(i - 1), (float)i);
        undo_record(&u, &e);
    }
    undo_end_gesture(&u);
    assert_int_equal(u.count, 1);
    undo_entry got;
    assert_true(undo_undo(&u, &got));
    assert_true(got.before[0] == 0.0f && got.after[0] == 50.0f);
    assert_false(undo_undo(&u, &got));
    assert_true(undo_redo(&u, &got));
    assert_true(got.after[0] == 50.0f);
    assert_false(undo_redo(&u, &got));
}

static void separate_edits_and_params(void **state)
{
    (void)state;
    undo_clear(&u);
    undo_entry a = edit(0, 1, 0, 1), b = edit(0, 1, 1, 2), c = edit(1, 1, 5, 6);
    undo_record(&u, &a); /* outside a gesture: one entry each */
    undo_record(&u, &b);
    undo_begin_gesture(&u);
    undo_record(&u, &c);
    undo_entry d = edit(0, 2, 7, 8); /* another parameter inside the gesture */
    undo_record(&u, &d);
    undo_end_gesture(&u);
    assert_int_equal(u.count, 4);
    undo_entry got;
    assert_true(undo_undo(&u, &got) && got.param == 2);
    assert_true(undo_undo(&u, &got) && got.scene == 1);
    /* a new edit drops the redo branch */
    undo_entry e = edit(2, 0, 0, 9);
    undo_record(&u, &e);
    assert_int_equal(u.count, 3);
    assert_false(undo_redo(&u, &got));
    /* an edit that changes nothing records nothing */
    undo_entry z = edit(2, 0, 9, 9);
    undo_record(&u, &z);
    assert_int_equal(u.count, 3);
    /* a drag back to its start leaves nothing */
    undo_begin_gesture(&u);
    undo_entry g1 = edit(3, 0, 1, 2), g2 = edit(3, 0, 2, 1);
    undo_record(&u, &g1);
    undo_record(&u, &g2);
    undo_end_gesture(&u);
    assert_int_equal(u.count, 3);
}

static void keys_are_distinct(void **state)
{
    (void)state;
    undo_clear(&u);
    undo_begin_gesture(&u);
    undo_entry a = edit(0, 0, 0, 1), b = edit(0, 0, 1, 2);
    a.has_key = b.has_key = 1;
    a.key_time = 1.0f;
    b.key_time = 2.0f;
    undo_record(&u, &a);
    undo_record(&u, &b);
    undo_end_gesture(&u);
    assert_int_equal(u.count, 2);
}

static void oldest_fall_off(void **state)
{
    (void)state;
    undo_clear(&u);
    for (int i = 0; i < UNDO_MAX + 10; i++) {
        undo_entry e = edit(0, 0, (float)i, (float)i + 1);
        undo_record(&u, &e);
    }
    assert_int_equal(u.count, UNDO_MAX);
    undo_entry got;
    int n = 0;
    float last = 0;
    while (undo_undo(&u, &got))
        n++, last = got.before[0];
    assert_int_equal(n, UNDO_MAX);
    assert_true(last == 10.0f); /* entries 0..9 fell off */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gesture_merges), cmocka_unit_test(separate_edits_and_params),
        cmocka_unit_test(keys_are_distinct), cmocka_unit_test(oldest_fall_off),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
