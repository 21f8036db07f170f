// plasma: a shader scene, written as for Shadertoy. iTime, iResolution and the others are
// hotloop's too, and every parameter of scenes/plasma.ini is a uniform of that name.
uniform float speed;
uniform float scale;
uniform vec3 tint;

void mainImage(out vec4 fragColor, in vec2 fragCoord)
{
    vec2 uv = (fragCoord - 0.5 * iResolution.xy) / iResolution.y * scale;
    float t = iTime * speed;
    float v = sin(uv.x * 3.0 + t) + sin(uv.y * 4.0 - t * 1.3) + sin(length(uv) * 5.0 - t * 0.7);
    vec3 col = 0.5 + 0.5 * cos(v + tint * 6.2831853);
    fragColor = vec4(col * smoothstep(8.0, 6.5, iTime), 1.0);
}
