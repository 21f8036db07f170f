// physics_glass: the translucent caps, alpha rising toward the silhouette (a cheap
// Fresnel term) and a hard specular glint; blended over what is already drawn.
#include "common.glsl"
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_color;
uniform float u_alpha;
uniform vec3 glass_spec;
uniform float glass_shininess;
out vec4 frag;

void main()
{
    vec3 N = normalize(v_normal);
    if (!gl_FrontFacing)
        N = -N;
    vec3 V = normalize(u_eye - v_pos);
    float f = pow(1.0 - abs(dot(N, V)), 2.5);
    vec3 c = blinn_phong(v_pos, N, u_color, u_color, glass_spec, max(glass_shininess, 1.0));
    float a = clamp(u_alpha * (0.35 + 0.65 * f) + 0.5 * max(c.g - 1.0, 0.0), 0.0, 1.0);
    frag = vec4(apply_fog(c + f * u_color * 0.6, v_pos), a);
}
