// onb_render.vert — the procedural unit sphere of `onb render`, drawn with
// no vertex buffer: vertex i of gl_VertexIndex's quad on a latitude-longitude
// grid of RINGS x SEGMENTS quads (6 vertices each, two counter-clockwise
// triangles seen from outside). RINGS is even, so one ring of vertices lies
// exactly on the equator z = 0 (its z is sin(0) = 0). Position and normal are
// the same unit vector; the fragment stage renormalises the interpolated one.
// With PACKED (`--frames packed`) each grid point instead has a 32-bit
// tangent frame (onb_tangent.glsl, the angle around the method's reference
// basis, ONB_TANGENT_REFERENCE = METHOD) packed on the host from the sphere's
// normal and d/dphi. The vertex decodes it, passes the decoded normal and
// tangent on, and stores the decoded frame (7 floats: n, t, w) for the host to
// compare with the C++ decoder. The position is the exact grid point in both
// modes, as an engine's position attribute would be: positions made from the
// 10:10 decoded normals (up to 0.16 deg off) dent the silhouette, and with
// Vulkan's minimum 4 sub-pixel bits (SwiftShader's) the snapped, edge-on
// triangles there turn front-facing and shade rim pixels up to 7 times
// (docs/drivers.md).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.glsl"
#include "onb_render_view.glsl"

layout(constant_id = 2) const uint SEGMENTS = 512; // around z
layout(constant_id = 3) const uint RINGS = 256;    // pole to pole
layout(constant_id = 4) const bool PACKED = false;

// Grid point g = i * SEGMENTS + j, i in 0..RINGS, j in 0..SEGMENTS-1.
layout(std430, set = 0, binding = 2) readonly buffer Words { uint words[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Decoded { float decoded[]; };

layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec3 v_tangent;
layout(location = 2) flat out float v_w;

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
    uint i = quad / SEGMENTS + corner_i[c], j = (quad % SEGMENTS + corner_j[c]) % SEGMENTS;
    vec3 p = sphere_point(i, j);
    if (PACKED) {
        uint g = i * SEGMENTS + j;
        vec3 n;
        float w;
        onb_unpack_tangent_frame(words[g], n, v_tangent, w);
        v_normal = n;
        v_w = w;
        // Every vertex of the grid point writes the same values.
        decoded[7u * g + 0u] = n.x;
        decoded[7u * g + 1u] = n.y;
        decoded[7u * g + 2u] = n.z;
        decoded[7u * g + 3u] = v_tangent.x;
        decoded[7u * g + 4u] = v_tangent.y;
        decoded[7u * g + 5u] = v_tangent.z;
        decoded[7u * g + 6u] = w;
    } else {
        v_normal = p;
        v_tangent = vec3(0.0);
        v_w = 1.0;
    }
    float s = view.right.w;
    // Orthographic: image x along `right`, image up along `up` (negated for
    // Vulkan's downward y); depth from the near side (0) to the far side (1).
    gl_Position = vec4(s * dot(p, view.right.xyz), -s * dot(p, view.up.xyz),
                       0.5 + 0.5 * dot(p, view.forward.xyz), 1.0);
}
