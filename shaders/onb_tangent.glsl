// onb_tangent.glsl — a whole tangent frame (normal, tangent, handedness) in
// one 32-bit word, or in 64 bits: what a vertex stores instead of a float
// normal and a float tangent with TANGENT.w (28 bytes).
//
// Include it from any stage (it includes onb.glsl):
//     #extension GL_GOOGLE_include_directive : require
//     #define ONB_TANGENT_REFERENCE ONB_METHOD_CONTINUOUS   // optional, the default
//     #include "onb_tangent.glsl"
// The C++ twin is src/onb/tangent.hpp (onb::pack_tangent_frame, ...), the
// same operations in the same order: lavapipe gives the C++ twin's bits.
//
// Format onb-tangent-1 (ONB_TANGENT_FORMAT_VERSION 1): the two layouts below,
// frozen by the golden words of tests/data/tangent_golden.txt. A word written
// by this file decodes the same way in every later version of it; a change of
// any bit of a word or of its decoded frame must come with a new format name.
//
// The 32-bit word, low bit first:
//   bits  0..9   octahedral x code, bits 10..19 octahedral y code: the normal
//                on Cigolle et al. 2014's octahedral lattice (JCGT 3(2)),
//                integer points |kx|, |ky| <= 511, so +-x, +-y, +-z and the
//                equator are exact;
//   bits 20..30  the tangent's angle around the DECODED normal, measured from
//                the reference basis's b1 towards b2, as a point on a regular
//                octagon (the diamond encoding with 8 edges instead of 4):
//                2^11 codes, linear along each edge;
//   bit  31      handedness: 1 for w < 0 (glTF TANGENT.w), b = w cross(n, t).
// The 64-bit layout (a uvec2, low word in x) is 21:21:21:1 in the same order.
// The split was chosen by measurement (docs/tangent.md): over 10^6 random
// frames 10:10:11:1 gives the smallest largest rotation error, 0.18 deg
// (normal 0.16 deg); 11:11:9:1 gives 0.38 deg, 9:9:13:1 0.32 deg and
// vierkant's 12:12:7:1 1.48 deg. The octagon beats the 4-edge diamond by 4%
// here (0.188 deg with the diamond) and by 17% at 11:11:9:1.
//
// No trigonometry: encode and decode use +, -, *, /, sqrt, floor, ldexp and
// integer operations only, so a driver with correctly rounded division and
// sqrt that does not fuse multiply-adds (lavapipe) gives the C++ twin's bits;
// elsewhere the result differs by a few ULP, and the octahedral fold is done
// on integers, so signs, zeros and ties of the decoded normal are the same on
// every driver. Both encoders choose among the neighbouring codes the one
// that decodes nearest ("precise" encoding): 1.5x smaller largest normal
// error and 1.4x smaller largest rotation than rounding (0.157 against 0.235
// deg, 0.180 against 0.257 deg).
//
// The reference basis is built from the decoded normal, by encoder and
// decoder alike. It is ONB_TANGENT_REFERENCE, an ONB_METHOD_* id (a constant
// or a specialization constant), by default ONB_METHOD_CONTINUOUS: its frame
// has no seam except at -z, and -z decodes exactly, so a normal decoded with
// different rounding cannot land on the other side of a seam.
//
// Bad input (the same words on CPU and GPU; docs/tangent.md has the table):
//   * n or t with a NaN or Inf component, or with every component zero or
//     below 2^-126 (so flushing denormals changes nothing): n becomes +z,
//     and t the reference's b1 (angle code 0);
//   * non-unit n and t are normalised (scaled by 1 / max |component| first,
//     so 1e38 does not overflow); t is made perpendicular to the INPUT n
//     (Gram-Schmidt) before its angle is taken;
//   * t parallel to n (the perpendicular part below 2^-20 of t's largest
//     component): the reference's b1;
//   * w: only its sign counts, w < 0 gives -1; 0, -0 and NaN give +1.
// Every word, all 2^32 of them, decodes to a finite frame (tested
// exhaustively: `onb pack-accuracy --exhaustive`). The one code 1023 of an
// octahedral axis, unused by the encoder, decodes as 1022.

#ifndef ONB_TANGENT_GLSL
#define ONB_TANGENT_GLSL

#include "onb.glsl"

#ifndef ONB_TANGENT_REFERENCE
#define ONB_TANGENT_REFERENCE ONB_METHOD_CONTINUOUS
#endif

// onb-tangent-1, the layouts above (a macro, so #if can test it).
#define ONB_TANGENT_FORMAT_VERSION 1

const int ONB_TANGENT_NORMAL_BITS = 10;   // per octahedral axis, 32-bit word
const int ONB_TANGENT_ANGLE_BITS = 11;
const int ONB_TANGENT64_NORMAL_BITS = 21; // 64-bit layout
const int ONB_TANGENT64_ANGLE_BITS = 21;

