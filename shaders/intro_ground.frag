// intro_ground: the disk under the trees, textured per fragment with gradient-noise
// fBm: a colour ramp with contour lines, bumped by the noise gradient, lit, with soft
// contact shadows under the trunks.
#include "common.glsl"
#include "noise.glsl"
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform vec4 u_trees[6];     // INTRO_TREES: xz of a trunk, blob radius, strength
uniform float ground_freq;
uniform int ground_octaves;
uniform float ground_persist;
uniform float ground_flow;   // drift of the noise's third axis per second
uniform float ground_bump;
uniform float ground_lines;  // contour bands over the noise's range
uniform vec3 ground_low;
uniform vec3 ground_mid;
uniform vec3 ground_high;
uniform vec3 ground_line;
out vec4 frag;

void main()
{
    // the broad octaves shape the contours, the fine ones only add texture
    vec3 q = vec3(v_pos.xz * ground_freq, u_time * ground_flow);
    int broad = min(ground_octaves, 3);
    vec4 lo = noise_fbm_grad(q, broad, ground_persist);
    vec4 n = lo;
    if (ground_octaves > broad) {
        float k = float(1 << broad);
        vec4 hi = noise_fbm_grad(q * k + noise_octave_shift * float(broad), ground_octaves - broad, ground_persist);
        n += pow(ground_persist, float(broad)) * vec4(hi.xyz * k, hi.w);
    }
    float h = clamp(n.w * 0.6 + 0.5, 0.0, 1.0);
    vec3 col = h < 0.5 ? mix(ground_low, ground_mid, h * 2.0) : mix(ground_mid, ground_high, h * 2.0 - 1.0);
    // thin glowing contours, antialiased by the band's screen-space rate
    float b = clamp(lo.w * 0.6 + 0.5, 0.0, 1.0) * ground_lines;
    float fw = max(fwidth(b), 1e-4);
    float line = 1.0 - smoothstep(0.0, 1.5 * fw, abs(fract(b + 0.5) - 0.5));
    // height field y = bump * fbm(xz * freq): its normal from the analytic gradient
    vec3 N = normalize(vec3(-ground_bump * ground_freq * n.x, 1.0, -ground_bump * ground_freq * n.y));
    float shade = 1.0;
    for (int i = 0; i < 6; i++) {
        vec2 d = v_pos.xz - u_trees[i].xy;
        float r = max(u_trees[i].z, 1e-3);
        shade -= u_trees[i].w * exp(-dot(d, d) / (r * r));
    }
    shade = clamp(shade, 0.2, 1.0);
    // darken toward the rim so the plinth's edge reads
    float edge = smoothstep(0.7, 1.0, length(v_pos.xz) / max(length(u_model[0].xyz), 1e-3));
    vec3 c = blinn_phong(v_pos, N, col, col, vec3(0.25), 24.0) * shade * (1.0 - 0.45 * edge);
    c += ground_line * line * (0.4 + 0.6 * shade);
    frag = vec4(apply_fog(c, v_pos), 1.0);
}
