// displace: the backdrop, a dark vertical gradient with a soft glow behind the
// centre and a vignette; dithered so the dark ramps do not band.
#include "common.glsl"
in vec2 v_uv;
uniform vec3 bg_top;
uniform vec3 bg_bottom;
uniform vec3 bg_glow;
uniform float glow;           // strength of bg_glow
uniform float vignette;
out vec4 frag;

void main()
{
    vec2 q = v_uv * 2.0 - 1.0;
    q.x *= u_resolution.x / max(u_resolution.y, 1.0);
    vec3 c = mix(bg_bottom, bg_top, v_uv.y);
    c += bg_glow * glow * exp(-dot(q, q) * 1.2);
    c *= 1.0 - vignette * clamp(dot(q, q) * 0.35, 0.0, 1.0);
    uvec2 u = uvec2(gl_FragCoord.xy);
    float h = float((u.x * 1973u + u.y * 9277u) * 26699u % 4096u) / 4096.0;
    frag = vec4(max(c, 0.0) + (h - 0.5) / 255.0, 1.0);
}
