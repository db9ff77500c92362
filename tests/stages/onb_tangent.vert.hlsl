// Proves onb_tangent.hlsl compiles in a vertex shader (vs), the twin of
// onb_tangent.vert: one 32-bit attribute per vertex instead of a float normal
// and a float tangent with TANGENT.w.
#define ONB_TANGENT_REFERENCE ONB_METHOD_CONTINUOUS // the default, said out loud
#include "onb_tangent.hlsl"

struct VertexIn {
    [[vk::location(0)]] float3 position : POSITION;
    [[vk::location(1)]] uint tangent_frame : TANGENT; // VK_FORMAT_R32_UINT
};

struct VertexOut {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 tangent : TANGENT;
    [[vk::location(1)]] float3 bitangent : BINORMAL;
    [[vk::location(2)]] float3 normal : NORMAL;
};

struct Transform {
    float4x4 model_view_projection;
    float3x3 normal_matrix;
};
[[vk::push_constant]] ConstantBuffer<Transform> transform;

VertexOut main(VertexIn v)
{
    VertexOut o;
    float3x3 tbn = onb_unpack_tbn(v.tangent_frame); // rows t, b = w cross(n, t), n
    o.tangent = mul(transform.normal_matrix, tbn[0]);
    o.bitangent = mul(transform.normal_matrix, tbn[1]);
    o.normal = mul(transform.normal_matrix, tbn[2]);
    o.position = mul(transform.model_view_projection, float4(v.position, 1.0f));
    return o;
}
