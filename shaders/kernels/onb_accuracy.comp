// onb_accuracy.comp — the paper's protocol fused: make unit vectors from a
// counter-based generator, build each frame with every method of
// METHOD_MASK, score it with footnote 1 in double, and reduce per invocation
// and method (ITEMS samples each; the host adds the partials up). Every
// DUMP_STRIDE-th sample is also written out whole, per method, so the host
// can recompute it on the CPU.
//
// Where the time goes on lavapipe (docs/bench.md has the measurements): the
// hash is a chain of dependent 32-bit multiplies (10 cycles each on x86), so
// samples are hashed in groups of GROUP, interleaved; the vector is made once
// for all methods; the common case (first draw inside the disc, score below
// FAST_LIMIT) has no branch, no division and no double square root in its
// scoring. The rest is done once per invocation, after all its samples:
// samples whose first draw was rejected (4.6%) are drawn again and scored
// the same way, then the (sample, method) pairs left (a tiny fraction: far
// from orthonormal, left-handed, non-finite) are scored exactly. Each pair's path
// depends only on its own frame, so a method's figures do not depend on
// which methods run with it. Without AVX-512 the double work spills
// registers (8 doubles take two of AVX2's 16), which is why the fast path
// keeps little per method: its score, and no per-method bool arrays.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#include "onb_random.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const int GENERATOR = ONB_GENERATOR_DOUBLE;
layout(constant_id = 3) const uint ITEMS = 256u;      // samples per invocation, a multiple of 32, at most 256 (Marks)
layout(constant_id = 4) const uint DUMP_STRIDE = 65536u;
layout(constant_id = 5) const uint METHOD_MASK = 1u;  // bit i: score method ONB_METHOD id i
// The host sets EXACT_DRIVER on exact CPU drivers (lavapipe), where every
// float and double operation rounds as the CPU reference's, unfused. Three
// shortcuts rest on that: revised is scored as branchless (shares()); the
// host makes each worst sample's input from its index (its generator is
// the device's, bit for bit: 3% of the time on lavapipe); and the exact
// pass decides again which methods need it instead of carrying each
// method's marks (4%: onb_add_exact). A test runs lavapipe without them
// and finds the same figures, bit for bit
// (AccuracyKernel.ExactDriverShortcutsChangeNoFigure).
layout(constant_id = 6) const bool EXACT_DRIVER = false;

const uint MAX_METHODS = 8u; // every ONB_METHOD_* id (tests/parity_test.py)
const uint MARKS = EXACT_DRIVER ? 1u : MAX_METHODS; // per-method Marks (onb_add_exact)
const uint GROUP = 4u; // samples hashed together (more spills registers on AVX2/AVX-512)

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

