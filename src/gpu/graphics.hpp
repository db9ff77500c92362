// graphics.hpp — the graphics half of the device layer: offscreen rendering
// with vertex and fragment shaders into RGBA8 colour images, read back to the
// host. No window, no swapchain; a render pass per draw on the device's
// graphics queue. Vulkan types stay in graphics.cpp, as in device.hpp.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "gpu/device.hpp"

namespace onb::gpu {

// A graphics pipeline for one Offscreen target.
class GraphicsPipeline {
public:
    virtual ~GraphicsPipeline() = default;
};

struct GraphicsPipelineSpec {
    std::span<const std::uint32_t> vertex;   // SPIR-V
    std::span<const std::uint32_t> fragment; // SPIR-V; writes one output per colour image
    std::uint32_t buffer_count = 0;          // storage buffers, set 0, bindings 0..n-1, both stages
    std::uint32_t push_bytes = 0;            // push constants, both stages
    std::span<const SpecConstant> constants; // given to both stages
    // Cull triangles that are clockwise on screen with y up (counter-
    // clockwise ones face the camera); false draws both sides.
    bool cull_back = true;
};

struct Draw {
    const GraphicsPipeline* pipeline = nullptr;
    std::vector<Buffer*> buffers;
    std::vector<std::uint32_t> push; // push-constant words
    std::uint32_t vertex_count = 0;  // non-indexed, no vertex buffer
};

// Colour images of one size, cleared to (0, 0, 0, 0) before each draw, so
// alpha 0 marks pixels no fragment reached.
class Offscreen {
public:
    // What to ask of Device::open() (DeviceOptions::required or desired) for
    // a device that draws.
    static constexpr DeviceFeatures needs{true, true};
    // Throws Error when the device has no graphics queue, lacks the features
    // (fragmentStoresAndAtomics, vertexPipelineStoresAndAtomics), was opened
    // without asking for them (`needs`), or lacks memory.
    static std::unique_ptr<Offscreen> create(Device& device, std::uint32_t width, std::uint32_t height,
                                             std::uint32_t colour_images);
    virtual ~Offscreen() = default;

    virtual std::uint32_t width() const = 0;
    virtual std::uint32_t height() const = 0;
    virtual std::unique_ptr<GraphicsPipeline> make_pipeline(const GraphicsPipelineSpec& spec) = 0;
    // Records each draw in its own render pass, in order, submits and waits.
    // Storage buffers the shaders wrote are then visible to the host and to
    // later draws. With `timed`, returns each render pass's GPU time in ns
    // (timestamps scaled by timestampPeriod, masked by timestampValidBits).
    virtual std::vector<double> run(std::span<const Draw> draws, bool timed = false) = 0;
    // Colour image `index` as it was after the last draw: RGBA8, rows top
    // first, width * height * 4 bytes.
    virtual std::vector<std::uint8_t> read_colour(std::uint32_t index) = 0;
};

} // namespace onb::gpu
