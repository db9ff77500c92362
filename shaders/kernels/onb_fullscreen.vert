// onb_fullscreen.vert — one triangle that covers the viewport (vertices 0..2,
// no vertex buffer), for the full-screen fragment passes of `onb bench`.
#version 450

void main()
{
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(2.0 * p - 1.0, 0.5, 1.0);
}
