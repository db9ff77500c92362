// bench_fragment.hpp — `onb bench`'s scene pass through a graphics pipeline:
// a full-screen fragment pass that builds one frame per pixel from a
// procedural normal (shaders/kernels/onb_render_bench.frag), per method,
// against the same pass without the frame. Internal to src/study/.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "gpu/device.hpp"

namespace onb::study {

// `rounds` timed rounds after one warm-up, all passes interleaved in each
// round (one submission per round, the starting pass rotated each round).
// Per pass: GPU ms (median, min, max over rounds, from timestamps); per
// method also the net ns per pixel over the pass without the frame (paired
// in each round) and the ratio of medians. Throws gpu::Error on devices
// without graphics or timestamps.
nlohmann::json fragment_section(gpu::Device& device, int rounds, std::uint32_t width = 1920,
                                std::uint32_t height = 1080);

} // namespace onb::study
