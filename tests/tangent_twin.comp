// tangent_twin.comp — onb_tangent.glsl through every entry point, for test_hlsl.cpp,
// which runs it and its HLSL twin (tangent_twin.comp.hlsl) on the same words and
// asks for the same bits. Per input word p, 17 output words: unpack(p) as n, t,
// w; pack and pack64 of a perturbed non-unit frame; unpack64 of a 64-bit word
// made from p; one component of unpack_tbn(p) times a vector.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb_tangent.glsl"
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer In { uint words[]; };
layout(std430, binding = 1) writeonly buffer Out { uint o[]; };
layout(push_constant) uniform P { uint count; } pc;
void main() {
  uint i = gl_GlobalInvocationID.x; if (i >= pc.count) return;
  vec3 n, t; float w; onb_unpack_tangent_frame(words[i], n, t, w);
  uint b = 17u * i;
  o[b+0]=floatBitsToUint(n.x); o[b+1]=floatBitsToUint(n.y); o[b+2]=floatBitsToUint(n.z);
  o[b+3]=floatBitsToUint(t.x); o[b+4]=floatBitsToUint(t.y); o[b+5]=floatBitsToUint(t.z); o[b+6]=floatBitsToUint(w);
    // pack a perturbed, non-unit frame
  vec3 n2 = n * 1.5 + vec3(1e-3, 0.0, -2e-3); vec3 t2 = t + n * 0.25;
  o[b+7] = onb_pack_tangent_frame(n2, t2, -w);
  uvec2 q = onb_pack_tangent_frame64(n2, t2, w); o[b+8]=q.x; o[b+9]=q.y;
  onb_unpack_tangent_frame64(uvec2(words[i] * 2654435761u, words[i]), n, t, w);
  o[b+10]=floatBitsToUint(n.x); o[b+11]=floatBitsToUint(n.y); o[b+12]=floatBitsToUint(n.z);
  o[b+13]=floatBitsToUint(t.x); o[b+14]=floatBitsToUint(t.y); o[b+15]=floatBitsToUint(t.z);
  mat3 m = onb_unpack_tbn(words[i]); o[b+16]=floatBitsToUint((m * vec3(0.25, -0.5, 1.0)).y);
}
