// noise_probe: writes the GLSL noise at each pixel so a test can compare it with
// the C reference (engine/noise.c). Red: noise_perlin, green: 4-octave fBm.
#include "../../shaders/noise.glsl"
in vec2 v_uv;
out vec4 frag;
void main()
{
    vec3 p = vec3(v_uv * 6.0 - 3.0, 0.37);
    float n = noise_perlin(p);
    float f = noise_fbm(p, 4, 0.5) / 1.875; // bound of 4 octaves, persistence 0.5
    frag = vec4(n * 0.5 + 0.5, f * 0.5 + 0.5, 0.0, 1.0);
}
