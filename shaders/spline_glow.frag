// spline_glow: unlit glowing lines, points and thin tubes, brightest where they face the
// viewer so a tube reads as a glowing core; fogged, alpha u_alpha.
#include "common.glsl"
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_color;
uniform float u_alpha;
out vec4 frag;

void main()
{
    float facing = 1.0;
    if (dot(v_normal, v_normal) > 0.25)
        facing = abs(dot(normalize(v_normal), normalize(u_eye - v_pos)));
    vec3 c = u_color * (0.35 + 0.9 * facing * facing);
    frag = vec4(apply_fog(c, v_pos), u_alpha);
}
