// onb_tangent.hlsl — the HLSL twin of onb_tangent.glsl: a whole tangent frame
// (normal, tangent, handedness) in one 32-bit word, or in 64 bits (uint2, low
// word in x).
//
// Include it from any stage (it includes onb.hlsl):
//     #define ONB_TANGENT_REFERENCE ONB_METHOD_CONTINUOUS   // optional, the default
//     #include "onb_tangent.hlsl"
//
// Format onb-tangent-1 (ONB_TANGENT_FORMAT_VERSION 1), as onb_tangent.glsl:
// the same words and decoded bits (tests/data/tangent_golden.txt).
//
// The same functions, layouts, constants and operation order as
// onb_tangent.glsl, whose header and per-function comments (layout, measured
// precision, cost, bad input) hold for this file too and are not repeated.
// HLSL spelling only: int2/uint2/float3 for ivec2/uvec2/vec3, `static const`
// for the constants, onb_tangent_bits for bitfieldExtract and
// onb_tangent_ldexp (an exact power-of-two product) for ldexp, f-suffixed
// literals. onb_unpack_tbn returns a float3x3 whose rows are t, b, n (HLSL's
// constructor takes rows): the same SPIR-V matrix as onb_tangent.glsl's
// mat3(t, b, n), so mul(v, tbn) takes a tangent-space v to world.

#ifndef ONB_TANGENT_HLSL
#define ONB_TANGENT_HLSL

#include "onb.hlsl"

#ifndef ONB_TANGENT_REFERENCE
#define ONB_TANGENT_REFERENCE ONB_METHOD_CONTINUOUS
#endif

// onb-tangent-1 (a macro, so #if can test it).
#define ONB_TANGENT_FORMAT_VERSION 1

static const int ONB_TANGENT_NORMAL_BITS = 10;   // per octahedral axis, 32-bit word
static const int ONB_TANGENT_ANGLE_BITS = 11;
static const int ONB_TANGENT64_NORMAL_BITS = 21; // 64-bit layout
static const int ONB_TANGENT64_ANGLE_BITS = 21;

// The reference basis: the ONB_METHOD_* id ONB_TANGENT_REFERENCE. A
// constant selector, so the compiler keeps only one case.
void onb_tangent_reference(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    switch (ONB_TANGENT_REFERENCE) {
    case ONB_METHOD_BRANCHLESS: onb_branchless(n, b1, b2); break;
    case ONB_METHOD_REVISED: onb_revised(n, b1, b2); break;
    case ONB_METHOD_FRISVAD: onb_frisvad(n, b1, b2); break;
    case ONB_METHOD_HUGHES_MOLLER: onb_hughes_moller(n, b1, b2); break;
    case ONB_METHOD_FRISVAD_MAX: onb_frisvad_max(n, b1, b2); break;
    case ONB_METHOD_STARK: onb_stark(n, b1, b2); break;
    case ONB_METHOD_CONTINUOUS: onb_continuous(n, b1, b2); break;
    case ONB_METHOD_BRANCHLESS_EXACT: onb_branchless_exact(n, b1, b2); break;
    default: onb_branchless(n, b1, b2); break; // an id that is no method: the default method, as everywhere
    }
}

// a.b written out, so no driver may reorder it differently from the C++ twin.
float onb_tangent_dot(float3 a, float3 b)
{
    ONB_PRECISE float d = a.x * b.x + a.y * b.y + a.z * b.z;
    return d;
}

// |a x b|^2, written out.
float onb_tangent_cross_norm2(float3 a, float3 b)
{
    ONB_PRECISE float x = a.y * b.z - a.z * b.y, y = a.z * b.x - a.x * b.z, z = a.x * b.y - a.y * b.x;
    ONB_PRECISE float l2 = x * x + y * y + z * z;
    return l2;
}

// max |component|, or 0 when v has a NaN or Inf or is below 2^-126 (zero).
float onb_tangent_scale(float3 v)
{
    if (any(isnan(v)) || any(isinf(v))) return 0.0f;
    ONB_PRECISE float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    return m < 1.17549435e-38f ? 0.0f : m;
}

// GLSL's bitfieldExtract(v, offset, count) for 0 < count < 32, which HLSL lacks.
uint onb_tangent_bits(uint v, int offset, int count)
{
    return (v >> uint(offset)) & ((1u << uint(count)) - 1u);
}

// GLSL's ldexp(x, e) for -126 <= e <= 127: x times the power of two 2^e, built
// from its bits (exact, as ldexp is; HLSL's ldexp takes a float exponent).
float onb_tangent_ldexp(float x, int e)
{
    ONB_PRECISE float r = x * asfloat(uint(127 + e) << 23);
    return r;
}

