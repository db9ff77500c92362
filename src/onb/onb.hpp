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

// mat3(b1, b2, n) from branchless: frame * (0, 0, 1) = n.
template <typename T>
mat3<T> frame(const vec3<T>& n)
{
    vec3<T> b1, b2;
    branchless(n, b1, b2);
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
