// intro_obj: the intro's instanced solids (branches, joints, leaves, words, plinth).
// Each instance's model matrix comes from u_inst; its colour rides in the matrix's
// unused bottom row. u_arc > 0 bends the mesh around a ring of that radius (words).
#include "common.glsl"
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_inst[48];    // INTRO_BATCH in scenes/intro.c
uniform float u_arc;        // ring radius in mesh units, 0 = flat
out vec3 v_pos;
out vec3 v_normal;
out vec3 v_color;

void main()
{
    mat4 m = u_inst[gl_InstanceID];
    v_color = vec3(m[0][3], m[1][3], m[2][3]);
    m[0][3] = 0.0;
    m[1][3] = 0.0;
    m[2][3] = 0.0;
    vec3 p = a_pos, n = a_normal;
    if (u_arc > 0.0) {
        // x runs along the ring, +z faces out of it
        float a = p.x / u_arc, s = sin(a), c = cos(a);
        p = vec3(s * (u_arc + p.z), p.y, c * (u_arc + p.z));
        n = vec3(n.x * c + n.z * s, n.y, -n.x * s + n.z * c);
    }
    // every matrix is rotation * diagonal scale, whose inverse transpose is m * S^-2
    mat3 l = mat3(m);
    vec3 s2 = vec3(dot(l[0], l[0]), dot(l[1], l[1]), dot(l[2], l[2]));
    v_normal = l * (n / max(s2, vec3(1e-12)));
    vec4 world = m * vec4(p, 1.0);
    v_pos = world.xyz;
    gl_ClipDistance[0] = clip_distance(world);
    gl_Position = u_proj * u_view * world;
}
