// displace: faceted normals as the thesis made them (3.4.3): each displaced
// triangle gets the cross product of two of its edges, the same for all its fragments.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in Displaced {
    vec3 pos;
    vec3 normal;
    vec4 obj;     // xyz: point on the unit sphere, w: displacement
} gs_in[];
out Displaced {
    vec3 pos;
    vec3 normal;
    vec4 obj;     // xyz: point on the unit sphere, w: displacement
} gs_out;

void main()
{
    vec3 c = cross(gs_in[1].pos - gs_in[0].pos, gs_in[2].pos - gs_in[0].pos);
    float len2 = dot(c, c);
    // the sphere's pole triangles can collapse to a line: keep the smooth normal there
    vec3 N = len2 > 1e-14 ? c * inversesqrt(len2) : normalize(gs_in[0].normal);
    for (int i = 0; i < 3; i++) {
        gs_out.pos = gs_in[i].pos;
        gs_out.normal = N;
        gs_out.obj = gs_in[i].obj;
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
