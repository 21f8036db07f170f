/* test_watch: every way editors save is seen (rename over, write in place, delete and
 * recreate), a burst is one report, an unchanged save none, an open file is not read
 * half written, and new subdirectories are watched; a changed file that cannot be read
 * is said with the reason, and reported once it can be read (a chmod or touch too). */
#define _DEFAULT_SOURCE
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>
#include "diag.h"
#include "platform/watch.h"

static char dir[64];
static char seen[16][512];
static int nseen;

static void on_change(void *user, const char *path)
{
    (void)user;
    if (nseen < 16)
        snprintf(seen[nseen], sizeof seen[0], "%s", path);
    nseen++;
}

static char said[8][600];
static int nsaid;

static void on_diag(void *user, diag_level level, const char *line)
{
    (void)user, (void)level;
    if (nsaid < 8)
        snprintf(said[nsaid], sizeof said[0], "%s", line);
    nsaid++;
}

static int poll_now(watch *w)
{
    nseen = 0;
    int n = watch_poll(w, on_change, NULL);
    assert_int_equal(n, nseen);
    return n;
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void put_renamed(const char *path, const char *text)
{
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s.tmp", path); /* a scratch name, as editors use */
    put(tmp, text);
    assert_int_equal(rename(tmp, path), 0);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/hl-watch-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void every_save_style(void **state)
{
    (void)state;
    char path[128], sub[128];
    snprintf(path, sizeof path, "%s/a.frag", dir);
    put(path, "one");
    watch *w = watch_open();
    assert_non_null(w);
    assert_true(watch_fd(w) >= 0);
    assert_int_equal(watch_add_dir(w, dir), 0);
    assert_int_equal(poll_now(w), 0);

    put(path, "one"); /* unchanged content: nothing */
    assert_int_equal(poll_now(w), 0);

    put(path, "two"); /* in place */
    assert_int_equal(poll_now(w), 1);
    assert_string_equal(seen[0], path);

    put_renamed(path, "three"); /* temp file + rename: only the target is reported */
    assert_int_equal(poll_now(w), 1);
    assert_string_equal(seen[0], path);

    unlink(path); /* delete: nothing yet (there is nothing to load) */
    assert_int_equal(poll_now(w), 0);
    put(path, "four"); /* recreated with new content */
    assert_int_equal(poll_now(w), 1);
    unlink(path);
    put(path, "four"); /* recreated as it was: no change */
    assert_int_equal(poll_now(w), 0);

    for (int i = 0; i < 200; i++) { /* a burst, mixing styles, is one report of the last */
        char text[32];
        snprintf(text, sizeof text, "burst %d", i);
        if (i % 2)
            put(path, text);
        else
            put_renamed(path, text);
    }
    assert_int_equal(poll_now(w), 1);

    /* a file held open for writing is not read until it is closed */
    FILE *f = fopen(path, "wb");
    fputs("half", f);
    fflush(f);
    assert_int_equal(poll_now(w), 0);
    fputs(" and whole", f);
    fclose(f);
    assert_int_equal(poll_now(w), 1);

    /* our own write, announced, is no change; forgotten, an equal save is reported */
    put(path, "mine");
    watch_set_content(w, path, "mine", 4);
    assert_int_equal(poll_now(w), 0);
    watch_forget(w, path);
    put(path, "mine");
    assert_int_equal(poll_now(w), 1);

    /* a new subdirectory, and a file in it */
    snprintf(sub, sizeof sub, "%s/inc", dir);
    assert_int_equal(mkdir(sub, 0755), 0);
    assert_int_equal(poll_now(w), 0);
    char inner[160];
    snprintf(inner, sizeof inner, "%s/x.glsl", sub);
    put(inner, "float x;");
    assert_int_equal(poll_now(w), 1);
    assert_string_equal(seen[0], inner);
    watch_close(w);
}

static void dir_only_and_current_dir(void **state)
{
    (void)state;
    char sub[128], inner[160], top[128], cwd[512];
    snprintf(sub, sizeof sub, "%s/deep", dir);
    mkdir(sub, 0755);
    snprintf(inner, sizeof inner, "%s/f.txt", sub);
    snprintf(top, sizeof top, "%s/top.ini", dir);
    watch *w = watch_open();
    assert_int_equal(watch_add_dir_only(w, dir), 0);
    put(inner, "x");
    put(top, "y");
    assert_int_equal(poll_now(w), 1);
    assert_string_equal(seen[0], top);
    watch_close(w);

    /* "" is the current directory, and paths come back without a prefix */
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0);
    w = watch_open();
    assert_int_equal(watch_add_dir_only(w, ""), 0);
    put("top.ini", "z");
    assert_int_equal(poll_now(w), 1);
    assert_string_equal(seen[0], "top.ini");
    watch_close(w);
    assert_int_equal(chdir(cwd), 0);
}

/* one message, "path: error: cannot read: why", from the last poll */
static void said_unreadable(const char *path, const char *why)
{
    char want[600];
    snprintf(want, sizeof want, "%s: error: cannot read: %s", path, why);
    assert_int_equal(nsaid, 1);
    assert_string_equal(said[0], want);
}

static void unreadable_is_said(void **state)
{
    (void)state;
    char path[128], tmp[160], target[128];
    snprintf(path, sizeof path, "%s/u.frag", dir);
    snprintf(tmp, sizeof tmp, "%s/u.frag.tmp", dir);
    snprintf(target, sizeof target, "%s.target", dir); /* outside the watched directory */
    put(path, "same");
    watch *w = watch_open();
    assert_int_equal(watch_add_dir(w, dir), 0);
    diag_set_sink(on_diag, NULL);

    /* a dangling symbolic link renamed over it */
    nsaid = 0;
    assert_int_equal(symlink(target, tmp), 0);
    assert_int_equal(rename(tmp, path), 0);
    assert_int_equal(poll_now(w), 0);
    said_unreadable(path, "No such file or directory");
    /* its target appears with the content the file had: touching the link (IN_ATTRIB) reports
     * it, since the last change was never read; once only */
    put(target, "same");
    nsaid = 0;
    assert_int_equal(utimensat(AT_FDCWD, path, NULL, AT_SYMLINK_NOFOLLOW), 0);
    assert_int_equal(poll_now(w), 1);
    assert_string_equal(seen[0], path);
    assert_int_equal(utimensat(AT_FDCWD, path, NULL, AT_SYMLINK_NOFOLLOW), 0);
    assert_int_equal(poll_now(w), 0); /* a touch that changes nothing */
    assert_int_equal(nsaid, 0);

    /* a directory in its place, then the file again as it was */
    assert_int_equal(unlink(path), 0);
    assert_int_equal(mkdir(path, 0755), 0);
    assert_int_equal(poll_now(w), 0);
    said_unreadable(path, "Is a directory");
    assert_int_equal(rmdir(path), 0);
    nsaid = 0;
    put(path, "same");
    assert_int_equal(poll_now(w), 1);
    assert_int_equal(nsaid, 0);

    /* a plain delete says nothing: there is nothing to load */
    assert_int_equal(unlink(path), 0);
    assert_int_equal(poll_now(w), 0);
    assert_int_equal(nsaid, 0);
    put(path, "same");
    assert_int_equal(poll_now(w), 0);

    if (geteuid() == 0) {
        print_message("chmod 000 skipped: running as root, whom permissions do not stop from reading\n");
    } else {
        assert_int_equal(chmod(path, 0), 0);
        assert_int_equal(poll_now(w), 0);
        said_unreadable(path, "Permission denied");
        nsaid = 0;
        assert_int_equal(chmod(path, 0644), 0);
        assert_int_equal(poll_now(w), 1); /* unchanged, but unreadable before */
        assert_int_equal(nsaid, 0);
    }
    diag_set_sink(NULL, NULL);
    unlink(target);
    watch_close(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_save_style),
        cmocka_unit_test(dir_only_and_current_dir),
        cmocka_unit_test(unreadable_is_said),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
