// bench.hpp — `onb bench`: streaming, ALU-bound and scene-sized timings of
// every method on a Vulkan device, a copy kernel and memcpy as the memory
// limits, a layout x workgroup-size sweep, and the GLM reference on the CPU
// (tools/cpubench, run as subprocesses), all in one JSON document.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace onb::study {

// Buffer layouts of shaders/kernels/onb_bench_stream.comp (its LAYOUT constant).
enum class BufferLayout : std::uint32_t { packed = 0, vec4 = 1, packed4 = 2, soa = 3, packed8 = 4 };
const char* name(BufferLayout l);

// The defaults the sweep chose on lavapipe (docs/bench.md says why): packed
// float triples, four per invocation as vec4 loads and stores.
inline constexpr BufferLayout default_buffer_layout = BufferLayout::packed4;
inline constexpr std::uint32_t default_local_size = 256;

struct BenchOptions {
    std::string device;       // --device selector
    bool quick = false;       // small sizes, few repetitions: seconds, for CI
    std::size_t count = 0;    // streaming normals (0: 2^24, quick 2^16)
    int reps = 0;             // timed repetitions (0: 10, quick 3)
    std::uint32_t seed = 1;   // of the normals, shared with the CPU benchmark
    bool cpu = true;          // run tools/cpubench too
    bool alu = true;          // the ALU-bound section (off: a device whose methods cost less than its noise)
    std::string cpubench_dir; // where its binaries are ("" : the build's)
};

// Runs everything; progress lines go to `log`. Throws gpu::Error on device
// failures.
nlohmann::json run_bench(const BenchOptions& options, std::ostream& log);
// A table of run_bench()'s figures (bench_table.cpp): the machine, then per
// method streaming ns per frame, its ratio to the copy kernel, the ALU net
// and the one-thread CPU columns; '-' for a skipped section.
void print_bench_table(std::ostream& out, const nlohmann::json& j);

// Figures of a bench document that no machine can produce (a null kernel
// faster than the CPU's peak, a net cost whose block medians are not all
// positive, timestamps longer than the host's clock): one message each,
// empty when there are none (bench_machine.cpp). run() checks its own
// document with it and throws ImplausibleFigures instead of returning such
// figures; `onb bench --check FILE` checks a saved one.
std::vector<std::string> implausible(const nlohmann::json& j);
// What onb bench holds per streaming normal, host and device memory
// together (its buffers must stay resident to be streamed): peak RSS on
// lavapipe 370 MB at 2^20 and 955 MB at 2^22, 190 B a normal over a 170 MB
// base (2026-12-24, the Zen 3 VM; docs/bench.md).
inline constexpr std::uint64_t bench_bytes_per_normal = 190;

// A --count whose buffers cannot fit: run_bench refuses it before it
// allocates, naming the largest count that fits.
struct CountTooLarge : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct ImplausibleFigures : std::runtime_error {
    using std::runtime_error::runtime_error;
};
void refuse_implausible(const nlohmann::json& j);

} // namespace onb::study
