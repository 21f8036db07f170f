// spline_sky: the void around the spiral: the fog colour, a violet glow low on the
// horizon, and sparse stars fixed in direction (so they turn with the camera).
#include "common.glsl"
in vec2 v_uv;
uniform mat4 u_inv_vp;       // inverse of proj * view
uniform vec3 sky_glow;
uniform float star_density;  // fraction of sky cells holding a star
out vec4 frag;

float hash3(vec3 p)
{
    p = fract(p * vec3(0.1031, 0.1030, 0.0973));
    p += dot(p, p.yxz + 33.33);
    return fract((p.x + p.y) * p.z);
}

void main()
{
    vec4 w = u_inv_vp * vec4(v_uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 dir = normalize(w.xyz / w.w - u_eye);
    vec3 c = fog_color + sky_glow * pow(1.0 - abs(dir.y), 4.0);
    vec3 p = dir * 160.0;
    vec3 cell = floor(p);
    float h = hash3(cell);
    if (h < star_density) {
        float r = length(fract(p) - 0.5);
        float b = hash3(cell + 7.0);
        c += vec3(0.8, 0.85, 1.0) * (0.4 + b) * (1.0 - smoothstep(0.05, 0.3, r));
    }
    frag = vec4(c, 1.0);
}
