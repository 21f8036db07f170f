/* demo: a project opened for playing: its scenes in order, each with its
 * parameters and programs, and frame(t), the one function every host calls. */
#ifndef HL_DEMO_H
#define HL_DEMO_H

#include "project.h"
#include "scene.h"

typedef struct demo demo;

typedef struct demo_desc {
    const char *root;       /* project directory ("" or "." = current) */
    hl_read_fn read;        /* the host's file reader */
    void *read_user;
    int width, height;      /* render size, for aspect and u_resolution */
} demo_desc;

/* Reads project.ini and every scene's .ini, builds every program. Returns NULL
 * after reporting each problem with file and line. */
demo *demo_open(const demo_desc *d);
void demo_resize(demo *dm, int width, int height);
/* draws the frame at time t (seconds) into the bound framebuffer */
void demo_frame(demo *dm, float t);
const project *demo_project(const demo *dm);
scene_ctx *demo_scene(demo *dm, int i);
int demo_scene_count(const demo *dm);
float demo_length(const demo *dm);
void demo_close(demo *dm);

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
