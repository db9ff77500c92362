// onb_bench_alu.comp — `onb bench` ALU-bound kernel: each invocation makes
// ITERS unit normals in registers from a hash of its index, builds their
// frames and folds them into one vec4 it stores, so the compiler can drop
// nothing and memory traffic is one store per ITERS frames. NULL_METHOD keeps
// everything but the frame math (b1 = b2 = n); the difference per frame is
// the method's net cost.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool NULL_METHOD = false;
layout(constant_id = 3) const uint ITERS = 64;

layout(std430, set = 0, binding = 0) writeonly buffer Sums { vec4 sums[]; };

layout(push_constant) uniform Params {
    uint seed;
} params;

// A cheap integer hash (Wang-style xorshift-multiply): enough to make the
// inputs unpredictable to the compiler; quality does not matter here.
uint hash(uint x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

void main()
{
    uint i = gl_GlobalInvocationID.x;
    uint h = hash(i ^ params.seed);
    vec3 acc = vec3(0.0);
    for (uint k = 0; k < ITERS; ++k) {
        // Three signed floats in [-1, 1) from one 32-bit state, then stepped.
        h = hash(h + k);
        vec3 p = vec3(ivec3(int(h), int(h << 11), int(h << 22))) * (1.0 / 2147483648.0);
        vec3 n = normalize(p + vec3(0.0, 0.0, 1e-3));
        vec3 b1, b2;
        if (NULL_METHOD) {
            b1 = n;
            b2 = n;
        } else {
            onb_method(n, b1, b2);
        }
        acc += b1 + b2.yzx;
    }
    sums[i] = vec4(acc, 0.0);
}
