// lit: the common vertex stage: vertex blending toward the partner vertex
// (thesis 3.4.4) by u_blend, world-space position and normal, clip distance.
#include "common.glsl"
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_pos2;
layout(location = 4) in vec3 a_normal2;
uniform float u_blend;
out vec3 v_pos;
out vec3 v_normal;
out vec2 v_uv;

void main()
{
    vec3 p = mix(a_pos, a_pos2, u_blend);
    vec3 n = mix(a_normal, a_normal2, u_blend);
    vec4 world = u_model * vec4(p, 1.0);
    v_pos = world.xyz;
    v_normal = u_normal_mat * n;
    v_uv = a_uv;
    gl_ClipDistance[0] = clip_distance(world);
    gl_Position = u_proj * u_view * world;
}