int onb_tangent_sign(int k) { return k >= 0 ? 1 : -1; }
float onb_tangent_sign(float x) { return x >= 0.0f ? 1.0f : -1.0f; }

// The octahedral lattice point (kx, ky), |k| <= m, as a unit normal.
// Source: Cigolle et al. 2014 (oct decode), with the southern fold on
// integers. Cost: ~6 integer ops, 1 sqrt, 3 div. Precision: correctly
// rounded operations, so within 2 ULP of the exact direction. Never zero:
// |v|_1 = m.
float3 onb_oct_decode(int kx, int ky, int m)
{
    int ax = abs(kx), ay = abs(ky);
    int z = m - ax - ay;
    if (z < 0) {
        int fx = (m - ay) * onb_tangent_sign(kx);
        ky = (m - ax) * onb_tangent_sign(ky);
        kx = fx;
    }
    ONB_PRECISE float3 v = float3(float(kx), float(ky), float(z));
    ONB_PRECISE float3 u = v / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    return u;
}

// The octahedral code of n (largest |component| 1): Cigolle et al.'s map,
// then the nearest of the 4 surrounding lattice points.
// Cost: 4 decodes (encoding is an import-time job). Precision: 0.16 deg
// largest error at m = 511, 0.084 deg RMS.
int2 onb_oct_encode(float3 n, int m)
{
    ONB_PRECISE float l1 = abs(n.x) + abs(n.y) + abs(n.z);
    ONB_PRECISE float2 p = float2(n.x / l1, n.y / l1);
    if (n.z < 0.0f) {
        p = float2((1.0f - abs(p.y)) * onb_tangent_sign(p.x), (1.0f - abs(p.x)) * onb_tangent_sign(p.y));
    }
    ONB_PRECISE float fm = float(m);
    ONB_PRECISE float px = p.x * fm, py = p.y * fm;
    int lx = min(max(int(floor(px)), -m), m - 1);
    int ly = min(max(int(floor(py)), -m), m - 1);
    // Nearest by |decoded x n|^2, which keeps its digits where 1 - dot would
    // not (the 64-bit lattice's cells are 1e-6 rad).
    ONB_PRECISE float best = 0.0f;
    int2 k = int2(lx, ly);
    for (int i = 0; i < 4; ++i) {
        int2 c = int2(lx + (i & 1), ly + (i >> 1));
        ONB_PRECISE float e = onb_tangent_cross_norm2(onb_oct_decode(c.x, c.y, m), n);
        if (i == 0 || e < best) {
            best = e;
            k = c;
        }
    }
    return k;
}

// cos(pi/4) as a float and 1 - cos(pi/4) (exact).
static const float ONB_OCT_C = 0.70710678118654752f;
static const float ONB_OCT_K = 1.0f - ONB_OCT_C;

// Angle code k (`bits` bits) as a unit direction (cos, sin) in the reference
// plane: linear along the edges of the regular octagon through (1, 0),
// (c, c), (0, 1), ..., normalised. Source: the diamond encoding (the 1-D
// octahedral map), with 8 edges. Cost: ~10 ops, 1 sqrt, 2 div, no trig.
// Precision: code spacing varies by 1.17x around the circle (a diamond's by
// 2x), so the largest error is 1.06x the uniform spacing's half-step.
float2 onb_angle_decode(uint k, int bits)
{
    int h = bits - 3;
    uint quadrant = k >> uint(bits - 2);
    int j = int(k & ((1u << uint(bits - 2)) - 1u));
    ONB_PRECISE float2 e;
    if (j <= (1 << h)) {
        ONB_PRECISE float f = onb_tangent_ldexp(float(j), -h);
        e = float2(1.0f - f * ONB_OCT_K, f * ONB_OCT_C);
    } else {
        ONB_PRECISE float g = onb_tangent_ldexp(float((2 << h) - j), -h);
        e = float2(g * ONB_OCT_C, 1.0f - g * ONB_OCT_K);
    }
    if (quadrant == 1u) e = float2(-e.y, e.x);
    if (quadrant == 2u) e = float2(-e.x, -e.y);
    if (quadrant == 3u) e = float2(e.y, -e.x);
    ONB_PRECISE float2 u = e / sqrt(e.x * e.x + e.y * e.y);
    return u;
}

