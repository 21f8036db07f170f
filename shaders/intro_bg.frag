// intro_bg: the backdrop of soft coloured squares (thesis 4.2.1). Each cell of a
// screen grid appears when bg_amount passes its hash, and drifts slowly through a
// three-colour palette at its own rate.
#include "common.glsl"
#include "noise.glsl"
in vec2 v_uv;
uniform float bg_amount;     // share of the cells shown, 0..1
uniform float bg_cells;      // cells across the screen's height
uniform float bg_speed;      // palette cycles per second
uniform float bg_gap;        // margin inside a cell, fraction of its side
uniform float bg_soft;       // edge softness, fraction of its side
uniform float bg_bright;
uniform vec3 bg_color_a;
uniform vec3 bg_color_b;
uniform vec3 bg_color_c;
uniform vec3 bg_base;        // between the squares
out vec4 frag;

float cell_hash(ivec2 c, uint salt)
{
    return float(noise_hash(uint(c.x) + noise_hash(uint(c.y) + noise_hash(salt))) >> 8) / 16777216.0;
}

vec3 palette(float x)
{
    x = fract(x) * 3.0;
    return x < 1.0 ? mix(bg_color_a, bg_color_b, smoothstep(0.0, 1.0, x))
         : x < 2.0 ? mix(bg_color_b, bg_color_c, smoothstep(1.0, 2.0, x))
                   : mix(bg_color_c, bg_color_a, smoothstep(2.0, 3.0, x));
}

void main()
{
    vec2 p = (v_uv - 0.5) * vec2(u_resolution.x / max(u_resolution.y, 1.0), 1.0) * bg_cells;
    p.y += u_time * 0.04;
    ivec2 cell = ivec2(floor(p));
    vec2 f = fract(p) - 0.5;
    float h0 = cell_hash(cell, 1u), h1 = cell_hash(cell, 2u), h2 = cell_hash(cell, 3u);
    float on = smoothstep(h0 * 0.9, h0 * 0.9 + 0.1, bg_amount);
    float half_side = 0.5 - bg_gap;
    float d = max(abs(f.x), abs(f.y));
    float sq = 1.0 - smoothstep(half_side - bg_soft, half_side, d);
    float pulse = 0.65 + 0.35 * sin(u_time * (0.3 + 0.5 * h1) + h2 * 6.2832);
    vec3 col = palette(h1 + u_time * bg_speed * (0.5 + h2)) * pulse;
    // brighter toward the cell's centre, dimmer toward the screen's edges
    col *= 0.8 + 0.2 * (1.0 - 2.0 * d);
    vec2 v = v_uv - 0.5;
    float vig = 1.0 - 1.4 * dot(v, v);
    frag = vec4((bg_base + col * sq * on * bg_bright) * vig, 1.0);
}
