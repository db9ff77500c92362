// Proves onb.hlsl compiles in a geometry shader (gs): emits each triangle
// corner with the continuous frame of its normal.
#include "onb.hlsl"

struct GeomIn {
    float4 position : SV_Position;
    [[vk::location(2)]] float3 normal : NORMAL;
};

struct GeomOut {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 tangent : TANGENT;
    [[vk::location(1)]] float3 bitangent : BINORMAL;
};

[maxvertexcount(3)]
void main(triangle GeomIn corners[3], inout TriangleStream<GeomOut> stream)
{
    for (int i = 0; i < 3; ++i) {
        GeomOut o;
        o.position = corners[i].position;
        onb_continuous(normalize(corners[i].normal), o.tangent, o.bitangent);
        stream.Append(o);
    }
}
