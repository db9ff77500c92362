// onb_bench_tangent.comp — `onb bench`'s vertex-shaped streaming kernel: one
// tangent frame per vertex in, its TBN (t, b, n; b = w cross(n, t), glTF's
// TANGENT.w) out as 9 floats, as a vertex shader would build it. MODE 0
// reads a 32-bit packed word (4 B) and decodes it with onb_unpack_tbn, the
// reference method being the specialization constant METHOD; MODE 1 reads a
// float normal, tangent and w (28 B) and builds the same TBN; MODE 2 (null)
// reads the word and writes 9 floats of it with no decode: MODE 0 minus MODE
// 2 is the decode's net cost at the same traffic.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const uint MODE = 0;

layout(std430, set = 0, binding = 0) readonly buffer Words { uint words[]; };
layout(std430, set = 0, binding = 1) readonly buffer Floats { float floats[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Tbn { float tbn[]; };

layout(push_constant) uniform Range {
    uint first; // index of this dispatch's first vertex
    uint count; // vertices in the buffers
} range;

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    mat3 m;
    if (MODE == 0u) {
        m = onb_unpack_tbn(words[i]);
    } else if (MODE == 1u) {
        uint f = 7u * i;
        vec3 n = vec3(floats[f], floats[f + 1u], floats[f + 2u]);
        vec3 t = vec3(floats[f + 3u], floats[f + 4u], floats[f + 5u]);
        m = mat3(t, floats[f + 6u] * cross(n, t), n);
    } else {
        vec3 v = vec3(uintBitsToFloat(words[i]));
        m = mat3(v, v, v);
    }
    uint o = 9u * i;
    for (int c = 0; c < 3; ++c) {
        tbn[o + 3u * uint(c)] = m[c].x;
        tbn[o + 3u * uint(c) + 1u] = m[c].y;
        tbn[o + 3u * uint(c) + 2u] = m[c].z;
    }
}
