/* physics: the fixed-step ball world of the physics scene (a floor, capped vertical
 * cylinders, balls). The world is plain data with no pointers, so a checkpoint is a
 * memcpy and the same inputs give the same bytes on every build (hlmath only, no libm). */
#ifndef HL_PHYSICS_H
#define HL_PHYSICS_H

#include "hlmath.h"

#define PHYS_MAX_BALLS 512
#define PHYS_MAX_CYLS 32

typedef struct phys_ball {
    vec3 p, v;     /* centre and velocity */
    float r, m;    /* radius (> 0) and mass (> 0) */
    int alive;     /* dead slots are skipped and reused by phys_add_ball */
} phys_ball;

/* A static vertical cylinder on base, axis +y, radius r, height h, capped by a sphere
 * of radius cap_r centred at base + (0, h, 0). r or h <= 0: no side; cap_r <= 0: no cap.
 * A scene may change these between steps (growth); they are treated as static in a step. */
typedef struct phys_cyl {
    vec3 base;
    float r, h;
    float cap_r;
} phys_cyl;

/* Zero means default for every field. A value that is really wanted as zero (no gravity,
 * perfectly inelastic) is set on the world after phys_init; a negative restitution also
 * means 0. */
typedef struct phys_desc {
    vec3 gravity;            /* (0, -9.81, 0) */
    float floor_y;           /* 0: the floor is the plane y = floor_y, normal +y */
    float restitution;       /* 0.6: floor and cylinders, normal speed out / in */
    float ball_restitution;  /* 0.85: ball against ball */
    float friction;          /* 0: Coulomb coefficient at the floor and cylinders (0 = none) */
    float max_travel;        /* 0.4: a ball moves at most this fraction of its radius per sub-step */
    int max_substeps;        /* 256 */
    int iterations;          /* 4: contact passes per sub-step (stiffer piles) */
} phys_desc;

typedef struct phys_world {
    phys_ball balls[PHYS_MAX_BALLS];
    phys_cyl cyls[PHYS_MAX_CYLS];
    int nballs;              /* slots in use: balls[0..nballs), some possibly dead */
    int ncyls;
    vec3 gravity;
    float floor_y;
    float restitution;
    float ball_restitution;
    float friction;
    float max_travel;
    int max_substeps;
    int iterations;
    int last_substeps;       /* sub-steps taken by the latest phys_step */
} phys_world;

/* Clears the world and fills in the settings (desc may be NULL). */
void phys_init(phys_world *w, const phys_desc *desc);

/* Index of the new ball, or -1 when all PHYS_MAX_BALLS slots hold live balls.
 * A radius or mass <= 0 is raised to a small positive value. */
int phys_add_ball(phys_world *w, vec3 p, vec3 v, float r, float m);
void phys_remove_ball(phys_world *w, int index);

/* Index of the new cylinder, or -1 when full. */
int phys_add_cyl(phys_world *w, vec3 base, float r, float h, float cap_r);

/* Advances by dt (one fixed frame step), split into equal sub-steps so that no ball moves
 * more than max_travel of its radius per sub-step: nothing tunnels. Fixed iteration order,
 * so the result depends only on the world's bytes and dt. */
void phys_step(phys_world *w, float dt);

#endif
