// physics_floor: the mirror floor in the plane y = 0 (also the stencil mask).
#include "common.glsl"
layout(location = 0) in vec3 a_pos;
out vec3 v_pos;

void main()
{
    vec4 world = u_model * vec4(a_pos, 1.0);
    v_pos = world.xyz;
    gl_ClipDistance[0] = clip_distance(world);
    gl_Position = u_proj * u_view * world;
}
