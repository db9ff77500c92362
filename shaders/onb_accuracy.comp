// onb_accuracy.comp — the paper's protocol fused: make unit vectors from a
// counter-based generator, build each frame, score it with footnote 1 in
// double, and reduce per workgroup. Method and generator are specialization
// constants. Every DUMP_STRIDE-th sample is also written out whole so the host
// can recompute it on the CPU.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#include "onb_random.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const int GENERATOR = ONB_GENERATOR_DOUBLE;
layout(constant_id = 3) const uint ITEMS = 8u;        // samples per invocation
layout(constant_id = 4) const uint DUMP_STRIDE = 65536u;

struct Partial {
    double sum_squared;
    double max_error;
    uint worst_lo;
    uint worst_hi;
    uint negative_det;
    uint nonfinite;
    vec4 worst_input;
};

struct Dump {
    vec4 n;  // w: unused
    vec4 b1; // w: index_lo (bits)
    vec4 b2; // w: index_hi (bits)
};

layout(std430, set = 0, binding = 0) writeonly buffer Partials { Partial partials[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dumps { Dump dumps[]; };

layout(push_constant) uniform Job {
    uint seed;
    uint base_lo;      // 64-bit index of this dispatch's first sample
    uint base_hi;
    uint count;        // samples in this dispatch
    uint partial_base; // first Partial slot of this dispatch
    uint dump_base;    // first Dump slot of this dispatch
} job;

shared double s_sum[gl_WorkGroupSize.x];
shared double s_max[gl_WorkGroupSize.x];
shared uint s_worst[gl_WorkGroupSize.x];
shared uint s_negative[gl_WorkGroupSize.x];
shared uint s_nonfinite[gl_WorkGroupSize.x];

// |v| - 1 without a square root when |v|^2 is close to 1 (three terms of
// sqrt(1 + e) - 1, error below e^4 / 10 relative), exactly otherwise.
double length_minus_one(dvec3 v)
{
    double e = dot(v, v) - 1.0LF;
    if (abs(e) < 1.0e-3LF) return e * (0.5LF + e * (-0.125LF + e * 0.0625LF));
    return sqrt(dot(v, v)) - 1.0LF;
}

bool finite3(vec3 v)
{
    return !any(isnan(v)) && !any(isinf(v));
}

void main()
{
    uint lid = gl_LocalInvocationID.x;
    uint first = gl_GlobalInvocationID.x * ITEMS;
    double sum = 0.0LF, worst_err = -1.0LF;
    uint worst = 0xffffffffu, negative = 0u, nonfinite = 0u;
    for (uint k = 0u; k < ITEMS; ++k) {
        uint local_index = first + k;
        if (local_index >= job.count) break;
        uint lo = job.base_lo + local_index;
        uint hi = job.base_hi + (lo < job.base_lo ? 1u : 0u);
        vec3 n = onb_generate(GENERATOR, job.seed, lo, hi);
        vec3 b1, b2;
        onb_method(n, b1, b2);
        if (local_index % DUMP_STRIDE == 0u) {
            dumps[job.dump_base + local_index / DUMP_STRIDE] =
                Dump(vec4(n, 0.0), vec4(b1, uintBitsToFloat(lo)), vec4(b2, uintBitsToFloat(hi)));
        }
        if (!finite3(b1) || !finite3(b2)) {
            nonfinite++;
            continue;
        }
        dvec3 N = dvec3(n), U = dvec3(b1), V = dvec3(b2);
        double en = length_minus_one(N), eu = length_minus_one(U), ev = length_minus_one(V);
        double nu = dot(N, U), nv = dot(N, V), uv = dot(U, V);
        double e2 = (en * en + eu * eu + ev * ev + nu * nu + nv * nv + uv * uv) / 6.0LF;
        sum += e2;
        if (e2 > worst_err) {
            worst_err = e2;
            worst = local_index;
        }
        if (dot(cross(U, V), N) < 0.0LF) negative++;
    }
    s_sum[lid] = sum;
    s_max[lid] = worst_err;
    s_worst[lid] = worst;
    s_negative[lid] = negative;
    s_nonfinite[lid] = nonfinite;
    barrier();
    for (uint stride = gl_WorkGroupSize.x / 2u; stride > 0u; stride /= 2u) {
        if (lid < stride) {
            s_sum[lid] += s_sum[lid + stride];
            // Ties go to the lower index, so the answer does not depend on timing.
            double other = s_max[lid + stride];
            if (other > s_max[lid] || (other == s_max[lid] && s_worst[lid + stride] < s_worst[lid])) {
                s_max[lid] = other;
                s_worst[lid] = s_worst[lid + stride];
            }
            s_negative[lid] += s_negative[lid + stride];
            s_nonfinite[lid] += s_nonfinite[lid + stride];
        }
        barrier();
    }
    if (lid == 0u) {
        uint w = s_worst[0];
        vec4 worst_input = vec4(0.0);
        uint wlo = 0u, whi = 0u;
        if (w != 0xffffffffu) {
            wlo = job.base_lo + w;
            whi = job.base_hi + (wlo < job.base_lo ? 1u : 0u);
            worst_input = vec4(onb_generate(GENERATOR, job.seed, wlo, whi), 0.0);
        }
        partials[job.partial_base + gl_WorkGroupID.x] =
            Partial(s_sum[0], s_max[0] < 0.0LF ? 0.0LF : sqrt(s_max[0]), wlo, whi, s_negative[0], s_nonfinite[0],
                    worst_input);
    }
}
