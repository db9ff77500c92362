// onb_unpack_all.comp — decodes 32-bit words base + k * stride (k < count,
// wrapping mod 2^32) and folds what it finds into three counters, for
// `onb pack-accuracy --exhaustive` (stride 1, every word) and its CI-sized
// test (a larger stride). No frame is written back.
//   result[0]: the largest deviation, as float bits (atomicMax: the bits of
//              non-negative floats order like the floats), of the frame
//              (t, b, n) from orthonormal: max of | |v|^2 - 1 | over n, t, b
//              and |n.t|, |n.b|, |t.b|, computed in float;
//   result[1]: frames with a NaN or Inf component;
//   result[2]: frames with w not exactly +1 or -1.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.glsl"

layout(local_size_x_id = 0) in;

layout(std430, set = 0, binding = 0) buffer Result { uint result[]; };

layout(push_constant) uniform Range {
    uint first;  // index k of this dispatch's first invocation
    uint count;  // k < count
    uint base;   // first word
    uint stride; // words apart
} range;

shared uint group_max, group_nonfinite, group_bad_w;

void main()
{
    if (gl_LocalInvocationIndex == 0u) {
        group_max = 0u;
        group_nonfinite = 0u;
        group_bad_w = 0u;
    }
    barrier();
    uint k = range.first + gl_GlobalInvocationID.x;
    if (k < range.count) {
        uint p = range.base + k * range.stride;
        vec3 n, t;
        float w;
        onb_unpack_tangent_frame(p, n, t, w);
        vec3 b = w * cross(n, t); // as onb_unpack_tbn
        bool finite = !(any(isnan(t)) || any(isinf(t)) || any(isnan(b)) || any(isinf(b)) || any(isnan(n)) ||
                        any(isinf(n)));
        float d = max(max(abs(dot(n, n) - 1.0), abs(dot(t, t) - 1.0)), abs(dot(b, b) - 1.0));
        d = max(d, max(max(abs(dot(n, t)), abs(dot(n, b))), abs(dot(t, b))));
        if (!finite) atomicAdd(group_nonfinite, 1u);
        else atomicMax(group_max, floatBitsToUint(d));
        if (w != 1.0 && w != -1.0) atomicAdd(group_bad_w, 1u);
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u) {
        atomicMax(result[0], group_max);
        atomicAdd(result[1], group_nonfinite);
        atomicAdd(result[2], group_bad_w);
    }
}
