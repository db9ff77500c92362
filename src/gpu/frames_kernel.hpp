// frames_kernel.hpp — the frames kernel (onb_frames.comp or its HLSL twin)
// over a list of normals on a Vulkan device: splits the work into buffers and
// dispatches that fit the device, poisons and guards the output, and reads it
// back. (Named after its shader, as the typed entries of kernels.hpp are.)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "gpu/device.hpp"
#include "onb/method.hpp"
#include "vectors/sets.hpp"

namespace onb::gpu {

using Frames = std::vector<Basis<float>>;

// The language of the frames kernel FramesKernel dispatches: onb_frames.comp
// (onb.glsl), onb_frames.comp.hlsl (onb.hlsl) or onb_frames.comp.slang
// (`import onb;`), with the same bindings, push constants and method constant.
enum class Language { glsl, hlsl, slang };
inline constexpr std::array<Language, 3> all_languages = {Language::glsl, Language::hlsl, Language::slang};

constexpr std::string_view name(Language l)
{
    return l == Language::glsl ? "glsl" : l == Language::hlsl ? "hlsl" : "slang";
}

// Whether this build carries the language's kernel: Slang's only where
// slangc was found at build time (tools/bootstrap.sh test pins it).
bool built(Language l);

inline std::optional<Language> parse_language(std::string_view s)
{
    for (Language l : all_languages)
        if (name(l) == s) return l;
    return std::nullopt;
}

struct FramesLimits {
    // Workgroup size of the GLSL kernel (specialization constant 0). The HLSL
    // kernel's is fixed by its [numthreads], which HLSL cannot specialize.
    std::uint32_t local_size = 64;
    // At most this many elements per buffer (0: as many as the device allows).
    std::size_t max_chunk = std::size_t(1) << 22;
    // At most this many workgroups per dispatch (0: the device's limit).
    std::uint32_t max_groups = 0;
};

// Counts of what the last compute() did, for tests of the splitting.
struct FramesStats {
    std::size_t chunks = 0;
    std::size_t dispatches = 0;
    std::size_t allocation_retries = 0;
};

class FramesKernel {
public:
    FramesKernel(Device& device, FramesLimits limits = {}, Language language = Language::glsl);
    // Frames of `normals` by `method`, computed on the device. Throws
    // Error if the device wrote outside its range or left an element
    // unwritten (poison and guard checks).
    Frames compute(Method method, const Normals& normals);
    // The same into `out` (resized), so that a caller's loop reuses its memory.
    void compute(Method method, const Normals& normals, Frames& out);
    const FramesStats& stats() const { return stats_; }
    Language language() const { return language_; }
    // The workgroup size the dispatches use.
    std::uint32_t local_size() const { return local_size_; }
    // Whether the module declares RoundingModeRTE for 32-bit floats: the GLSL
    // kernel does on a device with shaderRoundingModeRTEFloat32.
    bool declares_rte() const { return rte_; }

private:
    const Kernel& kernel(Method method);
    void compute_chunk(Method method, const glm::vec3* normals, std::size_t count, Basis<float>* out);
    void reserve(std::size_t count);

    Device& device_;
    FramesLimits limits_;
    Language language_;
    bool rte_;
    std::span<const std::uint32_t> spirv_;
    std::uint32_t local_size_;
    FramesStats stats_;
    std::map<Method, std::unique_ptr<Kernel>> kernels_;
    std::unique_ptr<Buffer> in_, frames_; // for capacity_ elements
    std::size_t capacity_ = 0;
    std::vector<std::uint32_t> poison_; // what frames_ is filled with first
};

// The x workgroup size a compute module fixes with OpExecutionMode LocalSize
// (HLSL's [numthreads]); 0 if it has none or is not SPIR-V. A GLSL module with
// local_size_x_id has LocalSize 1 there and takes its real size from a
// specialization constant instead.
std::uint32_t spirv_local_size_x(std::span<const std::uint32_t> spirv);

// (poison_word, the pattern they are filled with: gpu/device.hpp.)
// Words of poison before and after each output range.
inline constexpr std::size_t guard_words = 64;

} // namespace onb::gpu