// The code of direction (u, v) != (0, 0): the octagon's edge parameter, then
// the better of the two neighbouring codes.
uint onb_angle_encode(float u, float v, int bits)
{
    uint quadrant;
    ONB_PRECISE float2 r;
    if (u > 0.0f && v >= 0.0f) { quadrant = 0u; r = float2(u, v); }
    else if (u <= 0.0f && v > 0.0f) { quadrant = 1u; r = float2(v, -u); }
    else if (u < 0.0f && v <= 0.0f) { quadrant = 2u; r = float2(-u, -v); }
    else { quadrant = 3u; r = float2(-v, u); }
    int h = bits - 3;
    ONB_PRECISE float s;
    if (r.y <= r.x) s = r.y / (r.x * ONB_OCT_C + r.y * ONB_OCT_K);
    else s = 2.0f - r.x / (r.y * ONB_OCT_C + r.x * ONB_OCT_K);
    int lo = min(int(floor(onb_tangent_ldexp(s, h))), (2 << h) - 1);
    uint mask = (1u << uint(bits)) - 1u;
    uint c0 = ((quadrant << uint(bits - 2)) + uint(lo)) & mask;
    uint c1 = (c0 + 1u) & mask;
    ONB_PRECISE float2 d0 = onb_angle_decode(c0, bits), d1 = onb_angle_decode(c1, bits);
    ONB_PRECISE float off1 = d1.x * v - d1.y * u, off0 = d0.x * v - d0.y * u;
    return abs(off1) < abs(off0) ? c1 : c0;
}

// The codes of (n, t, w) in a layout of `nbits` per octahedral axis and
// `abits` of angle. Cost: 6 oct decodes, 1 reference basis, 2 angle decodes.
void onb_tangent_encode(float3 n, float3 t, float w, int nbits, int abits, out int2 k, out uint angle,
                        out bool negative_w)
{
    int m = (1 << (nbits - 1)) - 1;
    ONB_PRECISE float sn = onb_tangent_scale(n);
    ONB_PRECISE float3 ns = sn > 0.0f ? n / sn : float3(0.0f, 0.0f, 1.0f);
    k = onb_oct_encode(ns, m);
    negative_w = w < 0.0f;
    angle = 0u;
    ONB_PRECISE float st = onb_tangent_scale(t);
    if (st > 0.0f) {
        ONB_PRECISE float3 ts = t / st;
        ONB_PRECISE float3 nu = ns / sqrt(onb_tangent_dot(ns, ns));
        ONB_PRECISE float3 tp = ts - nu * onb_tangent_dot(ts, nu);
        ONB_PRECISE float3 b1, b2;
        onb_tangent_reference(onb_oct_decode(k.x, k.y, m), b1, b2);
        ONB_PRECISE float u = onb_tangent_dot(tp, b1), v = onb_tangent_dot(tp, b2);
        if (max(abs(u), abs(v)) > 9.53674316e-7f) angle = onb_angle_encode(u, v, abits);
    }
}

// The frame of codes (k, angle, negative_w): n, t = e.x b1 + e.y b2 from the
// reference basis of n, w = +-1. Cost: 1 oct decode, 1 reference basis,
// 1 angle decode. For codes with |k| <= m.
void onb_tangent_decode(int2 k, uint angle, bool negative_w, int nbits, int abits, out ONB_PRECISE float3 n, out ONB_PRECISE float3 t,
                        out ONB_PRECISE float w)
{
    int m = (1 << (nbits - 1)) - 1;
    n = onb_oct_decode(k.x, k.y, m);
    ONB_PRECISE float3 b1, b2;
    onb_tangent_reference(n, b1, b2);
    ONB_PRECISE float2 e = onb_angle_decode(angle, abits);
    t = b1 * e.x + b2 * e.y;
    w = negative_w ? -1.0f : 1.0f;
}

// Packs a tangent frame into 32 bits (layout above). n: the normal, t: the
// tangent (need not be unit or perpendicular), w: the handedness, b = w
// cross(n, t). Cost: see onb_tangent_encode; meant for compute or import.
// Precision (10^6 random frames, `onb pack-accuracy`): normal 0.084 deg RMS,
// 0.158 deg largest; tangent 0.078 / 0.177 deg; whole frame's rotation
// 0.098 / 0.179 deg (the information bound for 31 bits is 0.12 deg).
// Fails: never; bad input as in the header.
uint onb_pack_tangent_frame(float3 n, float3 t, float w)
{
    int2 k;
    uint angle;
    bool negative_w;
    onb_tangent_encode(n, t, w, ONB_TANGENT_NORMAL_BITS, ONB_TANGENT_ANGLE_BITS, k, angle, negative_w);
    const int m = (1 << (ONB_TANGENT_NORMAL_BITS - 1)) - 1;
    uint p = uint(k.x + m) | (uint(k.y + m) << 10);
    p |= angle << 20;
    return p | (negative_w ? 0x80000000u : 0u);
}

