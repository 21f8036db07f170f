/* diag_msgs.h: for the parser tests, a diag sink that records every message, the cmocka
 * setup and teardown that install it, and questions about what it recorded. Included
 * once per test program, after <cmocka.h>. */
#ifndef HL_TEST_DIAG_MSGS_H
#define HL_TEST_DIAG_MSGS_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"

#define DATA "tests/data/"

#define MAX_MSGS 256
static struct { diag_level level; char text[1024]; } msgs[MAX_MSGS];
static int nmsgs;

static void record(void *user, diag_level level, const char *line)
{
    (void)user;
    if (nmsgs < MAX_MSGS) {
        msgs[nmsgs].level = level;
        snprintf(msgs[nmsgs].text, sizeof msgs[nmsgs].text, "%s", line);
    }
    nmsgs++;
}

static inline int setup(void **state)
{
    (void)state;
    nmsgs = 0;
    diag_set_sink(record, NULL);
    return 0;
}

static inline int teardown(void **state)
{
    (void)state;
    diag_set_sink(NULL, NULL);
    return 0;
}

/* the line a message names ("path:LINE:" or "path:LINE:COL:"), 0 if none or another path */
static inline int msg_line(int i, const char *path)
{
    size_t n = strlen(path);
    if (strncmp(msgs[i].text, path, n) != 0 || msgs[i].text[n] != ':')
        return 0;
    return atoi(msgs[i].text + n + 1);
}

static inline int count_level(diag_level level)
{
    int c = 0;
    for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
        c += msgs[i].level == level;
    return c;
}

/* a message of that level, path and line, holding text */
static inline int has_msg(diag_level level, const char *path, int line, const char *text)
{
    for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
        if (msgs[i].level == level && msg_line(i, path) == line && strstr(msgs[i].text, text))
            return 1;
    return 0;
}

static inline void dump_msgs(void)
{
    for (int i = 0; i < nmsgs && i < MAX_MSGS; i++)
        print_message("  %s\n", msgs[i].text);
}

/* a file of tests/data as text (NUL-terminated; the buffer is reused by the next call) */
static inline char *read_data(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        fail_msg("cannot open %s (run the tests from the repository root)", path);
    static char buf[1 << 16];
    *len = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[*len] = '\0';
    return buf;
}

#endif
