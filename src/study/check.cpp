#include "study/check.hpp"
#include "study/tolerance.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <ostream>

namespace onb::study {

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
    if (mode == ToleranceMode::bit_exact) {
        out << "tolerance: 0 ULP for every method (IEEE division, no contraction, inversesqrt as 1 / sqrt)\n";
    } else {
        const auto by_factor = [](Method a, Method b) { return tolerance_factor(a) < tolerance_factor(b); };
        const auto [least, most] = std::minmax_element(all_methods.begin(), all_methods.end(), by_factor);
        std::snprintf(line, sizeof line,
                      "tolerance: Vulkan precision rules, %.4gu to %.4gu x component magnitude off the exact frame by "
                      "method, plus the reference's own error (docs/tolerance.md)\n",
                      tolerance_factor(*least), tolerance_factor(*most));
        out << line;
    }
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

} // namespace onb::study
