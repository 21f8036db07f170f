// physics_floor: the mirror floor in the plane y = 0 (also the stencil mask). The
// floor's noise tint is computed per vertex of a fine grid: per pixel it cost too much.
#include "common.glsl"
#include "noise.glsl"
layout(location = 0) in vec3 a_pos;
out vec3 v_pos;
out float v_noise;

void main()
{
    vec4 world = u_model * vec4(a_pos, 1.0);
    v_pos = world.xyz;
    v_noise = noise_fbm(vec3(world.xz * 0.45, 1.7), 4, 0.5);
    gl_ClipDistance[0] = clip_distance(world);
    gl_Position = u_proj * u_view * world;
}
