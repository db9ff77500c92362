// onb_bench_stream.comp — `onb bench` streaming kernel: one frame per input
// normal, read from and written to storage buffers, in one of several buffer
// layouts, or (COPY) the same loads and stores without the frame math, which
// is the speed of light for that layout.
//
// Layouts (constant_id 2), N elements, b = binding:
//   0 packed:   b0 = N float triples (12 B), b1 = N x 6 floats (24 B); 1 per invocation
//   1 vec4:     b0 = N vec4 (16 B, w unused), b1 = 2N vec4 (b1, b2; 32 B); 1 per invocation
//   2 packed4:  as packed, 4 elements per invocation as 3 vec4 loads and 6 vec4
//               stores (N % 4 == 0): fewer, wider memory operations
//   3 soa:      b0 = x[N] y[N] z[N], b1 = six arrays of N; 1 per invocation
//   4 packed8:  as packed4, two groups of 4 per invocation (N % 8 == 0), to see
//               whether per-invocation overhead still counts
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const int LAYOUT = 0;
layout(constant_id = 3) const bool COPY = false;

layout(std430, set = 0, binding = 0) readonly buffer InF { float in_f[]; };
layout(std430, set = 0, binding = 0) readonly buffer InV { vec4 in_v[]; };
layout(std430, set = 0, binding = 1) writeonly buffer OutF { float out_f[]; };
layout(std430, set = 0, binding = 1) writeonly buffer OutV { vec4 out_v[]; };

layout(push_constant) uniform Range {
    uint first; // invocation index of this dispatch's first invocation
    uint count; // elements in the buffers
} range;

// The copy kernel stores what it loaded (n twice), so it has the same
// memory operations as the frame kernel and no arithmetic.
void frame(vec3 n, out vec3 b1, out vec3 b2)
{
    if (COPY) {
        b1 = n;
        b2 = n;
    } else {
        onb_method(n, b1, b2);
    }
}

// Elements 4g .. 4g+3 of the packed buffers: 3 vec4 loads, 6 vec4 stores.
void group4(uint g, uint N)
{
    if (4 * g >= N) return;
    vec4 a = in_v[3 * g], b = in_v[3 * g + 1], c = in_v[3 * g + 2];
    vec3 b1, b2, c1, c2, d1, d2, e1, e2;
    frame(a.xyz, b1, b2);
    frame(vec3(a.w, b.xy), c1, c2);
    frame(vec3(b.zw, c.x), d1, d2);
    frame(c.yzw, e1, e2);
    out_v[6 * g + 0] = vec4(b1, b2.x);
    out_v[6 * g + 1] = vec4(b2.yz, c1.xy);
    out_v[6 * g + 2] = vec4(c1.z, c2);
    out_v[6 * g + 3] = vec4(d1, d2.x);
    out_v[6 * g + 4] = vec4(d2.yz, e1.xy);
    out_v[6 * g + 5] = vec4(e1.z, e2);
}

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    uint N = range.count;
    vec3 b1, b2;
    if (LAYOUT == 1) {
        if (i >= N) return;
        frame(in_v[i].xyz, b1, b2);
        out_v[2 * i] = vec4(b1, 0.0);
        out_v[2 * i + 1] = vec4(b2, 0.0);
    } else if (LAYOUT == 2) {
        group4(i, N);
    } else if (LAYOUT == 4) {
        group4(2 * i, N);
        group4(2 * i + 1, N);
    } else if (LAYOUT == 3) {
        if (i >= N) return;
        frame(vec3(in_f[i], in_f[N + i], in_f[2 * N + i]), b1, b2);
        out_f[i] = b1.x;
        out_f[N + i] = b1.y;
        out_f[2 * N + i] = b1.z;
        out_f[3 * N + i] = b2.x;
        out_f[4 * N + i] = b2.y;
        out_f[5 * N + i] = b2.z;
    } else {
        if (i >= N) return;
        frame(vec3(in_f[3 * i], in_f[3 * i + 1], in_f[3 * i + 2]), b1, b2);
        uint o = 6 * i;
        out_f[o + 0] = b1.x;
        out_f[o + 1] = b1.y;
        out_f[o + 2] = b1.z;
        out_f[o + 3] = b2.x;
        out_f[o + 4] = b2.y;
        out_f[o + 5] = b2.z;
    }
}
