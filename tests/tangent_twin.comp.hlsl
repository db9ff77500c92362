// tangent_twin.comp.hlsl — the HLSL twin of tangent_twin.comp (same bindings,
// push constant, METHOD constant, 10 input and 35 output words per element),
// through onb_tangent.hlsl. Its float3x3 rows are t, b, n, so m[c][r] here is
// m[c][r] there: the same words.
#include "onb.hlsl"
#include "onb_method.hlsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.hlsl"
[[vk::binding(0, 0)]] StructuredBuffer<uint> words;
[[vk::binding(1, 0)]] RWStructuredBuffer<uint> o;
struct P { uint count; };
[[vk::push_constant]] ConstantBuffer<P> pc;

void put_frame(uint b, float3 n, float3 t, float w)
{
  o[b] = asuint(n.x); o[b + 1] = asuint(n.y); o[b + 2] = asuint(n.z);
  o[b + 3] = asuint(t.x); o[b + 4] = asuint(t.y); o[b + 5] = asuint(t.z);
  o[b + 6] = asuint(w);
}

void put_matrix(uint b, float3x3 m)
{
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) o[b + 3 * c + r] = asuint(m[c][r]);
}

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
  uint i = id.x;
  if (i >= pc.count) return;
  uint a = 10u * i, b = 35u * i;
  uint p = words[a];
  uint2 q = uint2(words[a + 1], words[a + 2]);
  float3 fn = asfloat(uint3(words[a + 3], words[a + 4], words[a + 5]));
  float3 ft = asfloat(uint3(words[a + 6], words[a + 7], words[a + 8]));
  float fw = asfloat(words[a + 9]);
  float3 n, t;
  float w;
  onb_unpack_tangent_frame(p, n, t, w);
  put_frame(b, n, t, w);
  o[b + 7] = onb_pack_tangent_frame(fn, ft, fw);
  uint2 q2 = onb_pack_tangent_frame64(fn, ft, fw);
  o[b + 8] = q2.x;
  o[b + 9] = q2.y;
  onb_unpack_tangent_frame64(q, n, t, w);
  put_frame(b + 10, n, t, w);
  put_matrix(b + 17, onb_unpack_tbn(p));
  put_matrix(b + 26, onb_unpack_tbn64(q));
}
