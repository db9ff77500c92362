// metrics.hpp — how good a frame is, and how far apart two floats are.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "onb/onb.hpp"

namespace onb {

// |v| - 1 from |v|^2 - 1, which keeps its digits when |v| is near 1 (as for
// every frame scored here); sqrt(|v|^2) - 1 would cancel them.
inline double length_minus_one(const vec3<double>& v)
{
    const double d = glm::dot(v, v);
    return (d - 1.0) / (std::sqrt(d) + 1.0);
}

// Duff et al. 2017, footnote 1: the mean of the six squared deviations of
// (n, b1, b2) from an orthonormal basis, evaluated in double from the float
// vectors (or double ones). The per-frame "RMS deviation" is its square root; a set's RMS error
// is the square root of its mean over the set.
template <typename T>
double squared_error(const vec3<T>& n, const vec3<T>& b1, const vec3<T>& b2)
{
    const vec3<double> N(n), U(b1), V(b2);
    const double en = length_minus_one(N), eu = length_minus_one(U), ev = length_minus_one(V);
    const double nu = glm::dot(N, U), nv = glm::dot(N, V), uv = glm::dot(U, V);
    return (en * en + eu * eu + ev * ev + nu * nu + nv * nv + uv * uv) / 6.0;
}

template <typename T>
double frame_error(const vec3<T>& n, const vec3<T>& b1, const vec3<T>& b2)
{
    return std::sqrt(squared_error(n, b1, b2));
}

// det[b1 b2 n] = dot(cross(b1, b2), n), in double: +1 for a right-handed frame.
inline double determinant(const vec3<float>& n, const vec3<float>& b1, const vec3<float>& b2)
{
    return glm::dot(glm::cross(vec3<double>(b1), vec3<double>(b2)), vec3<double>(n));
}

inline bool all_finite(const vec3<float>& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Distance in units in the last place: how many floats lie between a and b
// (0 when equal bit for bit; +0 and -0 count as one apart, so a sign flip of
// zero is not hidden). NaN against anything but the same NaN bits is "far".
inline std::uint64_t ulp_distance(float a, float b)
{
    std::uint32_t ua, ub;
    std::memcpy(&ua, &a, 4);
    std::memcpy(&ub, &b, 4);
    if (ua == ub) return 0;
    if (std::isnan(a) || std::isnan(b)) return UINT64_MAX;
    // Map to a monotonic integer line where -0 and +0 are neighbours.
    auto key = [](std::uint32_t u) -> std::int64_t {
        return (u & 0x80000000u) ? -std::int64_t(u & 0x7fffffffu) - 1 : std::int64_t(u);
    };
    const std::int64_t d = key(ua) - key(ub);
    return std::uint64_t(d < 0 ? -d : d);
}

} // namespace onb

namespace onb {

// Footnote-1 statistics over a set of frames.
struct ErrorStats {
    std::uint64_t count = 0;
    double sum_squared = 0;  // of the per-frame squared error
    double max_error = 0;    // largest per-frame RMS deviation
    std::uint64_t worst = 0; // index of the frame with max_error
    std::uint64_t negative_det = 0;
    std::uint64_t nonfinite = 0; // frames with a NaN or infinite component

    void add(const vec3<float>& n, const vec3<float>& b1, const vec3<float>& b2)
    {
        const std::uint64_t index = count++;
        if (!all_finite(b1) || !all_finite(b2)) {
            nonfinite++;
            return;
        }
        const double e2 = squared_error(n, b1, b2);
        sum_squared += e2;
        if (std::sqrt(e2) > max_error || index == 0) {
            max_error = std::sqrt(e2);
            worst = index;
        }
        if (determinant(n, b1, b2) < 0) negative_det++;
    }
    // RMS over the finite frames.
    double rms() const
    {
        const std::uint64_t finite = count - nonfinite;
        return finite ? std::sqrt(sum_squared / double(finite)) : 0.0;
    }
};

} // namespace onb
