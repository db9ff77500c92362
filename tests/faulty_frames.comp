// faulty_frames.comp — onb_frames.comp with faults chosen by specialization
// constants, for tests/test_faults.cpp: proves that FramesKernel's poison and
// guard checks catch a device that skips an element or writes outside its
// range. The writes stay inside the buffer (the guards are part of it), so
// the validation layer has nothing to say: only FramesKernel can notice.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"

layout(local_size_x_id = 0) in;

// 0 none, 1 skip element FAULT_INDEX, 2 also write the element one past the
// last, 3 also write the element before the first, 4 write only five of the
// six words of element FAULT_INDEX, 5 element FAULT_INDEX's b1.y one ulp off
// (flip its lowest bit: written, finite, wrong), 6 element FAULT_INDEX's zero
// components of b1 negated (+0 for -0 and back). 5 and 6 pass the runner's
// checks: only the comparison with the reference can catch them.
layout(constant_id = 2) const uint FAULT = 0;
layout(constant_id = 3) const uint FAULT_INDEX = 0;

layout(std430, set = 0, binding = 0) readonly buffer Normals { float normals[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Frames { float frames[]; };

layout(push_constant) uniform Range {
    uint first;
    uint count;
    uint guard;
} range;

void write_frame(uint o, vec3 b1, vec3 b2, bool last_word)
{
    frames[o + 0] = b1.x;
    frames[o + 1] = b1.y;
    frames[o + 2] = b1.z;
    frames[o + 3] = b2.x;
    frames[o + 4] = b2.y;
    if (last_word) frames[o + 5] = b2.z;
}

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    if (FAULT == 1 && i == FAULT_INDEX) return;
    vec3 n = vec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    vec3 b1, b2;
    onb_method(n, b1, b2);
    if (FAULT == 5 && i == FAULT_INDEX) b1.y = uintBitsToFloat(floatBitsToUint(b1.y) ^ 1u);
    if (FAULT == 6 && i == FAULT_INDEX) b1 = mix(b1, -b1, equal(b1, vec3(0.0)));
    write_frame(range.guard + 6 * i, b1, b2, !(FAULT == 4 && i == FAULT_INDEX));
    if (FAULT == 2 && i == range.count - 1) write_frame(range.guard + 6 * range.count, b1, b2, true);
    if (FAULT == 3 && i == 0) write_frame(range.guard - 6, b1, b2, true);
}
