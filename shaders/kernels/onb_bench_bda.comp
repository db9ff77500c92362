// onb_bench_bda.comp — `onb bench`'s packed4 streaming kernel (as in
// onb_bench_stream.comp, LAYOUT 2) with its storage reached through buffer
// device addresses (GL_EXT_buffer_reference) given in push constants instead
// of descriptor bindings: issue 13's question whether the descriptor path
// costs anything in the copy kernel. Same loads, stores and frame math, so
// its output must equal the descriptor kernel's bit for bit.
//
// Push constants: first invocation, element count, then the addresses of the
// input (N float triples, 12 B) and output (N x 6 floats, 24 B) as uvec2
// (low, high words), so no shaderInt64 is needed.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
#include "onb.glsl"
#include "onb_method.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const bool COPY = false;

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer InV { vec4 v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) writeonly buffer OutV { vec4 v[]; };

layout(push_constant) uniform Range {
    uint first; // invocation index of this dispatch's first invocation
    uint count; // elements in the buffers
    uvec2 src;  // InV address
    uvec2 dst;  // OutV address
} range;

// The copy kernel stores n twice, as onb_bench_stream.comp's does.
void frame(vec3 n, out vec3 b1, out vec3 b2)
{
    if (COPY) {
        b1 = n;
        b2 = n;
    } else {
        onb_method(n, b1, b2);
    }
}

// Elements 4g .. 4g+3: 3 vec4 loads, 6 vec4 stores.
void main()
{
    uint g = range.first + gl_GlobalInvocationID.x;
    if (4 * g >= range.count) return;
    InV src = InV(range.src);
    OutV dst = OutV(range.dst);
    vec4 a = src.v[3 * g], b = src.v[3 * g + 1], c = src.v[3 * g + 2];
    vec3 b1, b2, c1, c2, d1, d2, e1, e2;
    frame(a.xyz, b1, b2);
    frame(vec3(a.w, b.xy), c1, c2);
    frame(vec3(b.zw, c.x), d1, d2);
    frame(c.yzw, e1, e2);
    dst.v[6 * g + 0] = vec4(b1, b2.x);
    dst.v[6 * g + 1] = vec4(b2.yz, c1.xy);
    dst.v[6 * g + 2] = vec4(c1.z, c2);
    dst.v[6 * g + 3] = vec4(d1, d2.x);
    dst.v[6 * g + 4] = vec4(d2.yz, e1.xy);
    dst.v[6 * g + 5] = vec4(e1.z, e2);
}