// Unpacks a word of onb_pack_tangent_frame: unit n, unit t perpendicular to
// it (both within ~2 ULP), w = +1 or -1. Cost: 1 sqrt + 3 div (normal), the
// reference basis (continuous: 1 div, ~25 ops), 1 sqrt + 2 div (angle), ~30
// other ops; no trigonometry, no table. Every word gives a finite frame.
void onb_unpack_tangent_frame(uint p, out ONB_PRECISE float3 n, out ONB_PRECISE float3 t, out ONB_PRECISE float w)
{
    const int m = (1 << (ONB_TANGENT_NORMAL_BITS - 1)) - 1;
    int2 k = int2(min(int(onb_tangent_bits(p, 0, 10)), 2 * m) - m, min(int(onb_tangent_bits(p, 10, 10)), 2 * m) - m);
    onb_tangent_decode(k, onb_tangent_bits(p, 20, 11), (p & 0x80000000u) != 0u, ONB_TANGENT_NORMAL_BITS,
                       ONB_TANGENT_ANGLE_BITS, n, t, w);
}

// float3x3(t, b, n) with b = w cross(n, t): tangent space to world for a normal
// map sample, as glTF defines TANGENT.w. Cost: onb_unpack_tangent_frame and
// one cross product.
float3x3 onb_unpack_tbn(uint p)
{
    ONB_PRECISE float3 n, t;
    ONB_PRECISE float w;
    onb_unpack_tangent_frame(p, n, t, w);
    ONB_PRECISE float3 b = w * (n.yzx * t.zxy - n.zxy * t.yzx); // w cross(n, t), written out
    return float3x3(t, b, n);
}

// Bits [offset, offset + count) of a 64-bit value held as uint2(low, high).
uint onb_tangent_get64(uint2 p, int offset, int count)
{
    if (offset >= 32) return onb_tangent_bits(p.y, offset - 32, count);
    if (offset + count <= 32) return onb_tangent_bits(p.x, offset, count);
    uint hi = onb_tangent_bits(p.y, 0, offset + count - 32);
    return (p.x >> uint(offset)) | (hi << uint(32 - offset));
}

uint2 onb_tangent_put64(uint2 p, uint value, int offset)
{
    if (offset >= 32) return uint2(p.x, p.y | (value << uint(offset - 32)));
    p.x |= value << uint(offset);
    if (offset > 0) p.y |= value >> uint(32 - offset);
    return p;
}

// The 64-bit layout, 21:21:21:1, as uint2(low word, high word); the C++
// twin's std::uint64_t. Precision (10^6 random frames): normal 4.1e-5 deg
// RMS, 7.8e-5 largest; whole frame 6.5e-5 / 1.2e-4 deg. Otherwise as
// onb_pack_tangent_frame.
uint2 onb_pack_tangent_frame64(float3 n, float3 t, float w)
{
    int2 k;
    uint angle;
    bool negative_w;
    onb_tangent_encode(n, t, w, ONB_TANGENT64_NORMAL_BITS, ONB_TANGENT64_ANGLE_BITS, k, angle, negative_w);
    const int m = (1 << (ONB_TANGENT64_NORMAL_BITS - 1)) - 1;
    uint2 p = uint2(0u);
    p = onb_tangent_put64(p, uint(k.x + m), 0);
    p = onb_tangent_put64(p, uint(k.y + m), 21);
    p = onb_tangent_put64(p, angle, 42);
    return uint2(p.x, p.y | (negative_w ? 0x80000000u : 0u));
}

void onb_unpack_tangent_frame64(uint2 p, out ONB_PRECISE float3 n, out ONB_PRECISE float3 t, out ONB_PRECISE float w)
{
    const int m = (1 << (ONB_TANGENT64_NORMAL_BITS - 1)) - 1;
    int2 k = int2(min(int(onb_tangent_get64(p, 0, 21)), 2 * m) - m, min(int(onb_tangent_get64(p, 21, 21)), 2 * m) - m);
    onb_tangent_decode(k, onb_tangent_get64(p, 42, 21), (p.y & 0x80000000u) != 0u, ONB_TANGENT64_NORMAL_BITS,
                       ONB_TANGENT64_ANGLE_BITS, n, t, w);
}

float3x3 onb_unpack_tbn64(uint2 p)
{
    ONB_PRECISE float3 n, t;
    ONB_PRECISE float w;
    onb_unpack_tangent_frame64(p, n, t, w);
    ONB_PRECISE float3 b = w * (n.yzx * t.zxy - n.zxy * t.yzx); // w cross(n, t), written out
    return float3x3(t, b, n);
}

#endif // ONB_TANGENT_HLSL
