// tangent_runner.hpp — packed tangent frames on a Vulkan device: the
// onb_pack, onb_unpack and onb_unpack_all kernels, in buffers and dispatches
// that fit the device, with guard words around each output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <tuple>
#include <vector>

#include "gpu/device.hpp"
#include "onb/method.hpp"
#include "onb/tangent.hpp"

namespace onb::gpu {

// What onb_unpack_all found over its words.
struct UnpackAllResult {
    std::uint64_t words = 0;
    float largest_deviation = 0; // from orthonormal, in float (see onb_unpack_all.comp)
    std::uint64_t nonfinite = 0;
    std::uint64_t bad_handedness = 0; // w not exactly +-1
};

class TangentRunner {
public:
    // layout_bits: 32 or 64. max_chunk: elements per buffer at most.
    TangentRunner(Device& device, std::uint32_t local_size = 64, std::size_t max_chunk = std::size_t(1) << 22);

    // The words of onb_pack_tangent_frame (32) or onb_pack_tangent_frame64.
    std::vector<std::uint64_t> pack(Method reference, int layout_bits, std::span<const TangentFrame> frames);
    std::vector<TangentFrame> unpack(Method reference, int layout_bits, std::span<const std::uint64_t> words);
    // Decodes the 32-bit words base + k * stride, k < count (mod 2^32).
    UnpackAllResult unpack_all(Method reference, std::uint32_t base, std::uint32_t stride, std::uint64_t count);

private:
    enum class Kind { pack, unpack, unpack_all };
    const Kernel& kernel(Kind kind, Method reference, int layout_bits);
    // Runs `kind` over `count` elements from `in` into a guarded output of
    // `out_words` words per element, returned without its guards.
    std::vector<std::uint32_t> run(Kind kind, Method reference, int layout_bits, const void* in, std::size_t in_bytes,
                                   std::size_t count, std::size_t out_words, bool check_unwritten);

    Device& device_;
    std::uint32_t local_size_;
    std::size_t max_chunk_;
    std::map<std::tuple<Kind, Method, int>, std::unique_ptr<Kernel>> kernels_;
};

} // namespace onb::gpu