// Slot of (invocation or dump point, method): rank of the method in METHOD_MASK.
layout(std430, set = 0, binding = 0) writeonly buffer Partials { Partial partials[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Dumps { Dump dumps[]; };

layout(push_constant) uniform Job {
    uint seed;
    uint base_lo;      // 64-bit index of this dispatch's first sample; the host
    uint base_hi;      // never lets a dispatch cross a multiple of 2^32
    uint count;        // samples in this dispatch
    uint partial_base; // first invocation slot of this dispatch
    uint dump_base;    // first dump point of this dispatch
} job;

struct Acc {
    double sum;       // six times footnote 1's squared error, summed
    double worst_err; // largest of those, -1 before the first
    double worst;     // its index in the dispatch (a double, so that its
                      // select takes the double compare's mask as it is)
    uint negative;
    uint nonfinite;
};

bool has_method(uint id)
{
    return (METHOD_MASK & (1u << id)) != 0u;
}

// revised's figures are branchless's, bit for bit, where the frames are the
// reference's (EXACT_DRIVER). Their
// frames are the same bits for every finite n but n.z = -0 (the same float
// operations up to exact sign changes), and at n.z = -0 each of revised's six
// deviations is minus or plus branchless's, rounded alike, so the scores and
// determinant signs are equal too (tests/test_accuracy.cpp checks both on the
// reference). So branchless is scored in revised's place: one frame fewer
// per sample for --method paper. Elsewhere (a GPU may round the two
// divisions differently) revised is scored itself.
bool shares()
{
    return EXACT_DRIVER && has_method(ONB_METHOD_REVISED);
}

// Whether method id's frames are made and scored.
bool scores(uint id)
{
    if (shares() && id == ONB_METHOD_REVISED) return false;
    return has_method(id) || (shares() && id == ONB_METHOD_BRANCHLESS);
}

// The accumulator that holds method id's figures.
uint acc_of(uint id)
{
    return shares() && id == ONB_METHOD_REVISED ? uint(ONB_METHOD_BRANCHLESS) : id;
}

uint method_rank(uint id)
{
    return uint(bitCount(METHOD_MASK & ((1u << id) - 1u)));
}

uint method_count()
{
    return uint(bitCount(METHOD_MASK));
}

// The generator's first hash, pcg4d(lo, seed, 0, salt ^ hi) of
// onb_random.glsl, with the terms that do not depend on lo formed once per
// invocation: the same integer arithmetic mod 2^32, reassociated, so the
// same bits. Cost: 7 dependent multiplies per sample instead of 9.
struct FirstHash {
    uint x;  // 1013904223 + y1 w1: added to lo * 1664525
    uint y1;
    uint w1;
};

FirstHash onb_first_hash(uint seed, uint hi)
{
    uint y1 = seed * 1664525u + 1013904223u;
    uint w1 = (0x6f6e62u ^ hi) * 1664525u + 1013904223u;
    return FirstHash(1013904223u + y1 * w1, y1, w1);
}

// onb_uniform_direction's first draw without its loop: false where both
// candidates fall outside the disc (4.6%), which the exact path redoes.
bool onb_first_direction(uvec4 r, out vec3 n)
{
    dvec4 c = dvec4(ivec4(r >> 1u)) * (1.0LF / 1073741824.0LF) - 1.0LF;
    double s1 = c.x * c.x + c.y * c.y;
    double s2 = c.z * c.z + c.w * c.w;
    bool first = s1 < 1.0LF && s1 > 0.0LF;
    bool second = s2 < 1.0LF && s2 > 0.0LF;
    double u = first ? c.x : c.z, v = first ? c.y : c.w, s = first ? s1 : s2;
    s = (first || second) ? s : 0.5LF; // keeps the rejected lanes finite
    double f = 2.0LF * sqrt(1.0LF - s);
    n = vec3(dvec3(u * f, v * f, 1.0LF - 2.0LF * s));
    return first || second;
}

// GROUP vectors of the double generator, hashed interleaved so the
// multiplies of one sample wait for each other while the others' run.
void onb_first_directions(FirstHash h, uint lo, out vec3 n[GROUP], out bool valid[GROUP])
{
    uvec4 r[GROUP];
    const uint a = 1664525u, b = 1013904223u;
    for (uint j = 0u; j < GROUP; ++j) r[j].x = (lo + j) * a + h.x;
    for (uint j = 0u; j < GROUP; ++j) r[j].y = h.y1 + b * r[j].x;
    for (uint j = 0u; j < GROUP; ++j) r[j].z = b + r[j].x * r[j].y;
    for (uint j = 0u; j < GROUP; ++j) r[j].w = h.w1 + r[j].y * r[j].z;
    for (uint j = 0u; j < GROUP; ++j) r[j] ^= r[j] >> 16u;
    for (uint j = 0u; j < GROUP; ++j) r[j].x += r[j].y * r[j].w;
    for (uint j = 0u; j < GROUP; ++j) r[j].y += r[j].z * r[j].x;
    for (uint j = 0u; j < GROUP; ++j) r[j].z += r[j].x * r[j].y;
    for (uint j = 0u; j < GROUP; ++j) r[j].w += r[j].y * r[j].z;
    for (uint j = 0u; j < GROUP; ++j) valid[j] = onb_first_direction(r[j], n[j]);
}

// The vector of a sample whose first draw was rejected: onb_generate, with
// the double generator's loop started at its second draw.
vec3 onb_redraw(uint lo)
{
    if (GENERATOR != ONB_GENERATOR_DOUBLE) return onb_generate(GENERATOR, job.seed, lo, job.base_hi);
    for (uint k = 1u;; ++k) {
        uvec4 r = onb_draw(job.seed, lo, job.base_hi, k, 0x6f6e62u);
        dvec4 c = dvec4(ivec4(r >> 1u)) * (1.0LF / 1073741824.0LF) - 1.0LF;
        double s1 = c.x * c.x + c.y * c.y;
        double s2 = c.z * c.z + c.w * c.w;
        bool first = s1 < 1.0LF && s1 > 0.0LF;
        bool second = s2 < 1.0LF && s2 > 0.0LF;
        if (first || second) {
            double u = first ? c.x : c.z, v = first ? c.y : c.w, s = first ? s1 : s2;
            double f = 2.0LF * sqrt(1.0LF - s);
            return vec3(dvec3(u * f, v * f, 1.0LF - 2.0LF * s));
        }
    }
}

// |v| - 1 from e = |v|^2 - 1 (exact products, two roundings in double):
// three terms of sqrt(1 + e) - 1, error below e^4 / 10 relative; only used
// for |e| < 1e-3 (FAST_LIMIT below makes sure).
double onb_series_minus_one(double e)
{
    return e * (0.5LF + e * (-0.125LF + e * 0.0625LF));
}

// |v| - 1 for any v, as the CPU reference computes it (onb/metrics.hpp).
double onb_exact_minus_one(dvec3 v)
{
    double d = dot(v, v);
    return (d - 1.0LF) / (sqrt(d) + 1.0LF);
}

// Fast-path scores at or above this (or NaN) are redone exactly. Below it,
// every deviation is below sqrt(FAST_LIMIT) = 3.2e-4, so each |v|^2 - 1 is
// below 6.4e-4 (the series is monotonic) and the frame is orthonormal to
// 1e-3: its determinant is +-1 within 1e-2 and its sign in float is certain.
const double FAST_LIMIT = 1.0e-7LF;

// A value that sends a lane to the exact path: any score made from it is
// at least 1 (a float 2 where a unit component is expected).
const float POISON = 2.0;

// Methods whose frames are right-handed wherever the fast path takes them,
// so that it need not compute their determinant (--method paper: 3-7% of
// the kernel's CPU time with AVX2, 13% with AVX-512; docs/bench.md).
// The fast path bounds every deviation by 3.2e-4: |n|, |b1|, |b2| within
// 3.2e-4 of 1, the dot products below it. Branchless and revised: in exact
// arithmetic det[b1 b2 n] = (r^2 + |z|) / (1 + |z|) for any n (r = |n|),
// which lies between r^2 and 1, and each component of the float frame is
// within a few 1e-7 of it (|a| <= 1), so det > 0.99. Hughes-Moller and Stark:
// one vector is the float cross product of the other, v, with n (b1 of
// b2, b2 of b1), so det is |v|^2 |n|^2 - (v.n)^2 (> 0.998) up to that
// product's rounding.
// tests/test_accuracy.cpp checks the claim on the reference
// (AccuracyKernel.FastPathFramesOfRightHandedMethodsAreRightHanded).
bool right_handed(uint id)
{
    return id == ONB_METHOD_BRANCHLESS || id == ONB_METHOD_REVISED || id == ONB_METHOD_HUGHES_MOLLER ||
           id == ONB_METHOD_STARK;
}

// Six times footnote 1's squared error of a frame, from en2 = (|n| - 1)^2
// (the same for every method): at or above FAST_LIMIT where the frame must
// be scored exactly (left-handed, too far from orthonormal, or not finite).
// Same operations, in the same order, as onb_score_exact's double sums.
// check_det: false for right_handed() methods.
double onb_score_fast(vec3 n, vec3 b1, vec3 b2, dvec3 N, double en2, bool check_det)
{
    if (check_det) {
        // Left-handed (or NaN) frames are counted by the exact path.
        // (Its sign is all that is used: fma, fused or not, is exact enough.)
        vec3 c = vec3(fma(b1.y, b2.z, -b1.z * b2.y), fma(b1.z, b2.x, -b1.x * b2.z), fma(b1.x, b2.y, -b1.y * b2.x));
        float det = fma(c.x, n.x, fma(c.y, n.y, c.z * n.z));
        b1.x = det > 0.0 ? b1.x : POISON;
    }
    dvec3 U = dvec3(b1), V = dvec3(b2);
    double eu = onb_series_minus_one(dot(U, U) - 1.0LF), ev = onb_series_minus_one(dot(V, V) - 1.0LF);
    double nu = dot(N, U), nv = dot(N, V), uv = dot(U, V);
    return en2 + eu * eu + ev * ev + nu * nu + nv * nv + uv * uv;
}

// The same for any frame, all in double; the worst index breaks ties
// towards the lower index, as the in-order fast path does.
void onb_score_exact(vec3 n, vec3 b1, vec3 b2, uint index, inout Acc a)
{
    dvec3 N = dvec3(n), U = dvec3(b1), V = dvec3(b2);
    double en = onb_exact_minus_one(N), eu = onb_exact_minus_one(U), ev = onb_exact_minus_one(V);
    double nu = dot(N, U), nv = dot(N, V), uv = dot(U, V);
    double e2 = en * en + eu * eu + ev * ev + nu * nu + nv * nv + uv * uv;
    if (!(e2 < 1.0e300LF)) { // NaN or infinity: some component is not finite
        a.nonfinite += 1u;
        return;
    }
    a.sum += e2;
    double i = double(index);
    if (e2 > a.worst_err || (e2 == a.worst_err && i < a.worst)) {
        a.worst_err = e2;
        a.worst = i;
    }
    a.negative += dot(cross(U, V), N) < 0.0LF ? 1u : 0u;
}

// Adds a fast-path score; false where the sample must be redone exactly
// for this method (nothing added then). In index order a strictly larger
// score wins; out of order (the redrawn samples, after the invocation's
// last block), a tie goes to the lower index, as everywhere else.
bool onb_add_score(double e2, double index, bool in_order, inout Acc a)
{
    bool fast = e2 < FAST_LIMIT;
    double e2f = fast ? e2 : -1.0LF;
    a.sum += max(e2f, 0.0LF);
    bool worse = e2f > a.worst_err || (!in_order && e2f == a.worst_err && index < a.worst);
    a.worst_err = worse ? e2f : a.worst_err;
    a.worst = worse ? index : a.worst;
    return fast;
}

// One sample on the fast path for every scored method; redo[m] gets `bit`
// where method m must score it exactly. A poisoned n (not ok: rejected by
// the first draw, or outside the block) goes to the exact path for every
// method.
void onb_add_fast(vec3 n, bool ok, double index, uint bit, bool in_order, inout Acc acc[MAX_METHODS],
                  inout uint redo[MAX_METHODS])
{
    n.x = ok ? n.x : POISON;
    dvec3 N = dvec3(n);
    double en = onb_series_minus_one(dot(N, N) - 1.0LF);
    double en2 = en * en;
    for (uint m = 0u; m < MAX_METHODS; ++m) {
        if (!scores(m)) continue;
        vec3 b1, b2;
        onb_method_id(int(m), n, b1, b2);
        double e2 = onb_score_fast(n, b1, b2, N, en2, !right_handed(m));
        redo[m] |= onb_add_score(e2, index, in_order, acc[m]) ? 0u : bit;
    }
}

// Samples of an invocation marked for later (at most 256): bit k of word w
// is sample 32 w + k; words 0-3 in lo, 4-7 in hi. Two vectors, not an
// array: lavapipe indexes private arrays lane by lane (method_marks, below,
// is one, but lavapipe never keeps it).
struct Marks {
    uvec4 lo;
    uvec4 hi;
};

// Sets block b's word (of 8) to bits; each block is set once, before any onb_mark.
void onb_mark_block(inout Marks s, uint b, uint bits)
{
    if (b < 4u) s.lo[b] = bits;
    else s.hi[b - 4u] = bits;
}

// Where `on`, marks sample p.
void onb_mark(inout Marks s, uint p, bool on)
{
    uint bit = on ? 1u << (p & 31u) : 0u, w = (p >> 5u) & 3u;
    if (p < 128u) s.lo[w] |= bit;
    else s.hi[w] |= bit;
}

bool onb_any(Marks s)
{
    return any(notEqual(s.lo | s.hi, uvec4(0u)));
}

// Takes the lowest marked sample out of s.
uint onb_take(inout Marks s)
{
    bool low = any(notEqual(s.lo, uvec4(0u)));
    uvec4 v = low ? s.lo : s.hi;
    uint w = v.x != 0u ? 0u : v.y != 0u ? 1u : v.z != 0u ? 2u : 3u;
    uint bits = v[w];
    v[w] = bits & (bits - 1u);
    if (low) s.lo = v;
    else s.hi = v;
    return (low ? 0u : 128u) + 32u * w + uint(findLSB(bits));
}

bool onb_marked(Marks s, uint place)
{
    uvec4 v = place < 128u ? s.lo : s.hi;
    return (v[(place >> 5u) & 3u] & (1u << (place & 31u))) != 0u;
}

// Each method's samples for the exact pass (not kept on exact drivers).
Marks method_marks[MARKS];

// Sample `place` of the invocation exactly for each method that marked it
// (method_marks): the fast path's own decision, carried (a GPU may round or
// fuse differently where the same code is inlined twice, so deciding again
// could drop a pair or score it twice). On exact drivers, which round alike
// everywhere, the decision is made again from the same fast-path score, and
// no per-method marks are kept.
void onb_add_exact(uint first, uint place, inout Acc acc[MAX_METHODS])
{
    vec3 n = onb_generate(GENERATOR, job.seed, job.base_lo + first + place, job.base_hi);
    dvec3 N = dvec3(n);
    double en = onb_series_minus_one(dot(N, N) - 1.0LF);
    for (uint m = 0u; m < MAX_METHODS; ++m) {
        if (!scores(m)) continue;
        vec3 b1, b2;
        onb_method_id(int(m), n, b1, b2);
        bool marked = EXACT_DRIVER ? !(onb_score_fast(n, b1, b2, N, en * en, !right_handed(m)) < FAST_LIMIT)
                                   : onb_marked(method_marks[m], place);
        if (marked) onb_score_exact(n, b1, b2, first + place, acc[m]);
    }
}

// Samples [begin, end) of this invocation (at most 32) on the fast path, in
// index order. Returns the samples whose first draw was rejected (4.6%) in
// x and those that some method must score exactly in y (bit k: sample
// begin + k), and marks in method_marks (not on exact drivers) those of
// each method; all wait for the end of the invocation.
uvec2 onb_block(uint first, uint begin, uint end, FirstHash h, inout Acc acc[MAX_METHODS])
{
    uint lo0 = job.base_lo + first;
    uint redo[MAX_METHODS];
    for (uint m = 0u; m < MAX_METHODS; ++m) redo[m] = 0u;
    uint rejected = 0u;
    for (uint k = begin; k < end; k += GROUP) {
        vec3 n[GROUP];
        bool valid[GROUP];
        if (GENERATOR == ONB_GENERATOR_DOUBLE) {
            onb_first_directions(h, lo0 + k, n, valid);
        } else {
            for (uint j = 0u; j < GROUP; ++j) {
                n[j] = onb_generate(GENERATOR, job.seed, lo0 + k + j, job.base_hi);
                valid[j] = true;
            }
        }
        for (uint j = 0u; j < GROUP; ++j) {
            uint bit = 1u << (k + j - begin);
            rejected |= valid[j] ? 0u : bit;
            onb_add_fast(n[j], valid[j] && k + j < end, double(first + k + j), bit, true, acc, redo);
        }
    }
    // Samples past the end are poisoned too, but never redone.
    uint inside = end - begin == 32u ? 0xffffffffu : (1u << (end - begin)) - 1u;
    rejected &= inside;
    uint all = 0u;
    for (uint m = 0u; m < MAX_METHODS; ++m) {
        if (!scores(m)) continue;
        if (!EXACT_DRIVER) onb_mark_block(method_marks[m], begin / 32u, redo[m] & inside & ~rejected);
        all |= redo[m];
    }
    return uvec2(rejected, all & inside & ~rejected);
}

// The invocation's samples [0, limit): the fast path block by block; then
// the samples whose first draw was rejected, drawn again by the full
// generator and scored on the fast path; then the (sample, method) pairs
// left, exactly. lavapipe runs a loop's body at least once, masked, and as
// often as its busiest lane needs, so these two loops run once per
// invocation, not per block: 16.8 redraw rounds per 256 samples instead of
// 8 x 3.3 (8 lanes, 4.6% rejected), and one exact round where nearly no
// lane has any.
void onb_invocation(uint first, uint limit, inout Acc acc[MAX_METHODS])
{
    FirstHash h = onb_first_hash(job.seed, job.base_hi);
    Marks rejected = Marks(uvec4(0u), uvec4(0u)), any = rejected;
    for (uint m = 0u; m < MARKS; ++m) method_marks[m] = rejected;
    for (uint begin = 0u; begin < limit; begin += 32u) {
        uvec2 marks = onb_block(first, begin, min(begin + 32u, limit), h, acc);
        onb_mark_block(rejected, begin / 32u, marks.x);
        onb_mark_block(any, begin / 32u, marks.y);
    }
    uint lo0 = job.base_lo + first;
    while (onb_any(rejected)) {
        uint k = onb_take(rejected);
        uint redo[MAX_METHODS];
        for (uint m = 0u; m < MAX_METHODS; ++m) redo[m] = 0u;
        onb_add_fast(onb_redraw(lo0 + k), true, double(first + k), 1u, false, acc, redo);
        uint all = 0u;
        for (uint m = 0u; m < MAX_METHODS; ++m) {
            if (!scores(m)) continue;
            if (!EXACT_DRIVER) onb_mark(method_marks[m], k, redo[m] != 0u);
            all |= redo[m];
        }
        onb_mark(any, k, all != 0u);
    }
    while (onb_any(any)) onb_add_exact(first, onb_take(any), acc);
}

void main()
{
    uint first = gl_GlobalInvocationID.x * ITEMS;
    Acc acc[MAX_METHODS];
    for (uint m = 0u; m < MAX_METHODS; ++m) acc[m] = Acc(0.0LF, -1.0LF, 4294967295.0LF, 0u, 0u);
    onb_invocation(first, first < job.count ? min(ITEMS, job.count - first) : 0u, acc);

    uint slot = (job.partial_base + gl_GlobalInvocationID.x) * method_count();
    bool dump = first % DUMP_STRIDE == 0u && first < job.count;
    uint lo = job.base_lo + first;
    vec3 n = dump ? onb_generate(GENERATOR, job.seed, lo, job.base_hi) : vec3(0.0);
    for (uint m = 0u; m < MAX_METHODS; ++m) {
        if (!has_method(m)) continue;
        if (dump) {
            vec3 b1, b2;
            onb_method_id(int(m), n, b1, b2);
            dumps[(job.dump_base + first / DUMP_STRIDE) * method_count() + method_rank(m)] =
                Dump(vec4(n, 0.0), vec4(b1, uintBitsToFloat(lo)), vec4(b2, uintBitsToFloat(job.base_hi)));
        }
        // One partial per invocation and method: no barrier and no shared
        // memory, which lavapipe serves by running the workgroup as
        // coroutines.
        Acc a = acc[acc_of(m)];
        vec4 worst_input = vec4(0.0);
        uint wlo = 0u;
        if (a.worst_err >= 0.0LF) wlo = job.base_lo + uint(a.worst);
        if (!EXACT_DRIVER && a.worst_err >= 0.0LF)
            worst_input = vec4(onb_generate(GENERATOR, job.seed, wlo, job.base_hi), 0.0);
        partials[slot + method_rank(m)] =
            Partial(a.sum / 6.0LF, a.worst_err < 0.0LF ? 0.0LF : sqrt(a.worst_err / 6.0LF), wlo, job.base_hi,
                    a.negative, a.nonfinite, worst_input);
    }
}
