/* spline: uniform cubic B-splines over vec3 control points (the thesis's eq. 6), their
 * derivatives, rotation-minimizing frames (no flips, unlike Frenet frames) and an
 * arc-length table for constant-speed motion. */
#ifndef HL_SPLINE_H
#define HL_SPLINE_H

#include "hlmath.h"

/* Segment i (0 <= i < segments) is shaped by 4 consecutive points: pts[i..i+3] for an
 * open curve, the same indices modulo count for a closed one. The curve does not pass
 * through its control points. The points are borrowed, not copied. */
typedef struct spline {
    const vec3 *pts;
    int count;
    int closed;      /* 1: wraps around, segments = count (count >= 3) */
} spline;

/* open: count - 3 (count >= 4), closed: count (count >= 3); 0 when too few points */
int spline_segments(const spline *s);

/* u in [0, segments]: open curves clamp u, closed ones wrap it (period segments).
 * Derivatives are with respect to u. A spline with no segments gives zeros. */
vec3 spline_point(const spline *s, float u);
vec3 spline_tangent(const spline *s, float u);   /* dP/du, not normalised */
vec3 spline_accel(const spline *s, float u);     /* d2P/du2 */

/* Rotation-minimizing frames (double reflection, Wang et al. 2008) at `samples` values
 * of u spread evenly: open curves include both ends, u_k = segs * k / (samples - 1);
 * closed curves sample one period, u_k = segs * k / samples (sample `samples` would
 * repeat sample 0). tan is the unit tangent, nrm and bin complete a right-handed
 * orthonormal frame (bin = tan x nrm). Any output pointer may be NULL except that
 * frames need at least 2 samples. */
void spline_frames(const spline *s, int samples, vec3 *pos, vec3 *tan, vec3 *nrm, vec3 *bin);

/* The same at caller-chosen, increasing parameters u[0..samples-1]. d may be NULL; zero
 * fields take the defaults:
 *  up: the initial normal is `up` made perpendicular to the first tangent, default
 *      (0, 1, 0); if the tangent is (nearly) parallel to it, the world axis least
 *      aligned with the tangent is used instead.
 *  keep_twist: closed curves only. By default the leftover twist (the angle by which
 *      the frame carried once around misses its start) is spread evenly over the length,
 *      so the frame closes up; 1 keeps the pure RMF. The u must then cover one period,
 *      without repeating u[0] + segments at the end. */
typedef struct spline_frame_desc {
    vec3 up;
    int keep_twist;
} spline_frame_desc;
void spline_frames_at(const spline *s, const spline_frame_desc *d, const float *u, int samples,
                      vec3 *pos, vec3 *tan, vec3 *nrm, vec3 *bin);

/* Arc length, tabulated over caller storage: table[k] is the length from u = 0 to
 * u = segs * k / (count - 1), integrated with 5-point Gauss-Legendre per interval
 * (count >= 2; 8 to 16 entries per segment is plenty). The struct keeps the spline and
 * table pointers: both must outlive it. */
typedef struct spline_arclen {
    const spline *s;
    float *table;
    int count;
    float total;     /* full length (one period for closed curves) */
} spline_arclen;

/* fills table, returns the total length */
HL_FLOATCALL float spline_arclen_init(spline_arclen *a, const spline *s, float *table, int count);
/* length from u = 0 to u; clamped to the ends for open curves, extended periodically
 * for closed ones (u = segs + x gives total + length(x)) */
HL_FLOATCALL float spline_length_at_param(const spline_arclen *a, float u);
/* inverse: the u at distance dist along the curve, clamped or periodic as above;
 * Newton-refined to float precision of the length */
HL_FLOATCALL float spline_param_at_length(const spline_arclen *a, float dist);

/* Control points of a helix around +y (the demo's spiral): the open B-spline through
 * them starts on the +x axis at height 0 and winds by positive rotation about +y
 * (counter-clockwise seen from above: +x towards -z) through `turns` turns at distance
 * `radius` from the axis (exact at the knots, within 0.3% between them for 8 or more
 * points per turn), rising `pitch` per turn. One extra point at each end makes the
 * curve span all turns. Returns count, or 0 if count < 4. */
int spline_spiral(vec3 *out, int count, float radius, float pitch, float turns);

#endif
