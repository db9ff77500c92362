#include "study/compare.hpp"

#include <algorithm>
#include <cmath>

#include "study/tolerance.hpp"

namespace onb::study {

gpu::Frames reference_frames(Method m, const Normals& normals)
{
    gpu::Frames out(normals.size());
    for (std::size_t i = 0; i < normals.size(); ++i) out[i] = compute(m, vec3<float>(normals[i]));
    return out;
}

ErrorStats error_stats(const Normals& normals, const gpu::Frames& frames)
{
    ErrorStats s;
    for (std::size_t i = 0; i < normals.size(); ++i) s.add(normals[i], frames[i].b1, frames[i].b2);
    return s;
}

Agreement compare(Method m, const Normals& normals, const gpu::Frames& device, ToleranceMode mode)
{
    const gpu::Frames ref = reference_frames(m, normals);
    // An exact form owes its bits on every driver (docs/tolerance.md).
    const bool exact = bit_exact_required(mode) || info(m).exact_form;
    Agreement a;
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const float* d = &device[i].b1.x;
        const float* r = &ref[i].b1.x;
        const auto tol = exact ? std::array<double, 6>{} : vulkan_tolerance(m, normals[i], ref[i]);
        bool beyond = false;
        for (int c = 0; c < 6; ++c) {
            a.components++;
            const std::uint64_t ulp = ulp_distance(d[c], r[c]);
            if (ulp == 0) continue;
            a.differing++;
            a.max_ulp = std::max(a.max_ulp, ulp);
            // NaN against NaN (any sign or payload) agrees: the one exception.
            // Otherwise bit-exact means every bit, the sign of zero too (a
            // difference of 0 would pass a bound of 0); elsewhere the bound
            // decides.
            const bool both_nan = std::isnan(d[c]) && std::isnan(r[c]);
            const double diff = std::abs(double(d[c]) - double(r[c]));
            if (!both_nan && (exact || !(diff <= tol[c]))) beyond = true;
        }
        if (beyond && a.beyond_tolerance++ == 0) a.first_beyond = i;
    }
    return a;
}

void accumulate(Agreement& total, const Agreement& part, std::uint64_t first)
{
    if (part.beyond_tolerance && !total.beyond_tolerance) total.first_beyond = first + part.first_beyond;
    total.components += part.components;
    total.differing += part.differing;
    total.max_ulp = std::max(total.max_ulp, part.max_ulp);
    total.beyond_tolerance += part.beyond_tolerance;
}

ToleranceMode tolerance_mode(const gpu::DeviceInfo& info)
{
    return info.is_exact_cpu_driver() ? ToleranceMode::bit_exact : ToleranceMode::vulkan_rules;
}

} // namespace onb::study
