// onb_accuracy.comp — the paper's protocol fused: make unit vectors from a
// counter-based generator, build each frame, score it with footnote 1 in
// double, and reduce per invocation (ITEMS samples each; the host adds the
// partials up). Method and generator are specialization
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
    // The loop bound is the same for every invocation but the last ones, and
    // the body has no data-dependent branch: lavapipe runs it as plain SIMD.
    uint limit = first < job.count ? min(ITEMS, job.count - first) : 0u;
    for (uint k = 0u; k < limit; ++k) {
        uint local_index = first + k;
        uint lo = job.base_lo + local_index;
        uint hi = job.base_hi + (lo < job.base_lo ? 1u : 0u);
        vec3 n = onb_generate(GENERATOR, job.seed, lo, hi);
        vec3 b1, b2;
        onb_method(n, b1, b2);
        bool finite = finite3(b1) && finite3(b2);
        dvec3 N = dvec3(n), U = dvec3(b1), V = dvec3(b2);
        double en = length_minus_one(N), eu = length_minus_one(U), ev = length_minus_one(V);
        double nu = dot(N, U), nv = dot(N, V), uv = dot(U, V);
        // Six times footnote 1's squared error: the division by 6 is done once, at the end.
        double e2 = finite ? en * en + eu * eu + ev * ev + nu * nu + nv * nv + uv * uv : 0.0LF;
        sum += e2;
        bool worse = finite && e2 > worst_err;
        worst_err = worse ? e2 : worst_err;
        worst = worse ? local_index : worst;
        nonfinite += finite ? 0u : 1u;
        negative += (finite && dot(cross(U, V), N) < 0.0LF) ? 1u : 0u;
    }
    // The first sample of every DUMP_STRIDE-th run is made again and written
    // out whole for the host to recompute (once per 65536 samples).
    if (first % DUMP_STRIDE == 0u && first < job.count) {
        uint lo = job.base_lo + first;
        uint hi = job.base_hi + (lo < job.base_lo ? 1u : 0u);
        vec3 n = onb_generate(GENERATOR, job.seed, lo, hi);
        vec3 b1, b2;
        onb_method(n, b1, b2);
        dumps[job.dump_base + first / DUMP_STRIDE] =
            Dump(vec4(n, 0.0), vec4(b1, uintBitsToFloat(lo)), vec4(b2, uintBitsToFloat(hi)));
    }
    // One partial per invocation: no barrier and no shared memory, which
    // lavapipe serves by running the workgroup as coroutines (slower here
    // than adding 64 times more partials on the host).
    vec4 worst_input = vec4(0.0);
    uint wlo = 0u, whi = 0u;
    if (worst != 0xffffffffu) {
        wlo = job.base_lo + worst;
        whi = job.base_hi + (wlo < job.base_lo ? 1u : 0u);
        worst_input = vec4(onb_generate(GENERATOR, job.seed, wlo, whi), 0.0);
    }
    partials[job.partial_base + gl_GlobalInvocationID.x] =
        Partial(sum / 6.0LF, worst_err < 0.0LF ? 0.0LF : sqrt(worst_err / 6.0LF), wlo, whi, negative, nonfinite,
                worst_input);
}
