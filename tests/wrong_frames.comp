// wrong_frames.comp — onb_frames.comp (same bindings, push constants and
// constants) with one fault: element 5's b1.y one ulp off (its lowest bit
// flipped: written, finite, wrong). tests/fault_loader.cpp gives it to the
// real `onb check`, which must mark the rows FAIL and exit 1.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"

layout(local_size_x_id = 0) in;

layout(std430, set = 0, binding = 0) readonly buffer Normals { float normals[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Frames { float frames[]; };

layout(push_constant) uniform Range {
    uint first;
    uint count;
    uint guard;
} range;

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    vec3 n = vec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    vec3 b1, b2;
    onb_method(n, b1, b2);
    if (i == 5u) b1.y = uintBitsToFloat(floatBitsToUint(b1.y) ^ 1u);
    uint o = range.guard + 6 * i;
    frames[o + 0] = b1.x;
    frames[o + 1] = b1.y;
    frames[o + 2] = b1.z;
    frames[o + 3] = b2.x;
    frames[o + 4] = b2.y;
    frames[o + 5] = b2.z;
}
