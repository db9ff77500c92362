#include "study/bench_timing.hpp"

#include <algorithm>
#include <chrono>
#include <span>

namespace onb::study {

Stats stats(std::vector<double> v)
{
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {med, v.front(), v.back()};
}

json frame_json(const std::vector<double>& ns, std::size_t frames, std::size_t bytes_per_frame)
{
    const Stats s = stats(ns);
    const double f = double(frames);
    return {{"ns_per_frame", s.median / f},
            {"min", s.min / f},
            {"max", s.max / f},
            {"gb_per_s", double(bytes_per_frame) * f / s.median},
            {"reps", ns.size()}};
}

namespace {
double since_ns(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

// A submission that does nothing (zero workgroups of a real kernel, same
// bindings): what every submission costs besides its work.
double Timer::empty_submission_ns(const gpu::Dispatch& like)
{
    gpu::Dispatch none = like;
    none.groups = 0;
    const auto t0 = std::chrono::steady_clock::now();
    device_.run(std::span<const gpu::Dispatch>(&none, 1), false);
    return since_ns(t0);
}

// One kernel alone: its timestamps over its wall time less the overhead.
double Timer::kernel_coverage(const std::vector<gpu::Dispatch>& kernel, double overhead)
{
    const auto t0 = std::chrono::steady_clock::now();
    const auto t = device_.run(kernel, true);
    const double wall = since_ns(t0) - overhead;
    double gpu = 0;
    for (double x : t) gpu += x;
    return wall > 0 ? gpu / wall : 0;
}

std::vector<std::vector<double>> Timer::wall(const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps)
{
    std::vector<std::vector<double>> ns(kernels.size());
    std::vector<double> overheads;
    for (int r = -1; r < reps; ++r) {
        overheads.push_back(empty_submission_ns(kernels[0][0]));
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            device_.run(kernels[k], false);
            const double dt = since_ns(t0);
            if (r >= 0) ns[k].push_back(dt);
        }
    }
    // The median overhead, one empty submission per round: on a busy machine
    // a single one can lose the CPU for milliseconds, more than a kernel.
    const Stats o = stats(overheads);
    for (auto& k : ns)
        for (double& t : k) t -= o.median;
    clock_["used"] = "wall";
    clock_["submission_overhead_ns"] = {{"median", o.median}, {"min", o.min}, {"max", o.max}};
    return ns;
}

std::vector<std::vector<double>> Timer::interleaved(const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps)
{
    std::vector<gpu::Dispatch> round;
    for (const auto& k : kernels) round.insert(round.end(), k.begin(), k.end());
    std::vector<std::vector<double>> ns(kernels.size());
    std::vector<double> cover;
    for (int r = -1; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto t = device_.run(round, true);
        const double wall_ns = since_ns(t0);
        if (r < 0) continue; // warm-up: first touch of pages, caches, thread pool
        double gpu = 0;
        for (double x : t) gpu += x;
        cover.push_back(gpu / wall_ns);
        std::size_t d = 0;
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            double sum = 0;
            for (std::size_t j = 0; j < kernels[k].size(); ++j) sum += t[d++];
            ns[k].push_back(sum);
        }
    }
    coverage_.insert(coverage_.end(), cover.begin(), cover.end());
    const double overhead = empty_submission_ns(kernels[0][0]);
    std::vector<double> per_kernel;
    // One try more where a kernel falls short: on a busy machine a single
    // submission can lose the CPU between its timestamps' neighbours.
    for (const auto& k : kernels) {
        const double c = kernel_coverage(k, overhead);
        per_kernel.push_back(c >= min_coverage ? c : std::max(c, kernel_coverage(k, overhead)));
    }
    const Stats c = stats(cover), pk = stats(per_kernel);
    json check = {{"median", c.median},
                  {"min", c.min},
                  {"max", c.max},
                  {"kernel_min", pk.min},
                  {"kernel_max", pk.max},
                  {"what", "GPU timestamp intervals over host wall time: per round, "
                           "and per kernel alone less an empty submission"}};
    clock_ = json::object();
    if (c.median >= min_coverage && pk.min >= min_coverage) {
        clock_ = {{"used", "timestamps"}, {"timestamp_coverage", check}};
        return ns;
    }
    auto w = wall(kernels, reps);
    clock_["timestamp_coverage"] = check;
    clock_["why"] = "timestamps covered less than " + std::to_string(min_coverage).substr(0, 3) + " of the wall time";
    return w;
}

json Timer::coverage_json() const
{
    const Stats c = stats(coverage_);
    return {{"median", c.median},
            {"min", c.min},
            {"max", c.max},
            {"what", "sum of GPU timestamp intervals over host wall time, per submission"}};
}

} // namespace onb::study
