/* timeline: the playhead and its rules: play/pause, speed, loop range, frame steps,
 * scene jumps. Pure logic on top of the project's scene list; the window draws it. */
#ifndef HL_TIMELINE_H
#define HL_TIMELINE_H

#include "params.h"
#include "project.h"

typedef struct timeline {
    double t;              /* seconds, in [0, length] */
    double length;
    double speed;          /* 0.25 .. 4 */
    double fps;            /* frame step size, default 60 */
    int playing;
    int loop_on;
    double loop_in, loop_out;   /* loop range when loop_on; in < out */
} timeline;

void timeline_init(timeline *tl, double length);
/* advance by wall-clock dt while playing: speed applied, wrapping in the loop range,
 * stopping at the end when not looping */
void timeline_advance(timeline *tl, double dt);
void timeline_seek(timeline *tl, double t);            /* clamped */
void timeline_step(timeline *tl, int frames);          /* Left/Right: +-1 frame, pauses */
void timeline_set_speed(timeline *tl, double speed);   /* clamped to 0.25 .. 4 */
void timeline_loop_scene(timeline *tl, const project *p);   /* L: loop the scene under the playhead (toggles) */
void timeline_set_in(timeline *tl);                    /* [ */
void timeline_set_out(timeline *tl);                   /* ] */
void timeline_clear_loop(timeline *tl);                /* Shift+L */
void timeline_jump_scene(timeline *tl, const project *p, int dir); /* Page Up (-1) / Page Down (+1) */
/* K / Shift+K: to the next (+1) or previous (-1) key of track p, its keys at scene_start + time;
 * a key within half a frame of the playhead counts as passed. Nowhere to go: stays. */
void timeline_jump_key(timeline *tl, const param *p, double scene_start, int dir);
/* additions */
void timeline_toggle_play(timeline *tl);               /* Space; from the end it starts over */
double timeline_frame(const timeline *tl);             /* frame index nearest the playhead */
void timeline_set_length(timeline *tl, double length); /* project.ini changed: t and loop kept, clamped */

#endif
