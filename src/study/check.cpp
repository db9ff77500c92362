#include "study/check.hpp"

#include <cinttypes>
#include <cstdio>
#include <ostream>

#include "study/tolerance.hpp"

namespace onb {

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
    const bool exact = bit_exact_required(mode, m);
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

ToleranceMode tolerance_mode(const gpu::DeviceInfo& info)
{
    return info.is_exact_cpu_driver() ? ToleranceMode::bit_exact_where_possible : ToleranceMode::vulkan_rules;
}

std::vector<CheckRow> run_check(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const CheckOptions& options)
{
    const ToleranceMode mode = tolerance_mode(info);
    std::vector<CheckRow> rows;
    for (const auto& set : builtin_sets(options.uniform_count, options.seed)) {
        for (Method m : options.methods) {
            CheckRow row{runner.language(), m, set.name, {}, {}, false};
            const gpu::Frames device = runner.compute(m, set.normals);
            row.agreement = compare(m, set.normals, device, mode);
            row.device_errors = error_stats(set.normals, device);
            row.pass = row.agreement.beyond_tolerance == 0;
            rows.push_back(row);
        }
    }
    return rows;
}

int print_verdict(std::ostream& out, const std::vector<CheckRow>& rows, std::uint64_t validation_messages)
{
    if (validation_messages) {
        out << "validation layer: " << validation_messages << " messages\n";
        return 1;
    }
    std::size_t failed = 0;
    for (const auto& r : rows) failed += !r.pass;
    if (failed)
        out << failed << " of " << rows.size() << " language/method/set rows disagree with the reference beyond tolerance\n";
    else
        out << "all " << rows.size() << " language/method/set rows agree with the reference within tolerance\n";
    return failed ? 1 : 0;
}

void print_check(std::ostream& out, const gpu::DeviceInfo& info, ToleranceMode mode, const std::vector<CheckRow>& rows)
{
    char line[256];
    out << "onb check on device " << info.index << ": " << info.name << " (" << info.type << ", " << info.driver
        << ")\n";
    out << (mode == ToleranceMode::bit_exact_where_possible
                ? "tolerance: 0 ULP (IEEE division, no contraction); hughes-moller and stark within the Vulkan "
                  "inversesqrt bound\n"
                : "tolerance: Vulkan precision rules, 16u to 25u x component magnitude by method (docs/tolerance.md)\n");
    std::snprintf(line, sizeof line, "%-4s %-14s %-11s %8s %8s %8s %9s %10s %10s %7s %9s  %s\n", "lang", "method", "set",
                  "frames", "differ", "max ulp", "beyond", "rms", "max err", "neg det", "nonfinite", "result");
    out << line;
    for (const auto& r : rows) {
        const auto& a = r.agreement;
        char ulp[24];
        if (a.max_ulp == UINT64_MAX)
            std::snprintf(ulp, sizeof ulp, "nan");
        else
            std::snprintf(ulp, sizeof ulp, "%" PRIu64, a.max_ulp);
        std::snprintf(line, sizeof line, "%-4s %-14s %-11s %8" PRIu64 " %8" PRIu64 " %8s %9" PRIu64 " %10.3e %10.3e %7" PRIu64
                      " %9" PRIu64 "  %s\n",
                      std::string(name(r.language)).c_str(), std::string(name(r.method)).c_str(), r.set.c_str(), r.device_errors.count, a.differing, ulp,
                      a.beyond_tolerance, r.device_errors.rms(), r.device_errors.max_error, r.device_errors.negative_det,
                      r.device_errors.nonfinite, r.pass ? "ok" : "FAIL");
        out << line;
    }
}

} // namespace onb
