// compare.hpp — device frames against the CPU reference, the rule every
// study uses: bit for bit where the driver allows it, else within the
// Vulkan precision bound of tolerance.hpp.
#pragma once

#include <cstdint>

#include "onb/metrics.hpp"
#include "gpu/frames_kernel.hpp"

namespace onb::study {

// Device against reference, one method on one set.
struct Agreement {
    std::uint64_t components = 0;
    std::uint64_t differing = 0;        // components not bit-identical
    std::uint64_t max_ulp = 0;          // largest ULP distance (UINT64_MAX: NaN against a number)
    std::uint64_t beyond_tolerance = 0; // components outside the allowed bound
    std::uint64_t first_beyond = 0;     // index of the first frame beyond it
};

// How close the device must be: on the exact CPU drivers (lavapipe and
// SwiftShader: IEEE division, no contraction, inversesqrt as 1 / sqrt) every
// method's frames are the reference's bits, Hughes-Moller and Stark too;
// elsewhere the bound of tolerance.hpp.
enum class ToleranceMode { bit_exact, vulkan_rules };

// Whether frames must match the reference bit for bit under `mode`.
constexpr bool bit_exact_required(ToleranceMode mode)
{
    return mode == ToleranceMode::bit_exact;
}

// Device frames against the reference's. Where bit_exact_required(), a
// component agrees only with the same bits (a -0 for +0 is beyond); else
// within vulkan_tolerance(). NaN agrees with NaN whatever its sign and
// payload, in both modes.
Agreement compare(Method m, const Normals& normals, const gpu::Frames& device, ToleranceMode mode);

// Normals in memory at once where a study streams a long set (onb check's
// uniform set, bad-inputs' unit inputs): with their device and reference
// frames, 60 B each, about 120 MB whatever the count, so memory is bounded
// and time linear in the count.
inline constexpr std::size_t stream_chunk = std::size_t(1) << 21;

// The last word of a row of onb check, of its WGSL twin and of web/check.js:
// "exact" (every component has the reference's bits), "within bound" (some
// differ, all within the rule: only off the exact drivers, or NaN payloads),
// "beyond bound" (the row fails). Not a verdict on the frames' quality: a
// reference's bad frame reproduced bit for bit is "exact".
inline const char* agreement_word(bool pass, std::uint64_t differing)
{
    return !pass ? "beyond bound" : differing ? "within bound" : "exact";
}

// Adds `part`, the agreement of a chunk whose first frame is frame `first`
// of the whole, to `total`: counts add, the largest ULP is kept, and the
// first frame beyond the bound stays the whole's first.
void accumulate(Agreement& total, const Agreement& part, std::uint64_t first);

// The reference frames, on the CPU, in float.
gpu::Frames reference_frames(Method m, const Normals& normals);

ErrorStats error_stats(const Normals& normals, const gpu::Frames& frames);

ToleranceMode tolerance_mode(const gpu::DeviceInfo& info);

} // namespace onb::study
