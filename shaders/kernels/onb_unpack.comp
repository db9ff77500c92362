// onb_unpack.comp — one tangent frame per packed word, for `onb unpack` and
// the tests. Input: 1 word a frame (LAYOUT_BITS 32) or 2 (64: low word
// first); output: 7 floats a frame (nx ny nz tx ty tz w). The reference
// method is the specialization constant METHOD.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const int LAYOUT_BITS = 32;

layout(std430, set = 0, binding = 0) readonly buffer Words { uint words[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Frames { float frames[]; };

layout(push_constant) uniform Range {
    uint first; // index of this dispatch's first element
    uint count; // elements in the buffers
    uint guard; // words of guard before the first frame in Frames
} range;

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    vec3 n, t;
    float w;
    if (LAYOUT_BITS == 64) {
        onb_unpack_tangent_frame64(uvec2(words[2 * i], words[2 * i + 1]), n, t, w);
    } else {
        onb_unpack_tangent_frame(words[i], n, t, w);
    }
    uint o = range.guard + 7 * i;
    frames[o] = n.x;
    frames[o + 1] = n.y;
    frames[o + 2] = n.z;
    frames[o + 3] = t.x;
    frames[o + 4] = t.y;
    frames[o + 5] = t.z;
    frames[o + 6] = w;
}
