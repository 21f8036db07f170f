// fade: black over the picture at scene boundaries (the engine sets u_fade).
uniform float u_fade;
out vec4 frag;
void main()
{
    frag = vec4(0.0, 0.0, 0.0, u_fade);
}
