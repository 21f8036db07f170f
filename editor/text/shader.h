/* shader: GLSL source assembly for the editor. Expands #include with #line
 * directives, remembers which file every line came from, and turns the info logs
 * of GL compilers (Mesa, NVIDIA, AMD/glslang) into gcc-style messages. Text only. */
#ifndef HL_SHADER_H
#define HL_SHADER_H

#include <stddef.h>
#include "diag.h"
#include "read.h"


#define SHADER_INCLUDE_DEPTH_MAX 16
/* Mesa reports source string 0 for semantic errors whatever #line said, so the
 * line number alone must name the file: line n of files[i] is numbered
 * (i + 1) * SHADER_LINE_BASE + n, and "#line" carries both that and i. */
#define SHADER_LINE_BASE 100000
#define SHADER_TEXT_MAX (8 << 20) /* expanded size; stops include bombs */

/* shader_loc.file: an index into files[], or one of these */
enum { SHADER_FILE_GENERATED = -1, SHADER_FILE_PRELUDE = -2 };

typedef struct shader_loc {
    int file;
    int line;
} shader_loc;

typedef struct shader_src {
    char *text;        /* expanded source, NUL-terminated: hand it to glShaderSource */
    size_t len;
    char **files;      /* every file that took part, normalised, no duplicates; [0] is the root */
    int file_count;
    shader_loc *lines; /* lines[i]: where line i + 1 of text came from (directives: GENERATED) */
    int line_count;
    int line_bias;     /* 1 where "#line N" numbers its own line (desktop GLSL < 3.30) */
    /* the reloader's, kept beside the last good sources: the files that a later build
     * which failed looked for or read (missing ones too), since a fix may come in any
     * of them (an include that appears, a cycle broken in the included file) */
    char **waiting;
    int waiting_count;
} shader_src;

/* Reads `path`, replaces each `#include "file"` line (relative to the including
 * file's directory) or `#include <file>` (relative to the root shader's directory)
 * by that file's text, recursively, and puts `prelude` first. A `#version` line
 * goes to line 1: the prelude's if it has one, otherwise the root file's; any other
 * #version line becomes blank (a warning if it differs). Includes inside block
 * comments are left alone; #if does not hide them; no #pragma once (use #ifndef
 * guards); a #line of the user's own defeats the mapping. A NUL byte is an error at its
 * line (a compiler would take the text to end there). Errors go through diag with the
 * includer's file:line; then out is left zeroed and the result is non-zero. */
int shader_expand(shader_src *out, const char *path, const char *prelude, hl_read_fn read, void *user);
/* shader_expand, and whatever its result, every file it looked for or read (normalised,
 * no duplicates, the missing ones too) is put in looked->waiting (any waiting list there
 * before is freed; looked's other fields are left alone): what a failed build waits on. */
int shader_expand_looked(shader_src *out, shader_src *looked, const char *path, const char *prelude,
                         hl_read_fn read, void *user);
void shader_src_free(shader_src *s);

/* 1 if `path` (normalised the same way) is one of s->files or s->waiting: the reloader's test. */
int shader_src_uses(const shader_src *s, const char *path);

/* Maps a (source string, line) pair from a compiler log to the user's file and
 * line. Returns the path ("<prelude>" for the prelude) and sets *src_line (0 if
 * the line is unknown), or NULL if the pair names nothing in s. */
const char *shader_src_map(const shader_src *s, int string, int line, int *src_line);

typedef struct shader_log_entry {
    int string;         /* source-string number, -1 if the line named none */
    int line;           /* 0 if none */
    int col;            /* 0 if none */
    diag_level level;   /* ERROR, WARNING, or NOTE for summaries and lines not understood */
    int preprocessor;   /* Mesa's "preprocessor error": its line is off by one before GLSL 3.30 */
    char message[256];  /* truncated if longer */
} shader_log_entry;

/* Parses an info log, one entry per non-blank line. Stores at most max entries
 * and returns how many the log holds (which may be more than max). */
int shader_log_parse(const char *log, shader_log_entry *out, int max);

/* Reports every log line through diag_report as "path:line:col: error: message",
 * mapped through src; stage_name (may be NULL) is appended as " [stage]". */
void shader_report_log(const shader_src *src, const char *log, const char *stage_name);

#endif
