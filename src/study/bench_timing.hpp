// bench_timing.hpp — how `onb bench` times: statistics over repetitions,
// ns per frame as JSON, and the Timer that proves its clock covered the work.
// Internal to src/study/.
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/device.hpp"

namespace onb::study {

using nlohmann::json;

struct Stats {
    double median = 0, min = 0, max = 0;
};
Stats stats(std::vector<double> v);

// ns per frame (median, min, max) and GB/s at the median.
json frame_json(const std::vector<double>& ns, std::size_t frames, std::size_t bytes_per_frame);

// Times several kernels, each a run of dispatches: `reps` rounds after one
// warm-up round, the kernels interleaved within each round (A B C A B C ...),
// one submission per round. Returns each kernel's ns per round.
//
// Every timing proves that it covered the work: the GPU time of each round
// over its host wall time is that round's coverage, and each kernel is also
// run once alone and its timestamps compared with its own wall time less the
// overhead of an empty submission. Where the section's median coverage or
// any kernel's is below 0.9, the section is timed again by the host's wall
// clock (one submission per kernel, interleaved, the median time of an
// empty submission, one per round, subtracted). Which clock gave the
// figures, and why, is in clock_json() until the next call.
class Timer {
public:
    explicit Timer(gpu::Device& device) : device_(device) {}
    std::vector<std::vector<double>> interleaved(const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps);
    // Wall-clock rounds only (for kernels whose timestamps are known not to
    // bracket them, or to compare the clocks).
    std::vector<std::vector<double>> wall(const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps);
    json coverage_json() const;
    const json& clock_json() const { return clock_; }

private:
    double empty_submission_ns(const gpu::Dispatch& like);
    double kernel_coverage(const std::vector<gpu::Dispatch>& kernel, double overhead);

    gpu::Device& device_;
    std::vector<double> coverage_;
    json clock_;
};

// Below this share of the host's wall time, timestamps did not cover the work.
inline constexpr double min_coverage = 0.9;

} // namespace onb::study
