/* noise: 3D gradient noise (Perlin-style, quintic fade) and fBm, with analytic gradients.
 * This is the CPU reference of shaders/noise.glsl: both hash the integer lattice with
 * the same 32-bit integer mixer (no permutation table), so they agree to float rounding.
 * GLSL names: noise3 -> noise_perlin, noise3_grad -> noise_perlin_grad (xyz grad, w value),
 * noise_fbm3(_grad) -> noise_fbm(_grad) (lacunarity optional; GLSL reserves noise3). */
#ifndef HL_NOISE_H
#define HL_NOISE_H

#include <stdint.h>
#include "hlmath.h"

/* noise3 lies in [-1, 1] and is 0 at every integer lattice point. The raw sum of the
 * 12 cube-edge gradients peaks at 1.0363538 (inside a cell); NOISE_SCALE maps that
 * peak just under 1. Typical values are much smaller: |n| < 0.5 for ~90% of points. */
#define NOISE_SCALE 0.9649f
/* Each partial derivative of noise3 stays within +-3.75 * NOISE_SCALE (reached at cell
 * centres), so noise3 is Lipschitz with constant sqrt(3) * 3.62 < NOISE_LIPSCHITZ. */
#define NOISE_DERIV_BOUND 3.62f
#define NOISE_LIPSCHITZ 6.3f
/* fBm's default lacunarity (a lacunarity argument of 0 means this) */
#define NOISE_LACUNARITY 2.0f

/* the lattice hash (lowbias32), exposed so scene code can derive per-cell randoms
 * that match the shader's noise_hash() */
uint32_t noise_hash(uint32_t x);

/* Valid for |x|, |y|, |z| < 2^23 (beyond, floats have no fraction left). */
HL_FLOATCALL float noise3(float x, float y, float z);
/* value as noise3; *grad (may be NULL) receives d noise / d p */
HL_FLOATCALL float noise3_grad(vec3 p, vec3 *grad);

/* Fractal sum: sum_{i < octaves} persistence^i * noise3(p * lacunarity^i + i * shift),
 * where shift is a fixed non-lattice offset (below) that keeps the octaves' lattice zeros
 * from lining up at the origin. Octave 0 is exactly noise3(p). The result lies in
 * [-A, A] with A = noise_fbm3_bound(octaves, persistence). octaves <= 0 gives 0.
 * lacunarity 0 means NOISE_LACUNARITY. */
HL_FLOATCALL float noise_fbm3(vec3 p, int octaves, float persistence, float lacunarity);
HL_FLOATCALL float noise_fbm3_grad(vec3 p, int octaves, float persistence, float lacunarity, vec3 *grad);
/* A = sum of |persistence|^i for i < octaves */
HL_FLOATCALL float noise_fbm3_bound(int octaves, float persistence);

/* the per-octave shift: octave i samples at p * freq + i * NOISE_OCTAVE_SHIFT */
#define NOISE_OCTAVE_SHIFT_X 0.5317f
#define NOISE_OCTAVE_SHIFT_Y 0.2711f
#define NOISE_OCTAVE_SHIFT_Z 0.8123f

#endif
