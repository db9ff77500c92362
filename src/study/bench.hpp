// bench.hpp — `onb bench`: streaming, ALU-bound and scene-sized timings of
// every method on a Vulkan device, a copy kernel and memcpy as the memory
// limits, a layout x workgroup-size sweep, and the GLM reference on the CPU
// (tools/cpubench, run as subprocesses), all in one JSON document.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace onb::bench {

// Buffer layouts of shaders/kernels/onb_bench_stream.comp (its LAYOUT constant).
enum class Layout : std::uint32_t { packed = 0, vec4 = 1, packed4 = 2, soa = 3, packed8 = 4 };
const char* name(Layout l);

// The defaults the sweep chose on lavapipe (docs/bench.md says why): packed
// float triples, four per invocation as vec4 loads and stores.
inline constexpr Layout default_layout = Layout::packed4;
inline constexpr std::uint32_t default_local_size = 256;

struct Options {
    std::string device;        // --device selector
    bool quick = false;        // small sizes, few repetitions: seconds, for CI
    std::size_t count = 0;     // streaming normals (0: 2^24, quick 2^16)
    int reps = 0;              // timed repetitions (0: 10, quick 3)
    std::uint32_t seed = 1;    // of the normals, shared with the CPU benchmark
    bool cpu = true;           // run tools/cpubench too
    std::string cpubench_dir;  // where its binaries are ("" : the build's)
};

// Runs everything; progress lines go to `log`. Throws gpu::Error on device
// failures.
nlohmann::json run(const Options& options, std::ostream& log);

} // namespace onb::bench
