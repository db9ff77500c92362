// onb_bench_alu.glsl — the body of `onb bench`'s ALU-bound kernels
// (onb_bench_alu.comp, and onb_bench_alu_contracted.comp, which includes
// onb.glsl with ONB_ALLOW_CONTRACTION to measure what `precise` costs): each
// invocation makes ITERS unit normals in registers (a hash of its index, then
// rotated by a fixed step), builds their frames and folds them into one vec4
// it stores, so the compiler can drop nothing and memory traffic is one store
// per ITERS frames. NULL_METHOD keeps everything but the frame math (b1 = b2
// = n); the difference per frame is the method's net cost. Include it after
// onb.glsl and onb_method.glsl.
#ifndef ONB_BENCH_ALU_GLSL
#define ONB_BENCH_ALU_GLSL

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const bool NULL_METHOD = false;
layout(constant_id = 3) const uint ITERS = 64; // a multiple of 4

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

// A fixed rotation (about y by 1.3, then x by 0.7; columns): applied to the
// normal each step, it keeps |n| = 1 (to rounding) and walks n over the
// sphere, so every lane sees new hemispheres, at 15 flops a frame instead of
// a hash and a normalize per frame (which made the null kernel 3 ns/frame and
// buried the methods' net costs in its noise).
const mat3 STEP = mat3(0.267498829, 0.620741226, -0.736969950,
                       0.000000000, 0.764842187, 0.644217687,
                       0.963558185, -0.172327477, 0.204594389);

// One frame of chain n, folded into its accumulator.
void frame_into(vec3 n, inout vec3 acc)
{
    vec3 b1, b2;
    if (NULL_METHOD) {
        b1 = n;
        b2 = n;
    } else {
        onb_method(n, b1, b2);
    }
    acc += b1 + b2.yzx;
}

void main()
{
    uint i = gl_GlobalInvocationID.x;
    uint h = hash(i ^ params.seed);
    // Three signed floats in [-1, 1) from one 32-bit hash, normalised once.
    vec3 p = vec3(ivec3(int(h), int(h << 11), int(h << 22))) * (1.0 / 2147483648.0);
    vec3 n0 = normalize(p + vec3(0.0, 0.0, 1e-3));
    // Four independent chains: one alone would be latency-bound (each step
    // waits for the last), hiding the methods' work in its stalls; four give
    // the core independent work, so the net cost is throughput.
    vec3 n1 = n0.yzx, n2 = n0.zxy, n3 = -n0;
    vec3 a0 = vec3(0.0), a1 = vec3(0.0), a2 = vec3(0.0), a3 = vec3(0.0);
    for (uint k = 0; k < ITERS / 4; ++k) {
        n0 = STEP * n0;
        n1 = STEP * n1;
        n2 = STEP * n2;
        n3 = STEP * n3;
        frame_into(n0, a0);
        frame_into(n1, a1);
        frame_into(n2, a2);
        frame_into(n3, a3);
    }
    sums[i] = vec4(a0 + a1 + a2 + a3, 0.0);
}

#endif // ONB_BENCH_ALU_GLSL
