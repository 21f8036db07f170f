// noise: 3D gradient noise and fBm with analytic gradients, for #include (no #version).
// GLSL twin of engine/noise.c (same lattice hash, gradients and blend, so the two agree
// to float rounding); change both together. Needs GLSL 3.30 (uint arithmetic).
// Ranges: noise_perlin in [-1, 1], 0 at integer lattice points; noise_fbm in +-sum(persistence^i).
// noise_perlin / noise_perlin_grad are C's noise3 / noise3_grad: GLSL reserves noise3 for
// its own (deprecated) built-in.

uint noise_hash(uint x)
{
    // lowbias32: uint multiplies wrap mod 2^32, exactly as in C
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return x;
}

const vec3 noise_grad12[12] = vec3[12](
    vec3( 1.0,  1.0,  0.0), vec3(-1.0,  1.0,  0.0), vec3( 1.0, -1.0,  0.0), vec3(-1.0, -1.0,  0.0),
    vec3( 1.0,  0.0,  1.0), vec3(-1.0,  0.0,  1.0), vec3( 1.0,  0.0, -1.0), vec3(-1.0,  0.0, -1.0),
    vec3( 0.0,  1.0,  1.0), vec3( 0.0, -1.0,  1.0), vec3( 0.0,  1.0, -1.0), vec3( 0.0, -1.0, -1.0));

vec3 noise_corner_grad(uvec3 i)
{
    return noise_grad12[noise_hash(i.x + noise_hash(i.y + noise_hash(i.z))) % 12u];
}

// xyz: gradient d noise / d p, w: the value noise_perlin(p)
vec4 noise_perlin_grad(vec3 p)
{
    vec3 fl = floor(p);
    uvec3 i = uvec3(ivec3(fl)); // int first: keeps the two's complement bits of negatives
    vec3 f = p - fl;

    vec3 ga = noise_corner_grad(i);
    vec3 gb = noise_corner_grad(i + uvec3(1u, 0u, 0u));
    vec3 gc = noise_corner_grad(i + uvec3(0u, 1u, 0u));
    vec3 gd = noise_corner_grad(i + uvec3(1u, 1u, 0u));
    vec3 ge = noise_corner_grad(i + uvec3(0u, 0u, 1u));
    vec3 gf = noise_corner_grad(i + uvec3(1u, 0u, 1u));
    vec3 gg = noise_corner_grad(i + uvec3(0u, 1u, 1u));
    vec3 gh = noise_corner_grad(i + uvec3(1u, 1u, 1u));

    float va = dot(ga, f);
    float vb = dot(gb, f - vec3(1.0, 0.0, 0.0));
    float vc = dot(gc, f - vec3(0.0, 1.0, 0.0));
    float vd = dot(gd, f - vec3(1.0, 1.0, 0.0));
    float ve = dot(ge, f - vec3(0.0, 0.0, 1.0));
    float vf = dot(gf, f - vec3(1.0, 0.0, 1.0));
    float vg = dot(gg, f - vec3(0.0, 1.0, 1.0));
    float vh = dot(gh, f - vec3(1.0, 1.0, 1.0));

    // quintic fade and its derivative
    vec3 u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    vec3 du = 30.0 * f * f * (f * (f - 2.0) + 1.0);

    float k1 = vb - va, k2 = vc - va, k3 = ve - va;
    float k4 = va - vb - vc + vd, k5 = va - vc - ve + vg, k6 = va - vb - ve + vf;
    float k7 = -va + vb + vc - vd + ve - vf - vg + vh;
    float n = va + u.x * k1 + u.y * k2 + u.z * k3 + u.x * u.y * k4 + u.y * u.z * k5 + u.z * u.x * k6
            + u.x * u.y * u.z * k7;

    vec3 d = ga + u.x * (gb - ga) + u.y * (gc - ga) + u.z * (ge - ga)
           + u.x * u.y * (ga - gb - gc + gd) + u.y * u.z * (ga - gc - ge + gg)
           + u.z * u.x * (ga - gb - ge + gf) + u.x * u.y * u.z * (-ga + gb + gc - gd + ge - gf - gg + gh);
    d += du * vec3(k1 + u.y * k4 + u.z * k6 + u.y * u.z * k7,
                   k2 + u.z * k5 + u.x * k4 + u.z * u.x * k7,
                   k3 + u.x * k6 + u.y * k5 + u.x * u.y * k7);
    // NOISE_SCALE in noise.h: maps the peak 1.0363538 of the raw sum just under 1
    return vec4(d, n) * 0.9649;
}

float noise_perlin(vec3 p)
{
    return noise_perlin_grad(p).w;
}

// octave i samples p * lacunarity^i + i * shift (NOISE_OCTAVE_SHIFT_* in noise.h), so the
// octaves' lattice zeros do not line up; lacunarity 0 means 2
const vec3 noise_octave_shift = vec3(0.5317, 0.2711, 0.8123);

vec4 noise_fbm_grad(vec3 p, int octaves, float persistence, float lacunarity)
{
    if (lacunarity == 0.0)
        lacunarity = 2.0;
    vec4 sum = vec4(0.0);
    float amp = 1.0, freq = 1.0;
    for (int i = 0; i < octaves; i++) {
        vec4 g = noise_perlin_grad(p * freq + noise_octave_shift * float(i));
        sum += amp * vec4(g.xyz * freq, g.w);
        amp *= persistence;
        freq *= lacunarity;
    }
    return sum;
}

vec4 noise_fbm_grad(vec3 p, int octaves, float persistence)
{
    return noise_fbm_grad(p, octaves, persistence, 2.0);
}

float noise_fbm(vec3 p, int octaves, float persistence, float lacunarity)
{
    return noise_fbm_grad(p, octaves, persistence, lacunarity).w;
}

float noise_fbm(vec3 p, int octaves, float persistence)
{
    return noise_fbm_grad(p, octaves, persistence, 2.0).w;
}
