// bench_common.hpp — what the sections of `onb bench` share: the timing
// (bench_timing.hpp), the streaming rig (buffers, kernels and their
// verification), the sections' entry points. Internal to src/study/.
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
#include "study/bench_timing.hpp"

namespace onb::study {

using nlohmann::json;

// Bytes read and written per frame in a layout, and frames per invocation.
std::size_t in_bytes(BufferLayout l);
std::size_t out_bytes(BufferLayout l);
std::uint32_t per_invocation(BufferLayout l);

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

    const gpu::BenchStreamKernel& kernel(BufferLayout l, int method, std::uint32_t local);
    std::vector<gpu::Dispatch> dispatches(BufferLayout l, int method, std::uint32_t local, gpu::Buffer* src,
                                          gpu::Buffer* dst, std::size_t count);
    // All N elements: every chunk's dispatches, timed as one kernel.
    std::vector<gpu::Dispatch> all(BufferLayout l, int method, std::uint32_t local);
    // Runs one shape and compares its first buffer with the GLM reference
    // under onb check's rule (or the copy with its input); the result goes to
    // `verified`, and a warning to `log` when anything differs.
    void verify(BufferLayout l, int method, std::uint32_t local, json& verified, std::ostream& log);

private:
    gpu::Buffer* input(BufferLayout l, std::size_t c);

    gpu::Device& device_;
    std::size_t n_ = 0, chunk_ = 0, chunks_ = 0;
    std::vector<glm::vec3> normals_;
    std::map<BufferLayout, std::vector<std::unique_ptr<gpu::Buffer>>> ins_;
    std::vector<std::unique_ptr<gpu::Buffer>> outs_;
    std::map<std::tuple<int, int, std::uint32_t>, gpu::BenchStreamKernel> kernels_;
};

// The machine the figures come from: CPU model and vector ISA from
// /proc/cpuinfo, cores, Mesa and LLVM versions, lavapipe's vector width and
// the environment that changes it (bench_machine.cpp).
json machine_json(const gpu::DeviceInfo& info);
double load_average(); // 1 minute, /proc/loadavg
// The least ns per frame the ALU null kernel can take on j's machine.
double alu_floor_ns(const json& j);

// Normals in a layout, as 32-bit words.
std::vector<float> buffer_words(BufferLayout l, const std::vector<glm::vec3>& n);

// The sections, each adding its part of the JSON document.
struct Shape {
    BufferLayout layout = default_buffer_layout;
    std::uint32_t local = default_local_size;
};
json sweep_section(StreamRig& rig, Timer& timer, const std::vector<std::uint32_t>& sizes, int reps, json& fastest,
                   json& clock);
json streaming_section(StreamRig& rig, Timer& timer, Shape shape, int reps);
json scene_section(gpu::Device& device, StreamRig& rig, Timer& timer, Shape shape, int reps);
json memcpy_section(std::size_t n, int reps);
json alu_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps);
json cpu_section(const BenchOptions& o, std::size_t n, std::ostream& log);
// Vertex-shaped: packed tangent frames (4 B) against float ones (28 B).
json tangent_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps, std::ostream& log);
json bda_section(gpu::Device& device, StreamRig& rig, Timer& timer, Shape shape, int reps, const json& memcpy,
                 json& verified, std::ostream& log); // bench_bda.cpp

} // namespace onb::study
