// tangent_twin.comp.hlsl — the HLSL twin of tangent_twin.comp (same bindings,
// push constant and 17 output words per input word), through onb_tangent.hlsl.
#include "onb_tangent.hlsl"
[[vk::binding(0, 0)]] StructuredBuffer<uint> words;
[[vk::binding(1, 0)]] RWStructuredBuffer<uint> o;
struct P { uint count; };
[[vk::push_constant]] ConstantBuffer<P> pc;
[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID) {
  uint i = id.x; if (i >= pc.count) return;
  float3 n, t; float w; onb_unpack_tangent_frame(words[i], n, t, w);
  uint b = 17u * i;
  o[b+0]=asuint(n.x); o[b+1]=asuint(n.y); o[b+2]=asuint(n.z);
  o[b+3]=asuint(t.x); o[b+4]=asuint(t.y); o[b+5]=asuint(t.z); o[b+6]=asuint(w);
  float3 n2 = n * 1.5f + float3(1e-3f, 0.0f, -2e-3f); float3 t2 = t + n * 0.25f;
  o[b+7] = onb_pack_tangent_frame(n2, t2, -w);
  uint2 q = onb_pack_tangent_frame64(n2, t2, w); o[b+8]=q.x; o[b+9]=q.y;
  onb_unpack_tangent_frame64(uint2(words[i] * 2654435761u, words[i]), n, t, w);
  o[b+10]=asuint(n.x); o[b+11]=asuint(n.y); o[b+12]=asuint(n.z);
  o[b+13]=asuint(t.x); o[b+14]=asuint(t.y); o[b+15]=asuint(t.z);
  float3x3 m = onb_unpack_tbn(words[i]); o[b+16]=asuint(mul(float3(0.25f, -0.5f, 1.0f), m).y);
}
