// intro_obj: Blinn-Phong in the instance's colour, a coloured rim toward the
// silhouette so thin branches stand out from the squares, and a glow share.
#include "common.glsl"
in vec3 v_pos;
in vec3 v_normal;
in vec3 v_color;
uniform float u_glow;        // emissive share of the colour (per draw)
uniform vec3 obj_specular;
uniform float obj_shininess;
uniform vec3 obj_rim;        // rim light colour
out vec4 frag;

void main()
{
    vec3 N = normalize(v_normal);
    if (!gl_FrontFacing)
        N = -N;
    vec3 V = normalize(u_eye - v_pos);
    vec3 c = blinn_phong(v_pos, N, v_color, v_color, obj_specular, max(obj_shininess, 1.0));
    float rim = 1.0 - max(dot(N, V), 0.0);
    c += obj_rim * (rim * rim * rim) * (0.5 + 0.5 * v_color);
    c += v_color * u_glow;
    frag = vec4(apply_fog(c, v_pos), 1.0);
}
