// tangent.hpp — the CPU twin of shaders/onb_tangent.glsl: a whole tangent
// frame (normal, tangent, handedness) in one 32-bit word, or in 64 bits.
//
// Operation for operation the same as the GLSL, so a translation unit built
// with -ffp-contract=off gives the bits of a driver with correctly rounded
// division and sqrt that does not fuse multiply-adds (lavapipe). The format,
// its bad-input rules and its measured precision are described at the top of
// onb_tangent.glsl and in docs/tangent.md; they are not repeated here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/vec2.hpp>

#include "onb/method.hpp"

namespace onb {

// The reference basis the tangent's angle is measured in. continuous has no
// seam away from -z, and -z decodes exactly, so a decoder whose normal
// differs from the encoder's by rounding still finds the same tangent
// (docs/tangent.md has the counts that chose it).
inline constexpr Method default_tangent_reference = Method::continuous;

// The format's name: the layouts below, their fields' order and encodings.
// tests/data/tangent_golden.txt freezes its words; a change of any bit is a
// new format with a new name (onb_tangent.glsl's ONB_TANGENT_FORMAT_VERSION).
inline constexpr const char* tangent_format = "onb-tangent-1";
inline constexpr int tangent_format_version = 1;

// Bits of one octahedral axis and of the angle; one more bit holds the
// handedness. 2 * normal_bits + angle_bits + 1 is the word's size.
struct TangentBits {
    int normal_bits;
    int angle_bits;
};
inline constexpr TangentBits tangent_bits32{10, 11};
inline constexpr TangentBits tangent_bits64{21, 21};

struct TangentFrame {
    glm::vec3 n, t;
    float w;
};

namespace tangent_detail {

using vec2f = glm::vec2;
using vec3f = glm::vec3;

// max(|x|, |y|, |z|), or 0 when a component is not finite or all are below
// the smallest normal float (so a driver that flushes denormals agrees).
inline float usable_scale(const vec3f& v)
{
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return 0.0f;
    const float m = std::max(std::max(std::abs(v.x), std::abs(v.y)), std::abs(v.z));
    return m < 1.17549435e-38f ? 0.0f : m;
}

inline int sign_not_zero(int k)
{
    return k >= 0 ? 1 : -1;
}
inline float sign_not_zero(float x)
{
    return x >= 0.0f ? 1.0f : -1.0f;
}

// The octahedral lattice point (kx, ky), |k| <= m, as a unit normal. The fold
// of the southern half is done on integers, so signs, zeros and ties are exact
// on every driver; |v|_1 = m, so v is never zero.
inline vec3f oct_decode(int kx, int ky, int m)
{
    const int ax = std::abs(kx), ay = std::abs(ky);
    const int z = m - ax - ay;
    if (z < 0) {
        const int fx = (m - ay) * sign_not_zero(kx);
        ky = (m - ax) * sign_not_zero(ky);
        kx = fx;
    }
    const vec3f v(static_cast<float>(kx), static_cast<float>(ky), static_cast<float>(z));
    return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

inline float dot3(const vec3f& a, const vec3f& b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// |a x b|^2, written out.
inline float cross_norm2(const vec3f& a, const vec3f& b)
{
    const float x = a.y * b.z - a.z * b.y, y = a.z * b.x - a.x * b.z, z = a.x * b.y - a.y * b.x;
    return x * x + y * y + z * z;
}

// Cigolle et al. 2014's octahedral map of n (max |component| = 1), then the
// nearest of the four surrounding lattice points ("precise" encoding).
inline void oct_encode(const vec3f& n, int m, int& kx, int& ky)
{
    const float l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    vec2f p(n.x / l1, n.y / l1);
    if (n.z < 0.0f) {
        p = vec2f((1.0f - std::abs(p.y)) * sign_not_zero(p.x), (1.0f - std::abs(p.x)) * sign_not_zero(p.y));
    }
    const float fm = float(m);
    const int lx = std::min(std::max(int(std::floor(p.x * fm)), -m), m - 1);
    const int ly = std::min(std::max(int(std::floor(p.y * fm)), -m), m - 1);
    // Nearest by |decoded x n|^2, which keeps its digits where 1 - dot would
    // not (the 64-bit lattice's cells are 1e-6 rad).
    float best = 0.0f;
    for (int i = 0; i < 4; ++i) {
        const int cx = lx + (i & 1), cy = ly + (i >> 1);
        const float e = cross_norm2(oct_decode(cx, cy, m), n);
        if (i == 0 || e < best) {
            best = e;
            kx = cx;
            ky = cy;
        }
    }
}

// cos(pi/4) as a float, and 1 - it (exact: Sterbenz).
inline constexpr float oct_c = 0.70710678118654752f;
inline constexpr float oct_k = 1.0f - oct_c;

// Angle code k of `bits` bits as a unit direction in the reference plane:
// a point on the regular octagon through (1, 0), (c, c), (0, 1), ...,
// linear in k along each edge, then normalised. Only +, -, *, /, sqrt.
inline vec2f angle_decode(std::uint32_t k, int bits)
{
    const int h = bits - 3; // codes per edge: 2^h
    const std::uint32_t quadrant = k >> (bits - 2);
    const int j = int(k & ((1u << (bits - 2)) - 1u));
    vec2f e;
    if (j <= (1 << h)) {
        const float f = std::ldexp(float(j), -h);
        e = vec2f(1.0f - f * oct_k, f * oct_c);
    } else {
        const float g = std::ldexp(float((2 << h) - j), -h);
        e = vec2f(g * oct_c, 1.0f - g * oct_k);
    }
    // Rotate by quadrant * 90 degrees: exact sign changes and swaps.
    if (quadrant == 1) e = vec2f(-e.y, e.x);
    if (quadrant == 2) e = vec2f(-e.x, -e.y);
    if (quadrant == 3) e = vec2f(e.y, -e.x);
    return e / std::sqrt(e.x * e.x + e.y * e.y);
}

// The code of direction (u, v) != (0, 0): the octagon's edge parameter, then
// the better of the two surrounding codes.
inline std::uint32_t angle_encode(float u, float v, int bits)
{
    std::uint32_t quadrant;
    vec2f r; // (u, v) rotated into the first quadrant: r.x > 0, r.y >= 0
    if (u > 0.0f && v >= 0.0f) {
        quadrant = 0;
        r = vec2f(u, v);
    } else if (u <= 0.0f && v > 0.0f) {
        quadrant = 1;
        r = vec2f(v, -u);
    } else if (u < 0.0f && v <= 0.0f) {
        quadrant = 2;
        r = vec2f(-u, -v);
    } else {
        quadrant = 3;
        r = vec2f(-v, u);
    }
    const int h = bits - 3;
    float s; // position along the quadrant's two edges, in [0, 2]
    if (r.y <= r.x)
        s = r.y / (r.x * oct_c + r.y * oct_k);
    else
        s = 2.0f - r.x / (r.y * oct_c + r.x * oct_k);
    const int lo = std::min(int(std::floor(std::ldexp(s, h))), (2 << h) - 1);
    const std::uint32_t mask = (1u << bits) - 1u;
    const std::uint32_t c0 = ((quadrant << (bits - 2)) + std::uint32_t(lo)) & mask;
    const std::uint32_t c1 = (c0 + 1u) & mask;
    const vec2f d0 = angle_decode(c0, bits), d1 = angle_decode(c1, bits);
    // Nearer by |d x (u, v)| (sine, not cosine: see oct_encode).
    return std::abs(d1.x * v - d1.y * u) < std::abs(d0.x * v - d0.y * u) ? c1 : c0;
}

// Codes in the word: [0, nb) x, [nb, 2nb) y, then the angle, then the
// handedness bit (1 for w < 0).
struct Codes {
    int kx, ky;
    std::uint32_t angle;
    bool negative_w;
};

inline std::uint64_t assemble(const Codes& c, TangentBits l)
{
    const int m = (1 << (l.normal_bits - 1)) - 1;
    const std::uint64_t x = std::uint64_t(c.kx + m), y = std::uint64_t(c.ky + m);
    const int ao = 2 * l.normal_bits;
    return x | (y << l.normal_bits) | (std::uint64_t(c.angle) << ao) |
           (std::uint64_t(c.negative_w ? 1 : 0) << (ao + l.angle_bits));
}

inline Codes split(std::uint64_t p, TangentBits l)
{
    const int m = (1 << (l.normal_bits - 1)) - 1;
    const std::uint64_t nmask = (std::uint64_t(1) << l.normal_bits) - 1;
    const int ao = 2 * l.normal_bits;
    Codes c;
    // The one code above 2m (all ones) decodes as m.
    c.kx = std::min(int(p & nmask), 2 * m) - m;
    c.ky = std::min(int((p >> l.normal_bits) & nmask), 2 * m) - m;
    c.angle = std::uint32_t((p >> ao) & ((std::uint64_t(1) << l.angle_bits) - 1));
    c.negative_w = ((p >> (ao + l.angle_bits)) & 1u) != 0;
    return c;
}

} // namespace tangent_detail

// Packs (n, t, w) with reference method `ref` in layout `l`. Any input gives
// a word: see docs/tangent.md for zero, non-finite and parallel input. With
// `replaced`, it is set when the word holds a stand-in: +z for a zero or
// non-finite normal, the reference's b1 for a zero, non-finite or parallel
// tangent (what `onb pack` counts).
inline std::uint64_t pack_tangent_frame(Method ref, TangentBits l, const glm::vec3& n, const glm::vec3& t, float w,
                                        bool* replaced = nullptr)
{
    using namespace tangent_detail;
    const int m = (1 << (l.normal_bits - 1)) - 1;
    const float sn = usable_scale(n);
    const vec3f ns = sn > 0.0f ? n / sn : vec3f(0.0f, 0.0f, 1.0f);
    Codes c;
    oct_encode(ns, m, c.kx, c.ky);
    c.negative_w = w < 0.0f;
    c.angle = 0;
    const float st = usable_scale(t);
    if (st > 0.0f) {
        const vec3f ts = t / st;
        const vec3f nu = ns / std::sqrt(dot3(ns, ns));
        const vec3f tp = ts - nu * dot3(ts, nu); // Gram-Schmidt on the input normal
        const Basis<float> r = compute(ref, oct_decode(c.kx, c.ky, m));
        const float u = dot3(tp, r.b1), v = dot3(tp, r.b2);
        // Parallel to n (sine below 2^-20): the reference's b1, code 0.
        if (std::max(std::abs(u), std::abs(v)) > 9.53674316e-7f)
            c.angle = angle_encode(u, v, l.angle_bits);
        else if (replaced)
            *replaced = true;
    } else if (replaced) {
        *replaced = true;
    }
    if (replaced && !(sn > 0.0f)) *replaced = true;
    return assemble(c, l);
}

inline TangentFrame unpack_tangent_frame(Method ref, TangentBits l, std::uint64_t p)
{
    using namespace tangent_detail;
    const int m = (1 << (l.normal_bits - 1)) - 1;
    const Codes c = split(p, l);
    TangentFrame f;
    f.n = oct_decode(c.kx, c.ky, m);
    const Basis<float> r = compute(ref, f.n);
    const vec2f e = angle_decode(c.angle, l.angle_bits);
    f.t = r.b1 * e.x + r.b2 * e.y;
    f.w = c.negative_w ? -1.0f : 1.0f;
    return f;
}

// The 32-bit word of onb_pack_tangent_frame. R is the reference method
// (ONB_TANGENT_REFERENCE in GLSL).
template <Method R = default_tangent_reference>
std::uint32_t pack_tangent_frame(const glm::vec3& n, const glm::vec3& t, float w)
{
    return std::uint32_t(pack_tangent_frame(R, tangent_bits32, n, t, w));
}

template <Method R = default_tangent_reference>
void unpack_tangent_frame(std::uint32_t p, glm::vec3& n, glm::vec3& t, float& w)
{
    const TangentFrame f = unpack_tangent_frame(R, tangent_bits32, p);
    n = f.n;
    t = f.t;
    w = f.w;
}

// mat3(t, b, n) with b = w * cross(n, t) (glTF's TANGENT.w convention).
inline glm::mat3 tbn(const TangentFrame& f)
{
    return glm::mat3(f.t, f.w * glm::cross(f.n, f.t), f.n);
}

template <Method R = default_tangent_reference>
glm::mat3 unpack_tbn(std::uint32_t p)
{
    return tbn(unpack_tangent_frame(R, tangent_bits32, p));
}

// The 64-bit layout (onb_pack_tangent_frame64 in GLSL, a uvec2 there with
// the low 32 bits in x).
template <Method R = default_tangent_reference>
std::uint64_t pack_tangent_frame64(const glm::vec3& n, const glm::vec3& t, float w)
{
    return pack_tangent_frame(R, tangent_bits64, n, t, w);
}

template <Method R = default_tangent_reference>
void unpack_tangent_frame64(std::uint64_t p, glm::vec3& n, glm::vec3& t, float& w)
{
    const TangentFrame f = unpack_tangent_frame(R, tangent_bits64, p);
    n = f.n;
    t = f.t;
    w = f.w;
}

template <Method R = default_tangent_reference>
glm::mat3 unpack_tbn64(std::uint64_t p)
{
    return tbn(unpack_tangent_frame(R, tangent_bits64, p));
}

} // namespace onb
