// onb_render.vert — the procedural unit sphere of `onb render`, drawn with
// no vertex buffer: vertex i of gl_VertexIndex's quad on a latitude-longitude
// grid of RINGS x SEGMENTS quads (6 vertices each, two counter-clockwise
// triangles seen from outside). RINGS is even, so one ring of vertices lies
// exactly on the equator z = 0 (its z is sin(0) = 0). Position and normal are
// the same unit vector; the fragment stage renormalises the interpolated one.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_render_view.glsl"

layout(constant_id = 2) const uint SEGMENTS = 512; // around z
layout(constant_id = 3) const uint RINGS = 256;    // pole to pole

layout(location = 0) out vec3 v_normal;

const float ONB_PI = 3.14159265358979;

// Grid point (ring i from +z, segment j): z = sin of the latitude, so the
// middle ring is exactly z = 0 and the poles are exactly (0, 0, +-1).
vec3 sphere_point(uint i, uint j)
{
    float lat = ONB_PI * (float(int(RINGS / 2u) - int(i)) / float(RINGS));
    float lon = 2.0 * ONB_PI * (float(j % SEGMENTS) / float(SEGMENTS));
    float rho = (i == 0u || i == RINGS) ? 0.0 : cos(lat);
    float z = i == 0u ? 1.0 : (i == RINGS ? -1.0 : sin(lat));
    return vec3(rho * cos(lon), rho * sin(lon), z);
}

void main()
{
    const uint corner_i[6] = uint[6](0u, 1u, 1u, 0u, 1u, 0u);
    const uint corner_j[6] = uint[6](0u, 0u, 1u, 0u, 1u, 1u);
    uint quad = uint(gl_VertexIndex) / 6u;
    uint c = uint(gl_VertexIndex) % 6u;
    vec3 p = sphere_point(quad / SEGMENTS + corner_i[c], quad % SEGMENTS + corner_j[c]);
    v_normal = p;
    float s = view.right.w;
    // Orthographic: image x along `right`, image up along `up` (negated for
    // Vulkan's downward y); depth from the near side (0) to the far side (1).
    gl_Position = vec4(s * dot(p, view.right.xyz), -s * dot(p, view.up.xyz),
                       0.5 + 0.5 * dot(p, view.forward.xyz), 1.0);
}
