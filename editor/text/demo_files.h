/* demo_files: a demo opened from files (demo_open in the editor) and kept live. */
#ifndef HL_DEMO_FILES_H
#define HL_DEMO_FILES_H

#include "demo.h"

/* Hot reload: `path` changed on disk (as the host names files: root + "/shaders/x.glsl").
 * Shaders: every program that used the file (or failed its last build) is rebuilt and
 * swapped in only if it compiles and links. Scene .ini: re-parsed and merged by name
 * into the scene's parameters, so handles stay valid; the good lines of a file with
 * errors apply, the broken ones keep their old values, and an empty, unreadable or
 * binary file (a half-written save) changes nothing. project.ini: new lengths and fade apply; a changed scene list sets
 * `reopen` (the host opens the project anew). Errors go through diag; the last good
 * state always stays in place. */
typedef struct demo_reload {
    int programs_rebuilt, programs_failed;
    int params_reloaded, params_failed;
    int project_reloaded, project_failed;
    int reopen;                 /* the scene list changed: demo_open again */
    double ms;                  /* time spent */
} demo_reload;
int demo_file_changed(demo *dm, const char *path, demo_reload *out); /* 1 if the file belongs to the project */
/* 1 if some program of the project was built from `path` */
int demo_uses_file(const demo *dm, const char *path);

#endif
