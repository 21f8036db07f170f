/* demo: a project opened for playing: its scenes in order, each with its
 * parameters and programs, and frame(t), the one function every host calls. */
#ifndef HL_DEMO_H
#define HL_DEMO_H

#include "project.h"
#include "read.h"
#include "scene.h"

typedef struct demo demo;

typedef struct demo_desc {
    const char *root;       /* project directory ("" or "." = current) */
    hl_read_fn read;        /* the host's file reader */
    void *read_user;
    int width, height;      /* render size, for aspect and u_resolution */
} demo_desc;

/* Reads project.ini and every scene's .ini, builds every program (the release: from its
 * frozen data). Returns NULL after reporting each problem with file and line. */
demo *demo_open(const demo_desc *d);
void demo_resize(demo *dm, int width, int height);
/* draws the frame at time t (seconds) into the bound framebuffer */
void demo_frame(demo *dm, float t);
const project *demo_project(const demo *dm);
scene_ctx *demo_scene(demo *dm, int i);
int demo_scene_count(const demo *dm);
float demo_length(const demo *dm);
void demo_close(demo *dm);

#endif
