// shading_frames.comp.hlsl — the consumer's kernel in HLSL, the twin of
// shading_frames.comp: the same bindings, push constant and output, so the
// same host (main.cpp) runs either and holds both to onb's GLM reference.
// Stage and entry point come from the compound suffix (.comp.hlsl: compute,
// main).
#include "onb.hlsl"

struct Sample {
    float4 normal;    // xyz: unit normal
    float4 local_dir; // xyz: a direction in the frame of the normal (z along it)
};
struct Result {
    float4 b1, b2;           // onb_frame(n) rows 0 and 1
    float4 world, back;      // onb_to_world(frame, local_dir), onb_to_local(frame, world)
    float4 cont_b1, cont_b2; // onb_continuous(n)
};

[[vk::binding(0, 0)]] StructuredBuffer<Sample> samples;
[[vk::binding(1, 0)]] RWStructuredBuffer<Result> results;
struct Count {
    uint count;
};
[[vk::push_constant]] ConstantBuffer<Count> push;

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint i = id.x;
    if (i >= push.count) return;
    float3 n = samples[i].normal.xyz;
    float3x3 frame = onb_frame(n);
    float3 world = onb_to_world(frame, samples[i].local_dir.xyz);
    float3 back = onb_to_local(frame, world);
    float3 c1, c2;
    onb_continuous(n, c1, c2);
    Result r;
    r.b1 = float4(frame[0], 0.0f);
    r.b2 = float4(frame[1], 0.0f);
    r.world = float4(world, 0.0f);
    r.back = float4(back, 0.0f);
    r.cont_b1 = float4(c1, 0.0f);
    r.cont_b2 = float4(c2, 0.0f);
    results[i] = r;
}
