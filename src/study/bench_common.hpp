// bench_common.hpp — what the sections of `onb bench` share: statistics over
// repetitions, interleaved timing, the streaming rig (buffers, kernels and
// their verification). Internal to src/study/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <tuple>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "gpu/device.hpp"
#include "gpu/kernels.hpp"
#include "study/bench.hpp"

namespace onb::bench {

using nlohmann::json;

struct Stats {
    double median = 0, min = 0, max = 0;
};
Stats stats(std::vector<double> v);

// ns per frame (median, min, max) and GB/s at the median.
json frame_json(const std::vector<double>& ns, std::size_t frames, std::size_t bytes_per_frame);

// Bytes read and written per frame in a layout, and frames per invocation.
std::size_t in_bytes(Layout l);
std::size_t out_bytes(Layout l);
std::uint32_t per_invocation(Layout l);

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

// The streaming benchmark's state: N normals split into buffers of `chunk`
// elements (so the largest layout fits one binding and one allocation), one
// input per format, one shared output, and the kernels of
// shaders/kernels/onb_bench_stream.comp by (layout, method, local size).
// Method -1 is the copy kernel.
class StreamRig {
public:
    StreamRig(gpu::Device& device, std::size_t n, std::uint32_t seed);
    std::size_t count() const { return n_; }
    std::size_t chunk() const { return chunk_; }
    const std::vector<glm::vec3>& normals() const { return normals_; }

    const gpu::BenchStreamKernel& kernel(Layout l, int method, std::uint32_t local);
    std::vector<gpu::Dispatch> dispatches(Layout l, int method, std::uint32_t local, gpu::Buffer* src,
                                          gpu::Buffer* dst, std::size_t count);
    // All N elements: every chunk's dispatches, timed as one kernel.
    std::vector<gpu::Dispatch> all(Layout l, int method, std::uint32_t local);
    // Runs one shape and compares its first buffer with the GLM reference
    // under onb check's rule (or the copy with its input); the result goes to
    // `verified`, and a warning to `log` when anything differs.
    void verify(Layout l, int method, std::uint32_t local, json& verified, std::ostream& log);

private:
    gpu::Buffer* input(Layout l, std::size_t c);

    gpu::Device& device_;
    std::size_t n_ = 0, chunk_ = 0, chunks_ = 0;
    std::vector<glm::vec3> normals_;
    std::map<Layout, std::vector<std::unique_ptr<gpu::Buffer>>> ins_;
    std::vector<std::unique_ptr<gpu::Buffer>> outs_;
    std::map<std::tuple<int, int, std::uint32_t>, std::unique_ptr<gpu::BenchStreamKernel>> kernels_;
};

// The machine the figures come from: CPU model and vector ISA from
// /proc/cpuinfo, cores, Mesa and LLVM versions, lavapipe's vector width and
// the environment that changes it (bench_machine.cpp).
json machine_json(const gpu::DeviceInfo& info);
double load_average(); // 1 minute, /proc/loadavg
// The least ns per frame the ALU null kernel can take on j's machine.
double alu_floor_ns(const json& j);

// Normals in a layout, as 32-bit words.
std::vector<float> layout_words(Layout l, const std::vector<glm::vec3>& n);

// The sections, each adding its part of the JSON document.
struct Shape {
    Layout layout = default_layout;
    std::uint32_t local = default_local_size;
};
json sweep_section(StreamRig& rig, Timer& timer, const std::vector<std::uint32_t>& sizes, int reps, json& fastest,
                   json& clock);
json streaming_section(StreamRig& rig, Timer& timer, Shape shape, int reps);
json scene_section(gpu::Device& device, StreamRig& rig, Timer& timer, Shape shape, int reps);
json memcpy_section(std::size_t n, int reps);
json alu_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps);
json cpu_section(const Options& o, std::size_t n, std::ostream& log);
// Vertex-shaped: packed tangent frames (4 B) against float ones (28 B).
json tangent_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps, std::ostream& log);
json bda_section(gpu::Device& device, StreamRig& rig, Timer& timer, Shape shape, int reps, const json& memcpy,
                 json& verified, std::ostream& log); // bench_bda.cpp

} // namespace onb::bench
