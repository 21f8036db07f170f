// physics_ball: one batch of balls drawn instanced, each instance's centre, radius
// and colour read from uniform arrays; u_model carries the mirror for the reflection.
#include "common.glsl"
#define PHYSICS_BATCH 96
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform vec4 u_ball[PHYSICS_BATCH];       // centre xyz, radius w
uniform vec4 u_ball_col[PHYSICS_BATCH];   // colour rgb
out vec3 v_pos;
out vec3 v_normal;
flat out vec3 v_color;

void main()
{
    vec4 b = u_ball[gl_InstanceID];
    vec4 world = u_model * vec4(b.xyz + a_pos * b.w, 1.0);
    v_pos = world.xyz;
    v_normal = u_normal_mat * a_normal;
    v_color = u_ball_col[gl_InstanceID].rgb;
    gl_ClipDistance[0] = clip_distance(world);
    gl_Position = u_proj * u_view * world;
}
