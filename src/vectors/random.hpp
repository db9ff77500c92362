// random.hpp — the counter-based input generators shared by the host and the
// kernels (shaders/kernels/onb_random.glsl is the GLSL twin, operation for
// operation): the same (seed, index) gives the same direction on the CPU and
// on a device with IEEE arithmetic (lavapipe).
#pragma once

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/vec3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <glm/gtc/type_precision.hpp>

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

// A float in [0, 1) on the 2^-24 grid from one word.
inline float unit_float(std::uint32_t w)
{
    return float(std::int32_t(w >> 8)) * 0x1p-24f;
}

// How `onb accuracy` makes its unit vectors. The paper does not say how it
// made its billion; these three bracket the usual choices.
enum class Generator {
    // Marsaglia 1972 (uniform in the disc, lifted to the sphere) in double,
    // rounded to float at the end: |n| - 1 is as small as float allows.
    double_rounded,
    // z uniform and phi uniform, computed in float: r = sqrt(1 - z^2),
    // (r cos phi, r sin phi, z).
    float_angles,
    // Three float Gaussians (Box-Muller), normalised in float.
    gaussian,
};

constexpr std::string_view name(Generator g)
{
    switch (g) {
    case Generator::double_rounded: return "double";
    case Generator::float_angles: return "float-angles";
    case Generator::gaussian: return "gaussian";
    }
    return "?";
}

inline std::optional<Generator> parse_generator(std::string_view s)
{
    for (Generator g : {Generator::double_rounded, Generator::float_angles, Generator::gaussian})
        if (name(g) == s) return g;
    return std::nullopt;
}

// The hash input for element `index` (64-bit) of stream `salt`, draw k.
inline glm::uvec4 draw(std::uint32_t seed, std::uint64_t index, std::uint32_t k, std::uint32_t salt)
{
    return pcg4d(glm::uvec4(std::uint32_t(index), seed, k, salt ^ std::uint32_t(index >> 32)));
}

// Generator::double_rounded before rounding: Marsaglia's point uniform in
// the unit disc, lifted to the sphere, all in double. Each hash gives two
// candidate points with 31-bit coordinates (a 2^-30 grid: far finer than the
// float the result is rounded to); the first inside the disc is kept, and a
// further draw is needed only when both fall outside (4.6%).
inline glm::dvec3 uniform_direction(std::uint32_t seed, std::uint64_t index)
{
    for (std::uint32_t k = 0;; ++k) {
        const glm::uvec4 r = draw(seed, index, k, 0x6f6e62u);
        const glm::dvec4 c = glm::dvec4(glm::ivec4(r >> 1u)) * 0x1p-30 - 1.0;
        const double s1 = c.x * c.x + c.y * c.y;
        const double s2 = c.z * c.z + c.w * c.w;
        const bool first = s1 < 1.0 && s1 > 0.0;
        const bool second = s2 < 1.0 && s2 > 0.0;
        if (first || second) {
            const double u = first ? c.x : c.z, v = first ? c.y : c.w, s = first ? s1 : s2;
            const double f = 2.0 * std::sqrt(1.0 - s);
            return glm::dvec3(u * f, v * f, 1.0 - 2.0 * s);
        }
    }
}

// (cos, sin) of 2 pi t for t in [0, 1), from +, *, floor only (no libm), so
// that the GLSL twin gives the same bits: quadrant reduction, then Taylor
// polynomials on [-pi/4, pi/4] (error below 4e-9 before rounding).
inline glm::vec2 cos_sin_turns(float t)
{
    const float q = std::floor(4.0f * t + 0.5f);
    const float f = 4.0f * t - q;
    const float a = f * 1.57079632679f;
    const float a2 = a * a;
    const float s =
        a * (1.0f + a2 * (-0.166666667f + a2 * (0.00833333333f + a2 * (-0.000198412698f + a2 * 2.75573192e-6f))));
    const float c = 1.0f + a2 * (-0.5f + a2 * (0.0416666667f + a2 * (-0.00138888889f + a2 * 2.48015873e-5f)));
    switch (int(q) & 3) {
    case 0: return {c, s};
    case 1: return {-s, c};
    case 2: return {-c, -s};
    default: return {s, -c};
    }
}

// Natural log for x in (0, 1], from frexp, +, *, / (no libm): log(m 2^e) with
// m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s), s = (m - 1)/(m + 1).
inline float log_unit(float x)
{
    int e = 0;
    float m = std::frexp(x, &e); // [0.5, 1)
    if (m < 0.707106781f) {
        m = 2.0f * m;
        e = e - 1;
    }
    const float s = (m - 1.0f) / (m + 1.0f);
    const float s2 = s * s;
    const float p = 2.0f * s * (1.0f + s2 * (0.333333333f + s2 * (0.2f + s2 * (0.142857143f + s2 * 0.111111111f))));
    return float(e) * 0.693147181f + p;
}

// One unit vector from the chosen generator, as the device makes it.
inline glm::vec3 generate(Generator g, std::uint32_t seed, std::uint64_t index)
{
    switch (g) {
    case Generator::double_rounded: return glm::vec3(uniform_direction(seed, index));
    case Generator::float_angles: {
        const glm::uvec4 r = draw(seed, index, 0, 0x616e67u);
        const float z = 1.0f - 2.0f * unit_float(r.x);
        const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const glm::vec2 cs = cos_sin_turns(unit_float(r.y));
        return {rho * cs.x, rho * cs.y, z};
    }
    case Generator::gaussian: {
        const glm::uvec4 r = draw(seed, index, 0, 0x676175u);
        const float rho1 = std::sqrt(-2.0f * log_unit(unit_float(r.x) + 0x1p-24f));
        const float rho2 = std::sqrt(-2.0f * log_unit(unit_float(r.z) + 0x1p-24f));
        const glm::vec2 cs1 = cos_sin_turns(unit_float(r.y));
        const glm::vec2 cs2 = cos_sin_turns(unit_float(r.w));
        const glm::vec3 v(rho1 * cs1.x, rho1 * cs1.y, rho2 * cs2.x);
        const float d = v.x * v.x + v.y * v.y + v.z * v.z;
        if (!(d > 0.0f)) return {0.0f, 0.0f, 1.0f};
        return v * (1.0f / std::sqrt(d));
    }
    }
    return {0, 0, 1};
}

} // namespace onb
