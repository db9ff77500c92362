// tangent_twin.comp — onb_tangent.glsl through every entry point, for
// test_hlsl.cpp, which runs it and its HLSL twin (tangent_twin.comp.hlsl) on
// the same input and asks for the same bits as each other, as the C++ twin
// and as tests/data/tangent_golden.txt. The reference is the specialization
// constant METHOD (constant_id 1), so every reference runs.
// Per element, 10 input words: p (a 32-bit word), q (a 64-bit one, low word
// first), then n, t and w of a frame to pack, as float bits. 35 output words:
//   0..6   onb_unpack_tangent_frame(p): n, t, w
//   7      onb_pack_tangent_frame(n, t, w)
//   8..9   onb_pack_tangent_frame64(n, t, w), low word first
//   10..16 onb_unpack_tangent_frame64(q): n, t, w
//   17..25 onb_unpack_tbn(p), column by column (t, b, n)
//   26..34 onb_unpack_tbn64(q)
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#define ONB_TANGENT_REFERENCE METHOD
#include "onb_tangent.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { uint words[]; };
layout(std430, binding = 1) writeonly buffer Out { uint o[]; };
layout(push_constant) uniform P { uint count; } pc;

void put_frame(uint b, vec3 n, vec3 t, float w)
{
  o[b] = floatBitsToUint(n.x); o[b + 1] = floatBitsToUint(n.y); o[b + 2] = floatBitsToUint(n.z);
  o[b + 3] = floatBitsToUint(t.x); o[b + 4] = floatBitsToUint(t.y); o[b + 5] = floatBitsToUint(t.z);
  o[b + 6] = floatBitsToUint(w);
}

void put_matrix(uint b, mat3 m)
{
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) o[b + 3 * c + r] = floatBitsToUint(m[c][r]);
}

void main()
{
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  uint a = 10u * i, b = 35u * i;
  uint p = words[a];
  uvec2 q = uvec2(words[a + 1], words[a + 2]);
  vec3 fn = uintBitsToFloat(uvec3(words[a + 3], words[a + 4], words[a + 5]));
  vec3 ft = uintBitsToFloat(uvec3(words[a + 6], words[a + 7], words[a + 8]));
  float fw = uintBitsToFloat(words[a + 9]);
  vec3 n, t;
  float w;
  onb_unpack_tangent_frame(p, n, t, w);
  put_frame(b, n, t, w);
  o[b + 7] = onb_pack_tangent_frame(fn, ft, fw);
  uvec2 q2 = onb_pack_tangent_frame64(fn, ft, fw);
  o[b + 8] = q2.x;
  o[b + 9] = q2.y;
  onb_unpack_tangent_frame64(q, n, t, w);
  put_frame(b + 10, n, t, w);
  put_matrix(b + 17, onb_unpack_tbn(p));
  put_matrix(b + 26, onb_unpack_tbn64(q));
}
