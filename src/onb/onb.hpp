// onb.hpp — the CPU reference for shaders/onb.glsl, header-only, with GLM.
//
// Each function is the twin of the GLSL function of the same name (onb_*),
// operation for operation and in the same order, so that a translation unit
// built with -ffp-contract=off reproduces a driver with correctly rounded
// division and no fused multiply-add (lavapipe) bit for bit. The contract
// (right-handed frames, signed zero, non-unit input) is the one stated at the
// top of onb.glsl; the per-method notes there apply here too.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

// The version of onb, equal to the CMake project's and to the shader
// includes' ONB_VERSION_* (tests/parity_test.py); see docs/api.md, "What is
// stable".
#define ONB_VERSION_MAJOR 0
#define ONB_VERSION_MINOR 1
#define ONB_VERSION_PATCH 0

namespace onb {

template <typename T>
using vec3 = glm::vec<3, T, glm::defaultp>;
template <typename T>
using mat3 = glm::mat<3, 3, T, glm::defaultp>;

// +1 or -1 with the sign bit of x (so -0 gives -1), like the GLSL
// onb_copysign_one.
template <typename T>
T copysign_one(T x)
{
    return std::copysign(T(1), x);
}

// Duff et al. 2017, Listing 3 (the default). See onb_branchless.
template <typename T>
void branchless(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    const T sign = copysign_one(n.z);
    const T a = T(-1) / (sign + n.z);
    const T b = n.x * n.y * a;
    b1 = vec3<T>(T(1) + sign * n.x * n.x * a, sign * b, -sign * n.x);
    b2 = vec3<T>(b, sign + n.y * n.y * a, -n.y);
}

// Duff et al. 2017, Listing 2. See onb_revised.
template <typename T>
void revised(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    if (n.z < T(0)) {
        const T a = T(1) / (T(1) - n.z);
        const T b = n.x * n.y * a;
        b1 = vec3<T>(T(1) - n.x * n.x * a, -b, n.x);
        b2 = vec3<T>(b, n.y * n.y * a - T(1), -n.y);
    } else {
        const T a = T(1) / (T(1) + n.z);
        const T b = -n.x * n.y * a;
        b1 = vec3<T>(T(1) - n.x * n.x * a, b, -n.x);
        b2 = vec3<T>(b, T(1) - n.y * n.y * a, -n.y);
    }
}

namespace detail {
// Frisvad's formula with the special case below `threshold`.
template <typename T>
void frisvad_with_threshold(const vec3<T>& n, T threshold, vec3<T>& b1, vec3<T>& b2)
{
    if (n.z < threshold) {
        b1 = vec3<T>(T(0), T(-1), T(0));
        b2 = vec3<T>(T(-1), T(0), T(0));
        return;
    }
    const T a = T(1) / (T(1) + n.z);
    const T b = -n.x * n.y * a;
    b1 = vec3<T>(T(1) - n.x * n.x * a, b, -n.x);
    b2 = vec3<T>(b, T(1) - n.y * n.y * a, -n.y);
}

// 1 / sqrt(x) as two correctly rounded operations; GLSL's inversesqrt may
// differ by the 2 ULP that Vulkan allows.
template <typename T>
T inverse_sqrt(T x)
{
    return T(1) / std::sqrt(x);
}
} // namespace detail

// Frisvad 2012, as Duff et al. 2017 Listing 1. See onb_frisvad. The
// threshold is the float literal of the listing in both precisions.
template <typename T>
void frisvad(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    detail::frisvad_with_threshold(n, T(-0.9999999f), b1, b2);
}

// Frisvad with Nelson Max's 2017 threshold. See onb_frisvad_max.
template <typename T>
void frisvad_max(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    detail::frisvad_with_threshold(n, T(-0.99998796f), b1, b2);
}

// Hughes & Moller 1999. See onb_hughes_moller.
template <typename T>
void hughes_moller(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    if (std::abs(n.x) > std::abs(n.z)) {
        b2 = vec3<T>(-n.y, n.x, T(0));
    } else {
        b2 = vec3<T>(T(0), -n.z, n.y);
    }
    b2 *= detail::inverse_sqrt(glm::dot(b2, b2));
    b1 = glm::cross(b2, n);
}

// Stark 2009 with Falcor's selection. See onb_stark.
template <typename T>
void stark(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    const vec3<T> m = glm::abs(n);
    const bool x_smallest = m.x < m.y && m.x < m.z;
    const bool y_smallest = !x_smallest && m.y < m.z;
    const vec3<T> e(x_smallest ? T(1) : T(0), y_smallest ? T(1) : T(0), (x_smallest || y_smallest) ? T(0) : T(1));
    const vec3<T> v = glm::cross(n, e);
    b1 = v * detail::inverse_sqrt(glm::dot(v, v));
    b2 = glm::cross(n, b1);
}

// onb's continuous frame. See onb_continuous. The pole threshold is 2^-100
// in both precisions.
template <typename T>
void continuous(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2)
{
    const bool south = n.z < T(0);
    const T xx = n.x * n.x;
    const T yy = n.y * n.y;
    const T d = south ? xx + yy : T(1) + n.z;
    const T m = south ? n.z - T(1) : T(-1);
    const T a = d < T(7.88860905e-31f) ? T(0) : m / d;
    const T b = n.x * n.y * a;
    const bool xbig = xx > yy;
    const T v = (xbig ? yy : xx) * a;
    const T r = T(1) + v;
    const T o = south ? n.z - v : T(1) + (xbig ? xx : yy) * a;
    b1 = vec3<T>(xbig ? o : r, b, -n.x);
    b2 = vec3<T>(b, xbig ? r : o, -n.y);
}

// ---- The exact forms: the same bits from every conforming driver ----
// A conforming Vulkan driver may divide within 2.5 ULP and flush subnormals.
// The exact forms take the driver's quotient only as a seed and correct it
// with + - * alone (the GLSL onb_exact_quotient), and take every component
// below 2^-60 as a signed zero first, so no intermediate is ever subnormal.
// With round to nearest even (RoundingModeRTE, or a driver that rounds so)
// and no contraction (every operation precise), every bit is then fixed.
// docs/tolerance.md, "The exact forms", gives the proof; the CPU proof
// (tests/exact_proof.cpp) runs this code over every branchless divisor and
// every seed a conforming division may return.
namespace exact {

// 2^-60: a product of two components (and a factor in [0.5, 1]) at or above
// it squared stays at or above 2^-121, normal; below it a component is zero.
inline constexpr float flush_below = 0x1p-60f;

inline float flush(float v)
{
    return std::fabs(v) < flush_below ? std::copysign(0.0f, v) : v;
}

// Veltkamp's split: x = hi + lo exactly, each half 12 bits (|x| < 2^115).
inline void split(float x, float& hi, float& lo)
{
    const float c = 4097.0f * x;
    hi = c - (c - x);
    lo = x - hi;
}

// RN(p - q*s) in one rounding, as an fma would give it (Dekker's product:
// q*s = h + l exactly; p - h is exact by Sterbenz when h is within a factor
// 2 of p, which a quotient seed within 2.5 ULP ensures).
inline float residual(float p, float qh, float ql, float q, float s)
{
    float sh, sl;
    split(s, sh, sl);
    const float h = q * s;
    const float l = ((qh * sh - h) + qh * sl + ql * sh) + ql * sl;
    return (p - h) - l;
}

// The correctly rounded p / q from a seed within 2.5 ULP of it and y, an
// approximation of 1 / q within a few ULP: one Newton step with the exact
// residual makes the quotient faithful (within one ULP, the two floats either
// side); the residual of that one, exact now, says whether the neighbour
// toward p / q is nearer. Every operation is + - * or a select. kSteps < 2
// drops the last step (the proof's plant: it must fail).
template <int kSteps = 2>
float quotient(float p, float q, float seed, float y)
{
    float qh, ql;
    split(q, qh, ql);
    const float q1 = seed + residual(p, qh, ql, q, seed) * y;
    if constexpr (kSteps < 2) return q1;
    const float r1 = residual(p, qh, ql, q, q1); // exact: q1 is faithful
    // |p/q| > |q1| when r1 / q has q1's sign: step away from zero, else
    // toward it; q1 * (2^-24 + 2^-47) is more than half an ULP and less
    // than one and a half, so the sum rounds to the neighbour.
    const bool away = (r1 < 0.0f) == ((q < 0.0f) != (q1 < 0.0f)) && r1 != 0.0f;
    const float step = q1 * 0x1.000002p-24f;
    const float nb = away ? q1 + step : q1 - step;
    // Half the gap times q, exact (a power of two times q): the midpoint's
    // residual. No quotient of floats lies on a midpoint, so no tie.
    const float half = 0.5f * q * (nb - q1);
    return std::fabs(r1) > std::fabs(half) ? nb : q1;
}

} // namespace exact

// onb_branchless_exact: branchless with the flush and the exact quotient.
// In double, the plain division is correctly rounded already.
template <typename T>
void branchless_exact(const vec3<T>& n_in, vec3<T>& b1, vec3<T>& b2)
{
    if constexpr (sizeof(T) != sizeof(float)) {
        branchless(n_in, b1, b2);
    } else {
        const vec3<float> n(exact::flush(n_in.x), exact::flush(n_in.y), exact::flush(n_in.z));
        const float sign = copysign_one(n.z);
        const float d = sign + n.z;
        const float seed = -1.0f / d;
        const float a = exact::quotient(-1.0f, d, seed, -seed); // 1 / d = -a
        const float b = n.x * n.y * a;
        b1 = vec3<float>(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        b2 = vec3<float>(b, sign + n.y * n.y * a, -n.y);
    }
}

// mat3(b1, b2, n) from branchless: frame * (0, 0, 1) = n.
template <typename T>
mat3<T> frame(const vec3<T>& n)
{
    vec3<T> b1, b2;
    branchless(n, b1, b2);
    return mat3<T>(b1, b2, n);
}

// mat3(b1, b2, n) from branchless_exact.
template <typename T>
mat3<T> frame_exact(const vec3<T>& n)
{
    vec3<T> b1, b2;
    branchless_exact(n, b1, b2);
    return mat3<T>(b1, b2, n);
}

// Local to world: frame * v.
template <typename T>
vec3<T> to_world(const mat3<T>& f, const vec3<T>& v)
{
    return f * v;
}

// World to local: transpose(frame) * v.
template <typename T>
vec3<T> to_local(const mat3<T>& f, const vec3<T>& v)
{
    return v * f;
}

} // namespace onb
