/* project: the demo's scene order and timing, from the project file (project.ini at
 * the project root, docs/formats.md), and the lookup from demo time to scene time. */
#ifndef HL_PROJECT_H
#define HL_PROJECT_H

#include <stddef.h>

#define PROJECT_NAME_MAX 64
#define PROJECT_SCENE_NAME_MAX 32

typedef struct project_scene {
    char name[PROJECT_SCENE_NAME_MAX]; /* scenes/NAME.ini, and the scene's name on the timeline */
    char code[PROJECT_SCENE_NAME_MAX]; /* what draws it: scenes/CODE.c or shaders/CODE.frag (CODE is
                                        * NAME unless the project file names another) */
    float start, length;               /* seconds on the demo timeline */
    int line;                          /* source line in the project file */
} project_scene;

typedef struct project {
    char name[PROJECT_NAME_MAX];
    float tempo;         /* beats per minute for the ruler (bars of 4), 0 when not given */
    float fade;          /* seconds of fade to black at scene boundaries, 0 for none */
    char song[128];      /* the soundtrack, relative to the project directory; "" for none */
    int song_line;
    project_scene *scenes;
    int count;
    float length;        /* the sum of the scene lengths */
} project;

/* The scene playing at demo time t and, in *local_t (may be NULL), the time inside it.
 * t is clamped to the demo: before 0 is scene 0 at 0, from the end on the last scene at
 * its length. Returns -1 when there are no scenes. */
int project_scene_at(const project *p, float t, float *local_t);

void project_free(project *p);

#endif
