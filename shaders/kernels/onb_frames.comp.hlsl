// onb_frames.comp.hlsl — the HLSL twin of onb_frames.comp, run by the same host
// code (src/gpu/frames_kernel.cpp) with the same bindings, push constants and
// method constant (constant_id 1): one frame per input normal. Input: tightly packed
// float triples; output: six floats per frame (b1x b1y b1z b2x b2y b2z).
// Compiled as compute, entry point main (the compound suffix .comp.hlsl).
#include "onb.hlsl"
#include "onb_method.hlsl"

// The one difference from onb_frames.comp: the workgroup size is fixed here,
// not specialization constant 0. HLSL has no way to give [numthreads] a
// specialization constant (DXC refuses one), and glslang 12 crashes on
// [numthreads(C, 1, 1)] with C a [[vk::constant_id]] constant. The runner reads
// this size back from the module (OpExecutionMode LocalSize).

[[vk::binding(0, 0)]] StructuredBuffer<float> normals;
[[vk::binding(1, 0)]] RWStructuredBuffer<float> frames;

struct Range {
    uint first; // index of this dispatch's first element in the buffers
    uint count; // elements in the buffers
    uint guard; // words of guard before the first frame in frames
};
[[vk::push_constant]] ConstantBuffer<Range> range;

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint i = range.first + id.x;
    if (i >= range.count) return;
    float3 n = float3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    float3 b1, b2;
    onb_method(n, b1, b2);
    uint o = range.guard + 6 * i;
    frames[o + 0] = b1.x;
    frames[o + 1] = b1.y;
    frames[o + 2] = b1.z;
    frames[o + 3] = b2.x;
    frames[o + 4] = b2.y;
    frames[o + 5] = b2.z;
}
