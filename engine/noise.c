/* noise: gradient noise on an integer-hashed lattice, fBm, and their analytic gradients.
 * Mirrored line for line by shaders/noise.glsl; change both together (the render test
 * compares them). */
#include <stddef.h>

#include "noise.h"

uint32_t noise_hash(uint32_t x)
{
    /* lowbias32 (Chris Wellons): full avalanche with two multiplies, and only uint
     * ops that GLSL 3.30 has, so the shader reproduces it exactly */
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

/* the 12 cube-edge directions (Perlin 2002): no axis is favoured and the dot product
 * needs no multiplies on hardware that cares */
static const float grad12[12][3] = {
    { 1, 1, 0 }, { -1, 1, 0 }, { 1, -1, 0 }, { -1, -1, 0 },
    { 1, 0, 1 }, { -1, 0, 1 }, { 1, 0, -1 }, { -1, 0, -1 },
    { 0, 1, 1 }, { 0, -1, 1 }, { 0, 1, -1 }, { 0, -1, -1 },
};

static const float *corner_grad(uint32_t ix, uint32_t iy, uint32_t iz)
{
    return grad12[noise_hash(ix + noise_hash(iy + noise_hash(iz))) % 12U];
}

static float dot_off(const float *g, float x, float y, float z)
{
    return g[0] * x + g[1] * y + g[2] * z;
}

HL_FLOATCALL float noise3_grad(vec3 p, vec3 *grad)
{
    float fx = m_floor(p.x), fy = m_floor(p.y), fz = m_floor(p.z);
    /* int first, then uint: the bit pattern GLSL's uint(ivec) keeps for negatives */
    uint32_t ix = (uint32_t)(int32_t)fx, iy = (uint32_t)(int32_t)fy, iz = (uint32_t)(int32_t)fz;
    float x = p.x - fx, y = p.y - fy, z = p.z - fz;

    const float *ga = corner_grad(ix, iy, iz);
    const float *gb = corner_grad(ix + 1U, iy, iz);
    const float *gc = corner_grad(ix, iy + 1U, iz);
    const float *gd = corner_grad(ix + 1U, iy + 1U, iz);
    const float *ge = corner_grad(ix, iy, iz + 1U);
    const float *gf = corner_grad(ix + 1U, iy, iz + 1U);
    const float *gg = corner_grad(ix, iy + 1U, iz + 1U);
    const float *gh = corner_grad(ix + 1U, iy + 1U, iz + 1U);

    float va = dot_off(ga, x, y, z);
    float vb = dot_off(gb, x - 1.0f, y, z);
    float vc = dot_off(gc, x, y - 1.0f, z);
    float vd = dot_off(gd, x - 1.0f, y - 1.0f, z);
    float ve = dot_off(ge, x, y, z - 1.0f);
    float vf = dot_off(gf, x - 1.0f, y, z - 1.0f);
    float vg = dot_off(gg, x, y - 1.0f, z - 1.0f);
    float vh = dot_off(gh, x - 1.0f, y - 1.0f, z - 1.0f);

    /* quintic fade 6t^5 - 15t^4 + 10t^3: C2, so displaced normals have no creases */
    float ux = x * x * x * (x * (x * 6.0f - 15.0f) + 10.0f);
    float uy = y * y * y * (y * (y * 6.0f - 15.0f) + 10.0f);
    float uz = z * z * z * (z * (z * 6.0f - 15.0f) + 10.0f);

    /* trilinear blend written as a polynomial in u, which makes the derivative direct */
    float k1 = vb - va, k2 = vc - va, k3 = ve - va;
    float k4 = va - vb - vc + vd, k5 = va - vc - ve + vg, k6 = va - vb - ve + vf;
    float k7 = -va + vb + vc - vd + ve - vf - vg + vh;
    float n = va + ux * k1 + uy * k2 + uz * k3 + ux * uy * k4 + uy * uz * k5 + uz * ux * k6 + ux * uy * uz * k7;

    if (grad) {
        float dux = 30.0f * x * x * (x * (x - 2.0f) + 1.0f);
        float duy = 30.0f * y * y * (y * (y - 2.0f) + 1.0f);
        float duz = 30.0f * z * z * (z * (z - 2.0f) + 1.0f);
        /* d/dp of the gradient blend (same polynomial on the g's) + du * d/du of it on the v's */
        float d[3];
        for (int i = 0; i < 3; i++) {
            float a = ga[i], b1 = gb[i] - ga[i], b2 = gc[i] - ga[i], b3 = ge[i] - ga[i];
            float b4 = ga[i] - gb[i] - gc[i] + gd[i], b5 = ga[i] - gc[i] - ge[i] + gg[i];
            float b6 = ga[i] - gb[i] - ge[i] + gf[i];
            float b7 = -ga[i] + gb[i] + gc[i] - gd[i] + ge[i] - gf[i] - gg[i] + gh[i];
            d[i] = a + ux * b1 + uy * b2 + uz * b3 + ux * uy * b4 + uy * uz * b5 + uz * ux * b6 + ux * uy * uz * b7;
        }
        d[0] += dux * (k1 + uy * k4 + uz * k6 + uy * uz * k7);
        d[1] += duy * (k2 + uz * k5 + ux * k4 + uz * ux * k7);
        d[2] += duz * (k3 + ux * k6 + uy * k5 + ux * uy * k7);
        *grad = v3(d[0] * NOISE_SCALE, d[1] * NOISE_SCALE, d[2] * NOISE_SCALE);
    }
    return n * NOISE_SCALE;
}

HL_FLOATCALL float noise3(float x, float y, float z)
{
    return noise3_grad(v3(x, y, z), NULL);
}

HL_FLOATCALL float noise_fbm3_grad(vec3 p, int octaves, float persistence, float lacunarity, vec3 *grad)
{
    if (lacunarity == 0.0f)
        lacunarity = NOISE_LACUNARITY;
    vec3 shift = v3(NOISE_OCTAVE_SHIFT_X, NOISE_OCTAVE_SHIFT_Y, NOISE_OCTAVE_SHIFT_Z);
    float sum = 0.0f, amp = 1.0f, freq = 1.0f;
    vec3 g = v3(0.0f, 0.0f, 0.0f);
    for (int i = 0; i < octaves; i++) {
        vec3 gi = { 0.0f, 0.0f, 0.0f };
        vec3 q = v3_madd(v3_scale(p, freq), shift, (float)i);
        sum += amp * noise3_grad(q, grad ? &gi : NULL);
        if (grad)
            g = v3_madd(g, gi, amp * freq); /* chain rule: dq/dp = freq */
        amp *= persistence;
        freq *= lacunarity;
    }
    if (grad)
        *grad = g;
    return sum;
}

HL_FLOATCALL float noise_fbm3(vec3 p, int octaves, float persistence, float lacunarity)
{
    return noise_fbm3_grad(p, octaves, persistence, lacunarity, NULL);
}

HL_FLOATCALL float noise_fbm3_bound(int octaves, float persistence)
{
    float a = 0.0f, amp = 1.0f;
    for (int i = 0; i < octaves; i++) {
        a += amp;
        amp *= m_abs(persistence);
    }
    return a;
}
