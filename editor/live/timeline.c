/* timeline: the playhead rules behind the window's transport keys. Times snap to
 * the frame grid only when stepping; a seek lands exactly where it was asked, so
 * scrubbing shows frame(t) for the very t under the mouse. */
#include <math.h>
#include "timeline.h"

#define SPEED_MIN 0.25
#define SPEED_MAX 4.0

static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

static double frame_len(const timeline *tl) { return 1.0 / (tl->fps > 0.0 ? tl->fps : 60.0); }

void timeline_init(timeline *tl, double length)
{
    tl->t = 0.0;
    tl->length = length > 0.0 ? length : 0.0;
    tl->speed = 1.0;
    tl->fps = 60.0;
    tl->playing = 0;
    tl->loop_on = 0;
    tl->loop_in = 0.0;
    tl->loop_out = tl->length;
}

void timeline_set_length(timeline *tl, double length)
{
    tl->length = length > 0.0 ? length : 0.0;
    tl->t = clampd(tl->t, 0.0, tl->length);
    if (tl->loop_on) {
        tl->loop_out = clampd(tl->loop_out, 0.0, tl->length);
        tl->loop_in = clampd(tl->loop_in, 0.0, tl->loop_out);
        if (!(tl->loop_in < tl->loop_out))
            tl->loop_on = 0;
    }
}

void timeline_advance(timeline *tl, double dt)
{
    if (!tl->playing || dt <= 0.0)
        return;
    double before = tl->t, t = before + dt * tl->speed;
    /* a playhead parked after the loop (a seek past it) plays on rather than jumping back */
    if (tl->loop_on && tl->loop_in < tl->loop_out && before < tl->loop_out) {
        if (t >= tl->loop_out) {
            double span = tl->loop_out - tl->loop_in;
            t = tl->loop_in + fmod(t - tl->loop_in, span);
        }
        tl->t = clampd(t, 0.0, tl->length);
        return;
    }
    if (t >= tl->length) {
        t = tl->length;
        tl->playing = 0;
    }
    tl->t = t;
}

void timeline_toggle_play(timeline *tl)
{
    if (!tl->playing && tl->t >= tl->length)
        tl->t = tl->loop_on ? tl->loop_in : 0.0; /* play from the end starts over */
    tl->playing = !tl->playing;
}

void timeline_seek(timeline *tl, double t)
{
    tl->t = clampd(t, 0.0, tl->length);
}

double timeline_frame(const timeline *tl)
{
    return floor(tl->t / frame_len(tl) + 0.5);
}

void timeline_step(timeline *tl, int frames)
{
    double f = frame_len(tl);
    tl->playing = 0;
    /* from the nearest frame, so a step from between frames lands on the grid */
    tl->t = clampd((timeline_frame(tl) + frames) * f, 0.0, tl->length);
}

void timeline_set_speed(timeline *tl, double speed)
{
    tl->speed = clampd(speed == speed ? speed : 1.0, SPEED_MIN, SPEED_MAX);
}

/* the scene under the playhead; at a boundary the scene that starts there */
static int scene_under(const project *p, double t)
{
    if (!p || p->count <= 0)
        return -1;
    for (int i = p->count - 1; i >= 0; i--)
        if (t >= p->scenes[i].start)
            return i;
    return 0;
}

void timeline_loop_scene(timeline *tl, const project *p)
{
    int i = scene_under(p, tl->t < tl->length ? tl->t : tl->length - frame_len(tl) * 0.5);
    if (i < 0)
        return;
    double in = p->scenes[i].start, out = clampd(in + p->scenes[i].length, 0.0, tl->length);
    if (tl->loop_on && tl->loop_in == in && tl->loop_out == out) {
        tl->loop_on = 0;
        return;
    }
    if (!(in < out))
        return;
    tl->loop_in = in;
    tl->loop_out = out;
    tl->loop_on = 1;
}

void timeline_set_in(timeline *tl)
{
    tl->loop_in = tl->t;
    if (!tl->loop_on || tl->loop_out <= tl->loop_in)
        tl->loop_out = tl->length;
    tl->loop_on = tl->loop_in < tl->loop_out;
}

void timeline_set_out(timeline *tl)
{
    tl->loop_out = tl->t;
    if (!tl->loop_on || tl->loop_in >= tl->loop_out)
        tl->loop_in = 0.0;
    tl->loop_on = tl->loop_in < tl->loop_out;
}

void timeline_clear_loop(timeline *tl)
{
    tl->loop_on = 0;
}

void timeline_jump_key(timeline *tl, const param *p, double scene_start, int dir)
{
    double half = frame_len(tl) * 0.5, to = -1.0;
    for (int k = 0; p && k < p->nkeys; k++) {
        double at = scene_start + p->keys[k].time;
        if (dir > 0 && at > tl->t + half && (to < 0 || at < to))
            to = at;
        if (dir < 0 && at < tl->t - half && at >= 0 && (to < 0 || at > to))
            to = at;
    }
    if (to >= 0)
        timeline_seek(tl, to);
}

void timeline_jump_scene(timeline *tl, const project *p, int dir)
{
    int i = scene_under(p, tl->t);
    if (i < 0)
        return;
    double start = p->scenes[i].start;
    if (dir > 0) {
        timeline_seek(tl, i + 1 < p->count ? p->scenes[i + 1].start : tl->length);
    } else if (dir < 0) {
        /* like a track skip: back to the start of this scene, or the previous one when already there */
        if (tl->t > start + frame_len(tl) * 0.5 || i == 0)
            timeline_seek(tl, start);
        else
            timeline_seek(tl, p->scenes[i - 1].start);
    }
}
