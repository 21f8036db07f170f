/* sim: a working state plus a checkpoint every K steps, recorded as the simulation
 * passes them. Recorded checkpoints always form a prefix 0..ncheck-1, since every run
 * starts from a recorded one and records each one it passes. */
#include "sim.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct sim {
    sim_desc d;
    double rate;         /* steps per second */
    int ncheck;          /* checkpoints 0..ncheck-1 hold the states at steps c * K */
    int cur;             /* step of the working state, -1 when it is stale */
    int max_check;       /* max_steps / K + 1 slots */
    unsigned char *work;
    unsigned char *check;
};

sim *sim_create(const sim_desc *desc)
{
    if (!desc || desc->state_size == 0 || !desc->step || desc->max_steps <= 0 ||
        desc->checkpoint_every < 0 || !(desc->dt >= 0.0f))
        return NULL;
    sim_desc d = *desc;
    if (d.dt == 0.0f)
        d.dt = 1.0f / 60.0f;
    if (d.checkpoint_every == 0)
        d.checkpoint_every = 60;
    int max_check = d.max_steps / d.checkpoint_every + 1;
    size_t slots = (size_t)max_check + 1; /* + the working state */
    if (d.state_size > (SIZE_MAX - sizeof(sim)) / slots)
        return NULL;
    sim *s = malloc(sizeof(sim) + slots * d.state_size);
    if (!s)
        return NULL;
    s->d = d;
    /* 1/dt as the nearest whole rate when dt was meant as 1/fps: 1/60.f is not 1/60 */
    double rate = 1.0 / (double)d.dt;
    double whole = (double)(long long)(rate + 0.5);
    s->rate = (rate - whole < 1e-4 * rate && whole - rate < 1e-4 * rate) ? whole : rate;
    s->ncheck = 0;
    s->cur = -1;
    s->max_check = max_check;
    s->work = (unsigned char *)(s + 1);
    s->check = s->work + d.state_size;
    return s;
}

void sim_destroy(sim *s)
{
    free(s);
}

static unsigned char *checkpoint(sim *s, int c)
{
    return s->check + (size_t)c * s->d.state_size;
}

const void *sim_seek(sim *s, int step)
{
    int k = s->d.checkpoint_every;
    if (step < 0)
        step = 0;
    if (step > s->d.max_steps)
        step = s->d.max_steps;
    if (s->ncheck == 0) {
        /* zeroed first, so padding bytes are the same on every run */
        unsigned char *c0 = checkpoint(s, 0);
        memset(c0, 0, s->d.state_size);
        if (s->d.init)
            s->d.init(c0, s->d.user);
        s->ncheck = 1;
        s->cur = -1;
    }
    /* the latest recorded checkpoint at or before the target */
    int c = step / k;
    if (c > s->ncheck - 1)
        c = s->ncheck - 1;
    if (s->cur < 0 || s->cur > step || s->cur < c * k) {
        memcpy(s->work, checkpoint(s, c), s->d.state_size);
        s->cur = c * k;
    }
    while (s->cur < step) {
        s->d.step(s->work, s->cur, s->d.user);
        s->cur++;
        if (s->cur % k == 0 && s->cur / k == s->ncheck) {
            memcpy(checkpoint(s, s->ncheck), s->work, s->d.state_size);
            s->ncheck++;
        }
    }
    return s->work;
}

int sim_step_of_time(const sim *s, float t)
{
    if (!(t > 0.0f))
        return 0;
    double x = (double)t * s->rate;
    /* t = k / fps rounded to float lands within a few float ulps of k */
    x += 1e-4 + x * 4e-7;
    if (x >= (double)s->d.max_steps)
        return s->d.max_steps;
    return (int)x;
}

const void *sim_seek_time(sim *s, float t)
{
    return sim_seek(s, sim_step_of_time(s, t));
}

int sim_current_step(const sim *s)
{
    return s->cur;
}

int sim_cost(const sim *s, int step)
{
    int k = s->d.checkpoint_every;
    step = step < 0 ? 0 : step > s->d.max_steps ? s->d.max_steps : step;
    int c = s->ncheck ? step / k : 0;
    if (s->ncheck && c > s->ncheck - 1)
        c = s->ncheck - 1;
    int from = s->cur < 0 || s->cur > step || s->cur < c * k ? c * k : s->cur;
    return step - from;
}

int sim_recorded(const sim *s) { return s->ncheck ? (s->ncheck - 1) * s->d.checkpoint_every : -1; }

void sim_invalidate(sim *s, int step)
{
    if (step < 0) {
        s->ncheck = 0;
        s->cur = -1;
        return;
    }
    int keep = step / s->d.checkpoint_every + 1;
    if (s->ncheck > keep)
        s->ncheck = keep;
    if (s->cur > step)
        s->cur = -1;
}
