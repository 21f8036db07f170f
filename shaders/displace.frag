// displace: colour from the displacement value (low, mid, high), lit by the common
// Blinn-Phong light, a rim against the dark, and a noise dissolve with glowing edges.
#include "common.glsl"
#include "noise.glsl"
in Displaced {
    vec3 pos;
    vec3 normal;
    vec4 obj;     // xyz: point on the unit sphere, w: displacement
} fs;
uniform vec3 color_low;
uniform vec3 color_mid;
uniform vec3 color_high;
uniform vec3 ball_spec;
uniform float ball_shininess;
uniform vec3 rim_color;
uniform float dissolve;       // 0 whole, 1 gone
uniform vec3 ember_color;     // edge of the dissolve
uniform vec3 u_seed;
out vec4 frag;

void main()
{
    vec3 ember = vec3(0.0);
    if (dissolve > 0.0) {
        // per-pixel noise only while dissolving; threshold runs past both ends of k
        float k = clamp(0.5 + 0.9 * noise_perlin(fs.obj.xyz * 4.0 + u_seed) + 0.25 * fs.obj.w, 0.0, 1.0);
        float edge = k - (dissolve * 1.2 - 0.1);
        if (edge < 0.0)
            discard;
        ember = ember_color * (1.0 - smoothstep(0.0, 0.1, edge)) * 1.5;
    }
    float x = clamp(fs.obj.w * 2.4, -1.0, 1.0);
    vec3 base = x < 0.0 ? mix(color_mid, color_low, -x) : mix(color_mid, color_high, x);

    vec3 N = normalize(fs.normal);
    if (!gl_FrontFacing)
        N = -N;
    vec3 c = blinn_phong(fs.pos, N, base, base, ball_spec, max(ball_shininess, 1.0));
    vec3 V = normalize(u_eye - fs.pos);
    float f = 1.0 - max(dot(N, V), 0.0);
    c += rim_color * (f * f * f) + ember;
    frag = vec4(apply_fog(c, fs.pos), 1.0);
}
