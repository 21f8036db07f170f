// lit: a plain material lit by the common light, with fog.
#include "common.glsl"
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_color;        // ambient and diffuse of the material
uniform vec3 u_spec;         // specular of the material
uniform float u_shininess;
uniform float u_alpha;
uniform vec3 u_emissive;
out vec4 frag;

void main()
{
    vec3 N = normalize(v_normal);
    if (!gl_FrontFacing)
        N = -N;
    vec3 c = blinn_phong(v_pos, N, u_color, u_color, u_spec, max(u_shininess, 1.0)) + u_emissive;
    frag = vec4(apply_fog(c, v_pos), u_alpha > 0.0 ? u_alpha : 1.0);
}
