// Proves onb.hlsl compiles in a vertex shader (vs): builds the tangent frame
// per vertex and passes it on, as a renderer's normal-mapping path would.
#include "onb.hlsl"

struct VertexIn {
    [[vk::location(0)]] float3 position : POSITION;
    [[vk::location(1)]] float3 normal : NORMAL;
};

struct VertexOut {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 tangent : TANGENT;
    [[vk::location(1)]] float3 bitangent : BINORMAL;
    [[vk::location(2)]] float3 normal : NORMAL;
};

VertexOut main(VertexIn v)
{
    VertexOut o;
    float3 n = normalize(v.normal);
    onb_branchless(n, o.tangent, o.bitangent);
    o.normal = n;
    o.position = float4(v.position, 1.0f);
    return o;
}
