// common: the uniforms every program shares, the thesis's per-fragment lighting
// (equations 1-4: ambient, Lambert diffuse, Blinn-Phong specular) plus distance
// attenuation and fog. The light and fog uniforms are scene parameters: each
// scene's .ini declares them and they bind to these names.
uniform mat4 u_proj;
uniform mat4 u_view;
uniform mat4 u_model;
uniform mat3 u_normal_mat;
uniform vec3 u_eye;
uniform float u_time;          // seconds since the scene started
uniform float u_global_time;   // seconds since the demo started
uniform vec2 u_resolution;
uniform vec4 u_clip;           // world-space clip plane, keep dot(p, n) + d >= 0

uniform vec3 light_pos;        // world space
uniform vec3 light_ambient;    // A_l
uniform vec3 light_diffuse;    // D_l
uniform vec3 light_specular;   // S_l
uniform vec3 global_ambient;   // A_s
uniform float light_atten;     // k in 1 / (1 + k d^2)
uniform vec3 fog_color;
uniform float fog_density;     // per world unit

// I_f = I_a + I_d + I_s (eq. 1), the light's part attenuated with distance
vec3 blinn_phong(vec3 P, vec3 N, vec3 Am, vec3 Dm, vec3 Sm, float shininess)
{
    vec3 Lv = light_pos - P;
    float d = length(Lv);
    vec3 L = Lv / max(d, 1e-4);
    vec3 V = normalize(u_eye - P);
    vec3 H = normalize(L + V);
    float att = 1.0 / (1.0 + light_atten * d * d);
    float NdotL = dot(N, L);
    vec3 Ia = light_ambient * Am * att + global_ambient * Am;                          // eq. 2
    vec3 Id = light_diffuse * Dm * max(NdotL, 0.0);                                      // eq. 3
    vec3 Is = NdotL > 0.0 ? light_specular * Sm * pow(max(dot(N, H), 0.0), shininess)  // eq. 4
                          : vec3(0.0);
    return Ia + att * (Id + Is);
}

// exponential-squared fog toward fog_color
vec3 apply_fog(vec3 c, vec3 P)
{
    float d = length(P - u_eye) * fog_density;
    return mix(fog_color, c, exp(-d * d));
}

float clip_distance(vec4 world)
{
    return dot(world.xyz, u_clip.xyz) + u_clip.w;
}
