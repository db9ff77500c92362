// onb_pack.comp — one packed tangent frame per input frame, for `onb pack`
// and the tests. Input: 7 floats a frame (nx ny nz tx ty tz w), tightly
// packed; output: 1 word a frame (LAYOUT_BITS 32) or 2 (64: low word first).
// The reference method is the specialization constant METHOD.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const int LAYOUT_BITS = 32;

layout(std430, set = 0, binding = 0) readonly buffer Frames { float frames[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Words { uint words[]; };

layout(push_constant) uniform Range {
    uint first; // index of this dispatch's first element
    uint count; // elements in the buffers
    uint guard; // words of guard before the first word in Words
} range;

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    uint f = 7 * i;
    vec3 n = vec3(frames[f], frames[f + 1], frames[f + 2]);
    vec3 t = vec3(frames[f + 3], frames[f + 4], frames[f + 5]);
    float w = frames[f + 6];
    if (LAYOUT_BITS == 64) {
        uvec2 p = onb_pack_tangent_frame64(n, t, w);
        words[range.guard + 2 * i] = p.x;
        words[range.guard + 2 * i + 1] = p.y;
    } else {
        words[range.guard + i] = onb_pack_tangent_frame(n, t, w);
    }
}
