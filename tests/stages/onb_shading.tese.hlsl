// Proves onb.hlsl compiles in a domain shader (ds): interpolates the patch's
// normal and rebuilds the frame at each generated vertex.
#include "onb.hlsl"

struct HullOut {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 tangent : TANGENT;
    [[vk::location(2)]] float3 normal : NORMAL;
};

struct PatchFactors {
    float edges[3] : SV_TessFactor;
    float inside : SV_InsideTessFactor;
};

struct DomainOut {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 tangent : TANGENT;
    [[vk::location(1)]] float3 bitangent : BINORMAL;
};

[domain("tri")]
DomainOut main(PatchFactors factors, float3 uvw : SV_DomainLocation, const OutputPatch<HullOut, 3> patch)
{
    DomainOut o;
    float3 n = normalize(uvw.x * patch[0].normal + uvw.y * patch[1].normal + uvw.z * patch[2].normal);
    o.position = uvw.x * patch[0].position + uvw.y * patch[1].position + uvw.z * patch[2].position;
    onb_hughes_moller(n, o.tangent, o.bitangent);
    return o;
}
