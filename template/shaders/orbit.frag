// orbit.frag: one light (the `light` parameter), diffuse and a little specular.
in vec3 v_pos;
in vec3 v_normal;
uniform vec3 u_color;
uniform vec3 u_eye;
uniform vec3 light;
out vec4 frag;

void main()
{
    vec3 n = normalize(v_normal);
    vec3 l = normalize(light - v_pos);
    vec3 h = normalize(l + normalize(u_eye - v_pos));
    float d = max(dot(n, l), 0.0);
    float s = pow(max(dot(n, h), 0.0), 40.0);
    frag = vec4(u_color * (0.12 + 0.88 * d) + vec3(0.4 * s), 1.0);
}
