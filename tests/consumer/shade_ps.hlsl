// shade_ps.hlsl — the consumer's pixel shader: a tangent-space normal map
// taken to world space through onb.hlsl, as a renderer's material would.
// Compiled, not run; its stage and entry point are given to onb_add_shaders
// (STAGE frag ENTRY shade), since the file name does not say them.
#include "onb.hlsl"

[[vk::binding(0, 0)]] Texture2D<float4> normal_map;
[[vk::binding(1, 0)]] SamplerState normal_sampler;

struct PixelIn {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 normal : NORMAL;
    [[vk::location(1)]] float2 uv : TEXCOORD0;
};

float4 shade(PixelIn p) : SV_Target0
{
    float3x3 frame = onb_frame(normalize(p.normal));
    float3 local = normal_map.Sample(normal_sampler, p.uv).xyz * 2.0f - 1.0f;
    float3 world = onb_to_world(frame, local);
    return float4(world * 0.5f + 0.5f, 1.0f);
}
