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

/* The code of every scene that runs CODE is replaced by def (a C scene built again): each
 * scene keeps its parameters, its new state starts from zero and def->init runs; the old
 * code's release runs once the new init succeeded, else the old code stays (said). Returns
 * the number of scenes swapped. */
int demo_swap_code(demo *dm, const char *code, const scene_def *def);
/* the fade's program, as built (its paths: the project's fade shaders, or hotloop's own) */
const program *demo_fade_program(const demo *dm);

#endif
