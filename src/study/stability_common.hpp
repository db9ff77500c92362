// stability_common.hpp — small helpers the stability studies (disc, seams,
// bad inputs) share: float bits, the agreement rule, JSON pieces. Internal to
// src/study/.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "gpu/device.hpp"
#include "study/compare.hpp"

namespace onb::study {

constexpr double pi = std::numbers::pi;
constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
constexpr float inf_f = std::numeric_limits<float>::infinity();

inline std::uint32_t bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

inline float from_bits(std::uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

inline bool agreement_ok(const Agreement& a, bool exact)
{
    return a.beyond_tolerance == 0 && (!exact || a.differing == 0);
}

using nlohmann::ordered_json;

inline ordered_json device_json(const gpu::DeviceInfo& info)
{
    return info.name;
}

inline ordered_json vec_json(const glm::dvec3& v)
{
    return ordered_json::array({v.x, v.y, v.z});
}

inline ordered_json agreement_json(const Agreement& a, bool exact)
{
    return {{"components", a.components},
            {"differing", a.differing},
            {"max_ulp", a.max_ulp == UINT64_MAX ? ordered_json(nullptr) : ordered_json(a.max_ulp)},
            {"beyond_tolerance", a.beyond_tolerance},
            {"bit_exact_required", exact}};
}

inline std::string sci(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

} // namespace onb::study
