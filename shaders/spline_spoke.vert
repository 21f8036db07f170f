// spline_spoke: spokes across the tunnel, turned about the curve's tangent with time.
// Each vertex carries its station's frame: pos = centre, normal = frame normal, pos2 =
// binormal (tangent x normal), uv = (0 wall end / 1 inner end, side -1/1), normal2.x =
// the spoke's angle at t = 0. The angle grows with time, normal towards binormal: that
// is clockwise for a viewer looking along the tangent.
#include "common.glsl"
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_pos2;
layout(location = 4) in vec3 a_normal2;
uniform float lines_spin;    // radians per second
uniform float u_spokes;      // 0..1: how far the spokes reach in from the wall
uniform float u_r_out;
uniform float u_r_in;
out vec3 v_pos;
out vec3 v_normal;
out vec2 v_uv;

void main()
{
    float a = a_normal2.x + lines_spin * u_time;
    vec3 d = cos(a) * a_normal + sin(a) * a_pos2;
    vec3 e = -sin(a) * a_normal + cos(a) * a_pos2;
    float r = mix(u_r_out, mix(u_r_out, u_r_in, u_spokes), a_uv.x);
    float w = u_r_out * 0.035 * mix(1.0, 0.3, a_uv.x);
    vec4 world = u_model * vec4(a_pos + d * r + e * (a_uv.y * w), 1.0);
    v_pos = world.xyz;
    v_normal = vec3(0.0);
    v_uv = a_uv;
    gl_ClipDistance[0] = clip_distance(world);
    gl_Position = u_proj * u_view * world;
}
