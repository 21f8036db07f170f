// orbit.vert: positions and normals to world space (hotloop sets u_proj, u_view, u_model
// and u_normal_mat; the mesh's attributes are a_pos, a_normal, a_uv).
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_proj, u_view, u_model;
uniform mat3 u_normal_mat;
out vec3 v_pos;
out vec3 v_normal;

void main()
{
    vec4 world = u_model * vec4(a_pos, 1.0);
    v_pos = world.xyz;
    v_normal = u_normal_mat * a_normal;
    gl_Position = u_proj * u_view * world;
}
