#include "study/check.hpp"
#include "study/tolerance.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <ostream>

namespace onb::study {

namespace {

// One row per method for one set of `count` normals, `chunk_at(first, n)`
// giving normals first .. first + n - 1: the set goes through in chunks of
// stream_chunk, every method on each chunk before the next is made.
template <typename ChunkAt>
void check_set(gpu::FramesKernel& runner, ToleranceMode mode, const CheckOptions& options, const std::string& set,
               std::size_t count, ChunkAt chunk_at, std::vector<CheckRow>& rows)
{
    const std::size_t row0 = rows.size();
    for (Method m : options.methods) rows.push_back({runner.language(), m, set, {}, {}, false});
    for (std::size_t first = 0; first < count; first += stream_chunk) {
        const Normals normals = chunk_at(first, std::min(stream_chunk, count - first));
        for (std::size_t k = 0; k < options.methods.size(); ++k) {
            CheckRow& row = rows[row0 + k];
            const gpu::Frames device = runner.compute(row.method, normals);
            accumulate(row.agreement, compare(row.method, normals, device, mode), first);
            for (std::size_t i = 0; i < normals.size(); ++i)
                row.device_errors.add(normals[i], device[i].b1, device[i].b2);
        }
    }
    for (std::size_t k = row0; k < rows.size(); ++k) rows[k].pass = rows[k].agreement.beyond_tolerance == 0;
}

} // namespace

std::vector<CheckRow> run_check(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const CheckOptions& options)
{
    const ToleranceMode mode = tolerance_mode(info);
    std::vector<CheckRow> rows;
    check_set(
        runner, mode, options, uniform_set_name, options.uniform_count,
        [&](std::size_t first, std::size_t n) { return uniform_set(n, options.seed, first); }, rows);
    for (const auto& set : fixed_builtin_sets()) {
        const auto slice = [&](std::size_t first, std::size_t n) {
            const auto begin = set.normals.begin() + std::ptrdiff_t(first);
            return Normals(begin, begin + std::ptrdiff_t(n));
        };
        check_set(runner, mode, options, set.name, set.normals.size(), slice, rows);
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
        out << failed << " of " << rows.size()
            << " language/method/set rows disagree with the reference beyond tolerance\n";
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
        double least = 1e300, most = 0; // over the methods a bound applies to
        for (Method m : all_methods) {
            if (onb::info(m).exact_form) continue;
            least = std::min(least, tolerance_factor(m));
            most = std::max(most, tolerance_factor(m));
        }
        std::snprintf(line, sizeof line,
                      "tolerance: Vulkan precision rules, %.4gu to %.4gu x component magnitude off the exact frame by "
                      "method, plus the reference's own error (docs/tolerance.md)\n",
                      least, most);
        out << line;
    }
    // The exact forms owe the reference's bits everywhere (compare()).
    out << "exact forms: 0 ULP on every device; the GLSL kernel "
        << (info.rounding_rte_float32 ? "declares RoundingModeRTE\n"
                                      : "cannot declare RoundingModeRTE here (no shaderRoundingModeRTEFloat32)\n");
    std::snprintf(line, sizeof line, "%-4s %-16s %-11s %8s %8s %8s %9s %10s %10s %7s %9s  %s\n", "lang", "method",
                  "set", "frames", "differ", "max ulp", "beyond", "rms", "max err", "neg det", "nonfinite", "result");
    out << line;
    for (const auto& r : rows) {
        const auto& a = r.agreement;
        char ulp[24];
        if (a.max_ulp == UINT64_MAX)
            std::snprintf(ulp, sizeof ulp, "nan");
        else
            std::snprintf(ulp, sizeof ulp, "%" PRIu64, a.max_ulp);
        std::snprintf(line, sizeof line,
                      "%-4s %-16s %-11s %8" PRIu64 " %8" PRIu64 " %8s %9" PRIu64 " %10.3e %10.3e %7" PRIu64 " %9" PRIu64
                      "  %s\n",
                      std::string(name(r.language)).c_str(), std::string(name(r.method)).c_str(), r.set.c_str(),
                      r.device_errors.count, a.differing, ulp, a.beyond_tolerance, r.device_errors.rms(),
                      r.device_errors.max_error, r.device_errors.negative_det, r.device_errors.nonfinite,
                      agreement_word(r.pass, a.differing));
        out << line;
    }
}

} // namespace onb::study
