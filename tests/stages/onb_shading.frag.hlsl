// Proves onb.hlsl compiles in a pixel shader (ps): a tangent-space normal map
// sample taken to world space through onb_frame / onb_to_world.
#include "onb.hlsl"
#include "onb.hlsl" // twice on purpose: the ONB_HLSL guard makes the second one empty

[[vk::binding(0, 0)]] Texture2D<float4> normal_map;
[[vk::binding(1, 0)]] SamplerState normal_sampler;

float4 main(float4 frag_coord : SV_Position, [[vk::location(2)]] float3 normal : NORMAL) : SV_Target0
{
    float3x3 frame = onb_frame(normalize(normal));
    float3 local = normal_map.Sample(normal_sampler, frag_coord.xy).xyz * 2.0f - 1.0f;
    float3 world = onb_to_world(frame, local);
    return float4(world * 0.5f + 0.5f, 1.0f);
}