// The reference basis: the ONB_METHOD_* id ONB_TANGENT_REFERENCE. A
// constant selector, so the compiler keeps only one case.
void onb_tangent_reference(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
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
float onb_tangent_dot(vec3 a, vec3 b)
{
    ONB_PRECISE float d = a.x * b.x + a.y * b.y + a.z * b.z;
    return d;
}

// |a x b|^2, written out.
float onb_tangent_cross_norm2(vec3 a, vec3 b)
{
    ONB_PRECISE float x = a.y * b.z - a.z * b.y, y = a.z * b.x - a.x * b.z, z = a.x * b.y - a.y * b.x;
    ONB_PRECISE float l2 = x * x + y * y + z * z;
    return l2;
}

// max |component|, or 0 when v has a NaN or Inf or is below 2^-126 (zero).
float onb_tangent_scale(vec3 v)
{
    if (any(isnan(v)) || any(isinf(v))) return 0.0;
    ONB_PRECISE float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    return m < 1.17549435e-38 ? 0.0 : m;
}

int onb_tangent_sign(int k) { return k >= 0 ? 1 : -1; }
float onb_tangent_sign(float x) { return x >= 0.0 ? 1.0 : -1.0; }

// The octahedral lattice point (kx, ky), |k| <= m, as a unit normal.
// Source: Cigolle et al. 2014 (oct decode), with the southern fold on
// integers. Cost: ~6 integer ops, 1 sqrt, 3 div. Precision: correctly
// rounded operations, so within 2 ULP of the exact direction. Never zero:
// |v|_1 = m.
vec3 onb_oct_decode(int kx, int ky, int m)
{
    int ax = abs(kx), ay = abs(ky);
    int z = m - ax - ay;
    if (z < 0) {
        int fx = (m - ay) * onb_tangent_sign(kx);
        ky = (m - ax) * onb_tangent_sign(ky);
        kx = fx;
    }
    ONB_PRECISE vec3 v = vec3(float(kx), float(ky), float(z));
    ONB_PRECISE vec3 u = v / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    return u;
}

// The octahedral code of n (largest |component| 1): Cigolle et al.'s map,
// then the nearest of the 4 surrounding lattice points.
// Cost: 4 decodes (encoding is an import-time job). Precision: 0.16 deg
// largest error at m = 511, 0.084 deg RMS.
ivec2 onb_oct_encode(vec3 n, int m)
{
    ONB_PRECISE float l1 = abs(n.x) + abs(n.y) + abs(n.z);
    ONB_PRECISE vec2 p = vec2(n.x / l1, n.y / l1);
    if (n.z < 0.0) {
        p = vec2((1.0 - abs(p.y)) * onb_tangent_sign(p.x), (1.0 - abs(p.x)) * onb_tangent_sign(p.y));
    }
    ONB_PRECISE float fm = float(m);
    ONB_PRECISE float px = p.x * fm, py = p.y * fm;
    int lx = min(max(int(floor(px)), -m), m - 1);
    int ly = min(max(int(floor(py)), -m), m - 1);
    // Nearest by |decoded x n|^2, which keeps its digits where 1 - dot would
    // not (the 64-bit lattice's cells are 1e-6 rad).
    ONB_PRECISE float best = 0.0;
    ivec2 k = ivec2(lx, ly);
    for (int i = 0; i < 4; ++i) {
        ivec2 c = ivec2(lx + (i & 1), ly + (i >> 1));
        ONB_PRECISE float e = onb_tangent_cross_norm2(onb_oct_decode(c.x, c.y, m), n);
        if (i == 0 || e < best) {
            best = e;
            k = c;
        }
    }
    return k;
}

// cos(pi/4) as a float and 1 - cos(pi/4) (exact).
const float ONB_OCT_C = 0.70710678118654752;
const float ONB_OCT_K = 1.0 - ONB_OCT_C;

// Angle code k (`bits` bits) as a unit direction (cos, sin) in the reference
// plane: linear along the edges of the regular octagon through (1, 0),
// (c, c), (0, 1), ..., normalised. Source: the diamond encoding (the 1-D
// octahedral map), with 8 edges. Cost: ~10 ops, 1 sqrt, 2 div, no trig.
// Precision: code spacing varies by 1.17x around the circle (a diamond's by
// 2x), so the largest error is 1.06x the uniform spacing's half-step.
vec2 onb_angle_decode(uint k, int bits)
{
    int h = bits - 3;
    uint quadrant = k >> uint(bits - 2);
    int j = int(k & ((1u << uint(bits - 2)) - 1u));
    ONB_PRECISE vec2 e;
    if (j <= (1 << h)) {
        ONB_PRECISE float f = ldexp(float(j), -h);
        e = vec2(1.0 - f * ONB_OCT_K, f * ONB_OCT_C);
    } else {
        ONB_PRECISE float g = ldexp(float((2 << h) - j), -h);
        e = vec2(g * ONB_OCT_C, 1.0 - g * ONB_OCT_K);
    }
    if (quadrant == 1u) e = vec2(-e.y, e.x);
    if (quadrant == 2u) e = vec2(-e.x, -e.y);
    if (quadrant == 3u) e = vec2(e.y, -e.x);
    ONB_PRECISE vec2 u = e / sqrt(e.x * e.x + e.y * e.y);
    return u;
}

// The code of direction (u, v) != (0, 0): the octagon's edge parameter, then
// the better of the two neighbouring codes.
uint onb_angle_encode(float u, float v, int bits)
{
    uint quadrant;
    ONB_PRECISE vec2 r;
    if (u > 0.0 && v >= 0.0) { quadrant = 0u; r = vec2(u, v); }
    else if (u <= 0.0 && v > 0.0) { quadrant = 1u; r = vec2(v, -u); }
    else if (u < 0.0 && v <= 0.0) { quadrant = 2u; r = vec2(-u, -v); }
    else { quadrant = 3u; r = vec2(-v, u); }
    int h = bits - 3;
    ONB_PRECISE float s;
    if (r.y <= r.x) s = r.y / (r.x * ONB_OCT_C + r.y * ONB_OCT_K);
    else s = 2.0 - r.x / (r.y * ONB_OCT_C + r.x * ONB_OCT_K);
    int lo = min(int(floor(ldexp(s, h))), (2 << h) - 1);
    uint mask = (1u << uint(bits)) - 1u;
    uint c0 = ((quadrant << uint(bits - 2)) + uint(lo)) & mask;
    uint c1 = (c0 + 1u) & mask;
    ONB_PRECISE vec2 d0 = onb_angle_decode(c0, bits), d1 = onb_angle_decode(c1, bits);
    ONB_PRECISE float off1 = d1.x * v - d1.y * u, off0 = d0.x * v - d0.y * u;
    return abs(off1) < abs(off0) ? c1 : c0;
}

// The codes of (n, t, w) in a layout of `nbits` per octahedral axis and
// `abits` of angle. Cost: 6 oct decodes, 1 reference basis, 2 angle decodes.
void onb_tangent_encode(vec3 n, vec3 t, float w, int nbits, int abits, out ivec2 k, out uint angle,
                        out bool negative_w)
{
    int m = (1 << (nbits - 1)) - 1;
    ONB_PRECISE float sn = onb_tangent_scale(n);
    ONB_PRECISE vec3 ns = sn > 0.0 ? n / sn : vec3(0.0, 0.0, 1.0);
    k = onb_oct_encode(ns, m);
    negative_w = w < 0.0;
    angle = 0u;
    ONB_PRECISE float st = onb_tangent_scale(t);
    if (st > 0.0) {
        ONB_PRECISE vec3 ts = t / st;
        ONB_PRECISE vec3 nu = ns / sqrt(onb_tangent_dot(ns, ns));
        ONB_PRECISE vec3 tp = ts - nu * onb_tangent_dot(ts, nu);
        ONB_PRECISE vec3 b1, b2;
        onb_tangent_reference(onb_oct_decode(k.x, k.y, m), b1, b2);
        ONB_PRECISE float u = onb_tangent_dot(tp, b1), v = onb_tangent_dot(tp, b2);
        if (max(abs(u), abs(v)) > 9.53674316e-7) angle = onb_angle_encode(u, v, abits);
    }
}

// The frame of codes (k, angle, negative_w): n, t = e.x b1 + e.y b2 from the
// reference basis of n, w = +-1. Cost: 1 oct decode, 1 reference basis,
// 1 angle decode. For codes with |k| <= m.
void onb_tangent_decode(ivec2 k, uint angle, bool negative_w, int nbits, int abits, ONB_PRECISE out vec3 n, ONB_PRECISE out vec3 t,
                        ONB_PRECISE out float w)
{
    int m = (1 << (nbits - 1)) - 1;
    n = onb_oct_decode(k.x, k.y, m);
    ONB_PRECISE vec3 b1, b2;
    onb_tangent_reference(n, b1, b2);
    ONB_PRECISE vec2 e = onb_angle_decode(angle, abits);
    t = b1 * e.x + b2 * e.y;
    w = negative_w ? -1.0 : 1.0;
}

// Packs a tangent frame into 32 bits (layout above). n: the normal, t: the
// tangent (need not be unit or perpendicular), w: the handedness, b = w
// cross(n, t). Cost: see onb_tangent_encode; meant for compute or import.
// Precision (10^6 random frames, `onb pack-accuracy`): normal 0.084 deg RMS,
// 0.158 deg largest; tangent 0.078 / 0.177 deg; whole frame's rotation
// 0.098 / 0.179 deg (the information bound for 31 bits is 0.12 deg).
// Fails: never; bad input as in the header.
uint onb_pack_tangent_frame(vec3 n, vec3 t, float w)
{
    ivec2 k;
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
void onb_unpack_tangent_frame(uint p, ONB_PRECISE out vec3 n, ONB_PRECISE out vec3 t, ONB_PRECISE out float w)
{
    const int m = (1 << (ONB_TANGENT_NORMAL_BITS - 1)) - 1;
    ivec2 k = ivec2(min(int(bitfieldExtract(p, 0, 10)), 2 * m) - m, min(int(bitfieldExtract(p, 10, 10)), 2 * m) - m);
    onb_tangent_decode(k, bitfieldExtract(p, 20, 11), (p & 0x80000000u) != 0u, ONB_TANGENT_NORMAL_BITS,
                       ONB_TANGENT_ANGLE_BITS, n, t, w);
}

// mat3(t, b, n) with b = w cross(n, t): tangent space to world for a normal
// map sample, as glTF defines TANGENT.w. Cost: onb_unpack_tangent_frame and
// one cross product.
mat3 onb_unpack_tbn(uint p)
{
    ONB_PRECISE vec3 n, t;
    ONB_PRECISE float w;
    onb_unpack_tangent_frame(p, n, t, w);
    ONB_PRECISE vec3 b = w * (n.yzx * t.zxy - n.zxy * t.yzx); // w cross(n, t), written out
    return mat3(t, b, n);
}

// Bits [offset, offset + count) of a 64-bit value held as uvec2(low, high).
uint onb_tangent_get64(uvec2 p, int offset, int count)
{
    if (offset >= 32) return bitfieldExtract(p.y, offset - 32, count);
    if (offset + count <= 32) return bitfieldExtract(p.x, offset, count);
    uint hi = bitfieldExtract(p.y, 0, offset + count - 32);
    return (p.x >> uint(offset)) | (hi << uint(32 - offset));
}

uvec2 onb_tangent_put64(uvec2 p, uint value, int offset)
{
    if (offset >= 32) return uvec2(p.x, p.y | (value << uint(offset - 32)));
    p.x |= value << uint(offset);
    if (offset > 0) p.y |= value >> uint(32 - offset);
    return p;
}

// The 64-bit layout, 21:21:21:1, as uvec2(low word, high word); the C++
// twin's std::uint64_t. Precision (10^6 random frames): normal 4.1e-5 deg
// RMS, 7.8e-5 largest; whole frame 6.5e-5 / 1.2e-4 deg. Otherwise as
// onb_pack_tangent_frame.
uvec2 onb_pack_tangent_frame64(vec3 n, vec3 t, float w)
{
    ivec2 k;
    uint angle;
    bool negative_w;
    onb_tangent_encode(n, t, w, ONB_TANGENT64_NORMAL_BITS, ONB_TANGENT64_ANGLE_BITS, k, angle, negative_w);
    const int m = (1 << (ONB_TANGENT64_NORMAL_BITS - 1)) - 1;
    uvec2 p = uvec2(0u);
    p = onb_tangent_put64(p, uint(k.x + m), 0);
    p = onb_tangent_put64(p, uint(k.y + m), 21);
    p = onb_tangent_put64(p, angle, 42);
    return uvec2(p.x, p.y | (negative_w ? 0x80000000u : 0u));
}

void onb_unpack_tangent_frame64(uvec2 p, ONB_PRECISE out vec3 n, ONB_PRECISE out vec3 t, ONB_PRECISE out float w)
{
    const int m = (1 << (ONB_TANGENT64_NORMAL_BITS - 1)) - 1;
    ivec2 k = ivec2(min(int(onb_tangent_get64(p, 0, 21)), 2 * m) - m, min(int(onb_tangent_get64(p, 21, 21)), 2 * m) - m);
    onb_tangent_decode(k, onb_tangent_get64(p, 42, 21), (p.y & 0x80000000u) != 0u, ONB_TANGENT64_NORMAL_BITS,
                       ONB_TANGENT64_ANGLE_BITS, n, t, w);
}

mat3 onb_unpack_tbn64(uvec2 p)
{
    ONB_PRECISE vec3 n, t;
    ONB_PRECISE float w;
    onb_unpack_tangent_frame64(p, n, t, w);
    ONB_PRECISE vec3 b = w * (n.yzx * t.zxy - n.zxy * t.yzx); // w cross(n, t), written out
    return mat3(t, b, n);
}

#endif // ONB_TANGENT_GLSL
