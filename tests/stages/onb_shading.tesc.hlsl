// Proves onb.hlsl compiles in a hull shader (hs): passes each control point on
// with its frame; the patch-constant function picks tessellation factors from
// how far the corner frames turn (onb_to_local of one corner's b1).
#include "onb.hlsl"

struct ControlPoint {
    float4 position : SV_Position;
    [[vk::location(2)]] float3 normal : NORMAL;
};

struct HullOut {
    float4 position : SV_Position;
    [[vk::location(0)]] float3 tangent : TANGENT;
    [[vk::location(2)]] float3 normal : NORMAL;
};

struct PatchFactors {
    float edges[3] : SV_TessFactor;
    float inside : SV_InsideTessFactor;
};

PatchFactors patch_factors(InputPatch<ControlPoint, 3> patch)
{
    PatchFactors f;
    float3 b1, b2;
    onb_revised(normalize(patch[0].normal), b1, b2);
    float3x3 frame = onb_frame(normalize(patch[1].normal));
    float turn = 1.0f - abs(onb_to_local(frame, b1).x);
    f.edges[0] = f.edges[1] = f.edges[2] = 1.0f + 15.0f * turn;
    f.inside = f.edges[0];
    return f;
}

[domain("tri")]
[partitioning("integer")]
[outputtopology("triangle_cw")]
[outputcontrolpoints(3)]
[patchconstantfunc("patch_factors")]
HullOut main(InputPatch<ControlPoint, 3> patch, uint i : SV_OutputControlPointID)
{
    HullOut o;
    float3 b2;
    o.position = patch[i].position;
    o.normal = normalize(patch[i].normal);
    onb_frisvad_max(o.normal, o.tangent, b2);
    return o;
}
