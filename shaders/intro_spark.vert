// intro_spark: the twinkling point sprites. Positions and per-sprite constants come
// from scene_hash at init (normal = phase, twinkle rate, colour mix; uv = size,
// appearance threshold); the twinkle is a function of u_time only.
#include "common.glsl"
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform float sparks;        // share shown, 0..1
uniform float spark_size;    // pixels at 360 lines and 8 units away
uniform float spark_twinkle; // radians per second
uniform vec3 spark_color_a;
uniform vec3 spark_color_b;
out vec3 v_color;

void main()
{
    float ph = a_normal.x * 6.2832;
    vec3 p = a_pos + 0.25 * vec3(sin(u_time * 0.21 + ph), sin(u_time * 0.17 + ph * 1.3), cos(u_time * 0.19 + ph));
    vec4 view = u_view * vec4(p, 1.0);
    gl_Position = u_proj * view;
    float tw = 0.5 + 0.5 * sin(u_time * spark_twinkle * a_normal.y + ph);
    tw = tw * tw * tw;
    float on = smoothstep(a_uv.y, a_uv.y + 0.15, sparks);
    gl_PointSize = clamp(spark_size * a_uv.x * (0.5 + tw) * (u_resolution.y / 360.0) * 8.0 / max(-view.z, 0.5),
                         1.5, 64.0);
    v_color = mix(spark_color_a, spark_color_b, a_normal.z) * on * (0.15 + 0.85 * tw);
}
