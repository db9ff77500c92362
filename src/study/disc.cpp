#include "study/disc.hpp"

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "study/stability_common.hpp"
#include "study/float_ops.hpp"

namespace onb::study {

DiscReport run_disc(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                    std::size_t side)
{
    DiscReport report;
    report.side = side;
    const Normals normals = disc_grid(side);
    // disc_grid() drops the cells outside the disc; find each point's cell
    // again from x = 2 (j + 1/2) / side - 1 and y = 1 - 2 (i + 1/2) / side.
    std::vector<std::size_t> cell(normals.size());
    for (std::size_t k = 0; k < normals.size(); ++k) {
        const auto j = std::size_t(std::lround((double(normals[k].x) + 1.0) * double(side) / 2.0 - 0.5));
        const auto i = std::size_t(std::lround((1.0 - double(normals[k].y)) * double(side) / 2.0 - 0.5));
        cell[k] = i * side + j;
    }
    for (Method m : methods) {
        DiscMethod d{m,  std::vector<float>(side * side, nan_f),   {},
                     {}, bit_exact_required(tolerance_mode(info)), false};
        const gpu::Frames frames = runner.compute(m, normals);
        d.agreement = compare(m, normals, frames, tolerance_mode(info));
        d.stats = error_stats(normals, frames);
        for (std::size_t k = 0; k < normals.size(); ++k) {
            const auto& f = frames[k];
            d.error[cell[k]] =
                all_finite(f.b1) && all_finite(f.b2) ? float(frame_error(normals[k], f.b1, f.b2)) : inf_f;
        }
        d.pass = agreement_ok(d.agreement, d.must_be_bit_exact);
        report.methods.push_back(std::move(d));
    }
    return report;
}

Figure2 run_figure2(gpu::Device& device, std::size_t points)
{
    Figure2 f;
    std::vector<std::pair<float, float>> pairs;
    const double lo = -1.0 + 3e-8, hi = -1.0 + 5e-7;
    for (std::size_t i = 0; i < points; ++i) {
        const double z = points > 1 ? lo + (hi - lo) * double(i) / double(points - 1) : lo;
        f.z.push_back(z);
        f.dbl.push_back(1.0 / (1.0 + z));
        pairs.emplace_back(1.0f, float(z));
    }
    const auto dev = float_ops_on_device(device, pairs);
    const auto cpu = float_ops_on_cpu(pairs);
    f.allowed_ulp = device.info().is_exact_cpu_driver() ? 0 : 3;
    for (std::size_t i = 0; i < points; ++i) {
        f.single.push_back(dev[i].reciprocal_of_sum);
        f.ratio.push_back(f.dbl[i] / double(dev[i].reciprocal_of_sum));
        f.max_ulp = std::max(f.max_ulp, ulp_distance(dev[i].reciprocal_of_sum, cpu[i].reciprocal_of_sum));
    }
    f.device_matches_cpu = f.max_ulp <= f.allowed_ulp;
    return f;
}

std::string disc_json(const gpu::DeviceInfo& info, const DiscReport& disc, const Figure2& fig2)
{
    ordered_json j;
    j["device"] = device_json(info);
    j["side"] = disc.side;
    j["grid"] = "x = 2 (j + 1/2) / side - 1, y = 1 - 2 (i + 1/2) / side, z = -sqrt(1 - x^2 - y^2); "
                "row-major error[method][i][j], NaN outside the disc";
    ordered_json methods = ordered_json::object();
    ordered_json order = ordered_json::array();
    for (const auto& d : disc.methods) {
        order.push_back(std::string(name(d.method)));
        methods[std::string(name(d.method))] = {{"points", d.stats.count},
                                                {"rms", d.stats.rms()},
                                                {"max", d.stats.max_error},
                                                {"negative_det", d.stats.negative_det},
                                                {"nonfinite", d.stats.nonfinite},
                                                {"agreement", agreement_json(d.agreement, d.must_be_bit_exact)},
                                                {"pass", d.pass}};
    }
    j["order"] = order;
    j["methods"] = methods;
    j["figure2"] = {{"z", fig2.z},
                    {"single", fig2.single},
                    {"double", fig2.dbl},
                    {"ratio", fig2.ratio},
                    {"max_ulp", fig2.max_ulp},
                    {"allowed_ulp", fig2.allowed_ulp},
                    {"device_matches_cpu", fig2.device_matches_cpu}};
    return j.dump(1) + "\n";
}

void print_disc(std::ostream& out, const DiscReport& disc, const Figure2& fig2)
{
    char line[256];
    out << "Figure 1 disc, " << disc.side << " x " << disc.side
        << " grid, footnote-1 error of the device's frames; device against the CPU reference\n";
    std::snprintf(line, sizeof line, "%-16s %8s %10s %10s %7s %9s %8s  %s\n", "method", "points", "rms", "max",
                  "neg det", "nonfinite", "differ", "result");
    out << line;
    for (const auto& d : disc.methods) {
        std::snprintf(line, sizeof line,
                      "%-16s %8" PRIu64 " %10.3e %10.3e %7" PRIu64 " %9" PRIu64 " %8" PRIu64 "  %s\n",
                      std::string(name(d.method)).c_str(), d.stats.count, d.stats.rms(), d.stats.max_error,
                      d.stats.negative_det, d.stats.nonfinite, d.agreement.differing, d.pass ? "ok" : "FAIL");
        out << line;
    }
    double worst = 1;
    for (double r : fig2.ratio) worst = std::max(worst, std::max(r, 1.0 / r));
    out << "Figure 2: 1/(1 + z) at " << fig2.z.size() << " z in [-1 + 3e-8, -1 + 5e-7]: float off by up to a factor "
        << sci(worst) << "; device against CPU: " << fig2.max_ulp << " ulp (allowed " << fig2.allowed_ulp << ")"
        << (fig2.device_matches_cpu ? "" : " FAIL") << "\n";
}

} // namespace onb::study
