// random.hpp — the counter-based generator shared by the host and the kernels
// (shaders/onb_random.glsl is its GLSL twin): the same (seed, index) gives the
// same numbers on the CPU and on any device.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace onb {

// pcg4d from Jarzynski & Olano 2020, "Hash Functions for GPU Rendering"
// (JCGT 9(3)): four 32-bit outputs from four 32-bit inputs, all of which mix.
inline glm::uvec4 pcg4d(glm::uvec4 v)
{
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

// A double in [0, 1) with 53 random bits from two 32-bit words.
inline double unit_double(std::uint32_t hi, std::uint32_t lo)
{
    const std::uint64_t bits = (std::uint64_t(hi >> 5) << 26) | (lo >> 6);
    return double(bits) * 0x1p-53;
}

// A direction uniform on the sphere, drawn in double precision (Marsaglia
// 1972: a point uniform in the unit disc, lifted to the sphere, no
// trigonometry) and rounded to float only at the end. Draw k of element
// `index` hashes (index, seed, k, 0x6f6e62); the first draw inside the disc
// is kept.
inline glm::dvec3 uniform_direction(std::uint32_t seed, std::uint32_t index)
{
    for (std::uint32_t k = 0;; ++k) {
        const glm::uvec4 r = pcg4d(glm::uvec4(index, seed, k, 0x6f6e62u));
        const double u = 2.0 * unit_double(r.x, r.y) - 1.0;
        const double v = 2.0 * unit_double(r.z, r.w) - 1.0;
        const double s = u * u + v * v;
        if (s < 1.0 && s > 0.0) {
            const double f = 2.0 * std::sqrt(1.0 - s);
            return glm::dvec3(u * f, v * f, 1.0 - 2.0 * s);
        }
    }
}

} // namespace onb
