/* sim: checkpointed re-simulation of any fixed-size state advanced by a fixed step.
 * The state at step n is a pure function of n, so seeking anywhere (back, forward,
 * at random) gives the same bytes as playing there; checkpoints keep a seek cheap. */
#ifndef HL_SIM_H
#define HL_SIM_H

#include <stddef.h>

/* init writes the state at step 0 into a zeroed buffer; step advances it from
 * step_index to step_index + 1. Both must depend only on their arguments. */
typedef void (*sim_init_fn)(void *state, void *user);
typedef void (*sim_step_fn)(void *state, int step_index, void *user);

typedef struct sim_desc {
    size_t state_size;       /* required */
    sim_init_fn init;        /* NULL: the state at step 0 is all zero bytes */
    sim_step_fn step;        /* required */
    void *user;
    float dt;                /* 1/60: seconds per step, for sim_seek_time */
    int max_steps;           /* required: seeks are clamped to [0, max_steps] */
    int checkpoint_every;    /* 60: K, re-simulating K steps must be cheap */
} sim_desc;

typedef struct sim sim;

/* NULL when the desc is invalid or memory runs out. Memory is allocated here only:
 * (max_steps / K + 2) states. */
sim *sim_create(const sim_desc *desc);
void sim_destroy(sim *s);

/* The state after exactly step steps (clamped to [0, max_steps]). Moving forward
 * continues from the current state or a later recorded checkpoint; moving back
 * restarts from the nearest checkpoint at or before step. Valid until the next call. */
const void *sim_seek(sim *s, int step);

/* sim_seek(s, sim_step_of_time(s, t)) */
const void *sim_seek_time(sim *s, float t);

/* floor(t / dt), with t = k * dt mapping to k even when t was rounded to a float
 * (a few ulps of slack); t < 0 or NaN gives 0. Everyone converts through this. */
int sim_step_of_time(const sim *s, float t);

/* The step the working state is at; -1 before the first seek or after an invalidation. */
int sim_current_step(const sim *s);

/* The steps sim_seek(s, step) would simulate now (0 when it holds that state). */
int sim_cost(const sim *s, int step);

/* The last step a checkpoint holds (seeks up to K steps past it simulate at most K steps),
 * or -1 when none is recorded. */
int sim_recorded(const sim *s);

/* Drops what depends on steps after step (the inputs changed from there on);
 * step < 0 drops everything, step 0's state included, and runs init again. */
void sim_invalidate(sim *s, int step);

#endif
