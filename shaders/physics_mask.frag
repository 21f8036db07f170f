// physics_mask: the floor drawn into the stencil only (colour writes are off), so the
// cheapest fragment stage there is.
out vec4 frag;

void main()
{
    frag = vec4(0.0);
}
