// wrong_frames_body.glsl — onb_frames.comp (same bindings, push constants and
// constants) with a fault: b1.y's lowest bit flipped (written, finite, one
// ulp wrong) in every frame i for which the includer's ONB_FAULTY(i) holds.
// tests/fault_loader.cpp gives the kernel to the real `onb check`.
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
    if (ONB_FAULTY(i)) b1.y = uintBitsToFloat(floatBitsToUint(b1.y) ^ 1u);
    uint o = range.guard + 6 * i;
    frames[o + 0] = b1.x;
    frames[o + 1] = b1.y;
    frames[o + 2] = b1.z;
    frames[o + 3] = b2.x;
    frames[o + 4] = b2.y;
    frames[o + 5] = b2.z;
}
