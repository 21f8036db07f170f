// physics_ball: glossy coloured balls, the common Blinn-Phong plus a soft rim that
// keeps their outline readable against the dark void.
#include "common.glsl"
in vec3 v_pos;
in vec3 v_normal;
flat in vec3 v_color;
uniform vec3 ball_spec;
uniform float ball_shininess;
uniform float ball_rim;
out vec4 frag;

void main()
{
    vec3 N = normalize(v_normal);
    if (!gl_FrontFacing)
        N = -N;
    vec3 V = normalize(u_eye - v_pos);
    vec3 c = blinn_phong(v_pos, N, v_color, v_color, ball_spec, max(ball_shininess, 1.0));
    float rim = pow(1.0 - max(dot(N, V), 0.0), 3.0);
    c += rim * ball_rim * mix(v_color, vec3(1.0), 0.4);
    frag = vec4(apply_fog(c, v_pos), 1.0);
}
