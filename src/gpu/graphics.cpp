// graphics.cpp — offscreen graphics pipelines (graphics.hpp) on the device
// that device.cpp opened. Plain render passes (Vulkan 1.0) into RGBA8 images,
// so nothing beyond the device's 1.2 core and two features is needed.
#include "gpu/graphics.hpp"

#include "gpu/vk_internal.hpp"

#include <algorithm>

namespace onb::gpu {
namespace {

constexpr vk::Format colour_format = vk::Format::eR8G8B8A8Unorm;
constexpr auto both_stages = vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment;

class VulkanGraphicsPipeline final : public GraphicsPipeline {
public:
    vk::raii::DescriptorSetLayout set_layout{nullptr};
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};
    std::uint32_t buffer_count = 0;
    std::uint32_t push_bytes = 0;
};

struct ColourImage {
    vk::raii::Image image{nullptr};
    vk::raii::DeviceMemory memory{nullptr};
    vk::raii::ImageView view{nullptr};
};

// The render pass's dependencies: earlier draws' (and read-backs') use of the
// images and storage buffers before this one's, and this one's before the
// copies and host reads that follow.
std::vector<vk::SubpassDependency> render_pass_dependencies()
{
    using S = vk::PipelineStageFlagBits;
    using A = vk::AccessFlagBits;
    const vk::PipelineStageFlags shaders = S::eVertexShader | S::eFragmentShader;
    return {
        {VK_SUBPASS_EXTERNAL, 0, S::eColorAttachmentOutput | S::eTransfer | shaders,
         S::eColorAttachmentOutput | shaders, A::eColorAttachmentWrite | A::eShaderWrite,
         A::eColorAttachmentWrite | A::eShaderRead | A::eShaderWrite},
        {0, VK_SUBPASS_EXTERNAL, S::eColorAttachmentOutput | shaders, S::eTransfer | S::eHost | shaders,
         A::eColorAttachmentWrite | A::eShaderWrite,
         A::eTransferRead | A::eHostRead | A::eShaderRead | A::eShaderWrite},
    };
}

class VulkanOffscreen final : public Offscreen {
public:
    VulkanOffscreen(Device& device, std::uint32_t width, std::uint32_t height, std::uint32_t colour_images)
        : device_(device), h_(detail::handles(device)), width_(width), height_(height)
    {
        if (!h_.graphics_family)
            throw Error("Vulkan device '" + device.info().name + "' has no graphics queue");
        const auto f = h_.physical.getFeatures();
        if (!f.fragmentStoresAndAtomics || !f.vertexPipelineStoresAndAtomics)
            throw Error("Vulkan device '" + device.info().name +
                        "' lacks fragmentStoresAndAtomics or vertexPipelineStoresAndAtomics");
        valid_bits_ = h_.physical.getQueueFamilyProperties()[*h_.graphics_family].timestampValidBits;
        period_ns_ = h_.physical.getProperties().limits.timestampPeriod;
        try {
            queue_ = vk::raii::Queue(h_.device, *h_.graphics_family, 0);
            pool_ = vk::raii::CommandPool(h_.device, {vk::CommandPoolCreateFlagBits::eResetCommandBuffer,
                                                      *h_.graphics_family});
            make_render_pass(colour_images);
            std::vector<vk::ImageView> views;
            for (std::uint32_t i = 0; i < colour_images; ++i) {
                images_.push_back(make_image());
                views.push_back(*images_.back().view);
            }
            framebuffer_ = vk::raii::Framebuffer(h_.device, {{}, *render_pass_, views, width_, height_, 1});
        } catch (const vk::SystemError& e) {
            detail::fail("cannot create " + std::to_string(width_) + "x" + std::to_string(height_) +
                             " offscreen images on '" + device.info().name + "'",
                         e);
        }
    }

    std::uint32_t width() const override { return width_; }
    std::uint32_t height() const override { return height_; }

    std::unique_ptr<GraphicsPipeline> make_pipeline(const GraphicsPipelineSpec& spec) override
    {
        auto p = std::make_unique<VulkanGraphicsPipeline>();
        p->buffer_count = spec.buffer_count;
        p->push_bytes = spec.push_bytes;
        try {
            std::vector<vk::DescriptorSetLayoutBinding> bindings;
            for (std::uint32_t b = 0; b < spec.buffer_count; ++b)
                bindings.emplace_back(b, vk::DescriptorType::eStorageBuffer, 1, both_stages);
            p->set_layout = vk::raii::DescriptorSetLayout(h_.device, {{}, bindings});
            vk::PushConstantRange range(both_stages, 0, spec.push_bytes);
            vk::PipelineLayoutCreateInfo layout_info({}, *p->set_layout);
            if (spec.push_bytes) layout_info.setPushConstantRanges(range);
            p->layout = vk::raii::PipelineLayout(h_.device, layout_info);
            p->pipeline = build(spec, *p->layout);
        } catch (const vk::SystemError& e) {
            detail::fail("cannot create a graphics pipeline on '" + device_.info().name + "'", e);
        }
        return p;
    }

    std::vector<double> run(std::span<const Draw> draws, bool timed) override
    {
        if (draws.empty()) return {};
        if (timed && valid_bits_ == 0)
            throw Error("Vulkan device '" + device_.info().name + "' has no timestamps on its graphics queue");
        const auto count = std::uint32_t(draws.size());
        try {
            std::uint32_t total_buffers = 0;
            for (const auto& d : draws) total_buffers += std::uint32_t(d.buffers.size());
            vk::DescriptorPoolSize pool_size(vk::DescriptorType::eStorageBuffer, std::max(1u, total_buffers));
            vk::raii::DescriptorPool descriptors(
                h_.device, {vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, count, pool_size});
            vk::raii::QueryPool queries{nullptr};
            if (timed) queries = vk::raii::QueryPool(h_.device, {{}, vk::QueryType::eTimestamp, 2 * count});
            std::vector<vk::raii::DescriptorSet> sets;
            auto cmd = begin();
            if (timed) cmd.resetQueryPool(*queries, 0, 2 * count);
            for (std::uint32_t i = 0; i < count; ++i) {
                if (timed) cmd.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queries, 2 * i);
                record(cmd, draws[i], *descriptors, sets);
                if (timed) cmd.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *queries, 2 * i + 1);
            }
            submit(cmd);
            return timed ? read_times(queries, count) : std::vector<double>{};
        } catch (const vk::SystemError& e) {
            detail::fail("draw failed on '" + device_.info().name + "'", e);
        }
    }

    std::vector<std::uint8_t> read_colour(std::uint32_t index) override
    {
        if (index >= images_.size()) throw Error("internal: no colour image " + std::to_string(index));
        const std::size_t bytes = std::size_t(width_) * height_ * 4;
        auto staging = device_.make_buffer(bytes);
        try {
            auto cmd = begin();
            // The render pass left the image in TRANSFER_SRC_OPTIMAL, its
            // writes made available to transfers (render_pass_dependencies).
            vk::BufferImageCopy region(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
                                       {width_, height_, 1});
            cmd.copyImageToBuffer(*images_[index].image, vk::ImageLayout::eTransferSrcOptimal,
                                  detail::buffer_handle(*staging), region);
            vk::MemoryBarrier to_host(vk::AccessFlagBits::eTransferWrite,
                                      vk::AccessFlagBits::eHostRead | vk::AccessFlagBits::eTransferRead);
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer,
                                vk::PipelineStageFlagBits::eHost | vk::PipelineStageFlagBits::eTransfer, {},
                                to_host, {}, {});
            submit(cmd);
        } catch (const vk::SystemError& e) {
            detail::fail("cannot read back an offscreen image on '" + device_.info().name + "'", e);
        }
        std::vector<std::uint8_t> rgba(bytes);
        staging->read(rgba.data(), bytes);
        return rgba;
    }

private:
    void make_render_pass(std::uint32_t colour_images)
    {
        std::vector<vk::AttachmentDescription> attachments(
            colour_images,
            vk::AttachmentDescription({}, colour_format, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear,
                                      vk::AttachmentStoreOp::eStore, vk::AttachmentLoadOp::eDontCare,
                                      vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                      vk::ImageLayout::eTransferSrcOptimal));
        std::vector<vk::AttachmentReference> refs;
        for (std::uint32_t i = 0; i < colour_images; ++i)
            refs.emplace_back(i, vk::ImageLayout::eColorAttachmentOptimal);
        vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, refs);
        const auto deps = render_pass_dependencies();
        render_pass_ = vk::raii::RenderPass(h_.device, vk::RenderPassCreateInfo({}, attachments, subpass, deps));
    }

    ColourImage make_image()
    {
        ColourImage c;
        c.image = vk::raii::Image(
            h_.device, {{}, vk::ImageType::e2D, colour_format, {width_, height_, 1}, 1, 1, vk::SampleCountFlagBits::e1,
                        vk::ImageTiling::eOptimal,
                        vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc});
        const auto req = c.image.getMemoryRequirements();
        c.memory = vk::raii::DeviceMemory(h_.device, {req.size, memory_type(req.memoryTypeBits)});
        c.image.bindMemory(*c.memory, 0);
        c.view = vk::raii::ImageView(h_.device, {{}, *c.image, vk::ImageViewType::e2D, colour_format, {},
                                                 {vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1}});
        return c;
    }

    std::uint32_t memory_type(std::uint32_t allowed) const
    {
        const auto props = h_.physical.getMemoryProperties();
        for (int pass = 0; pass < 2; ++pass)
            for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i)
                if ((allowed & (1u << i)) &&
                    (pass == 1 || (props.memoryTypes[i].propertyFlags & vk::MemoryPropertyFlagBits::eDeviceLocal)))
                    return i;
        throw Error("Vulkan device '" + device_.info().name + "' has no memory type for colour images");
    }

    vk::raii::Pipeline build(const GraphicsPipelineSpec& spec, vk::PipelineLayout layout)
    {
        vk::raii::ShaderModule vs(h_.device, {{}, spec.vertex.size_bytes(), spec.vertex.data()});
        vk::raii::ShaderModule fs(h_.device, {{}, spec.fragment.size_bytes(), spec.fragment.data()});
        std::vector<vk::SpecializationMapEntry> entries;
        std::vector<std::uint32_t> values;
        for (std::size_t i = 0; i < spec.constants.size(); ++i) {
            entries.emplace_back(spec.constants[i].id, std::uint32_t(4 * i), 4);
            values.push_back(spec.constants[i].value);
        }
        vk::SpecializationInfo si(entries, vk::ArrayProxyNoTemporaries<const std::uint32_t>(values));
        const vk::SpecializationInfo* sp = spec.constants.empty() ? nullptr : &si;
        const vk::PipelineShaderStageCreateInfo stages[] = {
            {{}, vk::ShaderStageFlagBits::eVertex, *vs, "main", sp},
            {{}, vk::ShaderStageFlagBits::eFragment, *fs, "main", sp}};
        vk::PipelineVertexInputStateCreateInfo input;
        vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
        vk::Viewport viewport(0, 0, float(width_), float(height_), 0, 1);
        vk::Rect2D scissor({0, 0}, {width_, height_});
        vk::PipelineViewportStateCreateInfo viewports({}, viewport, scissor);
        // The vertex shaders flip y for Vulkan's downward framebuffer y, so
        // counter-clockwise with y up stays counter-clockwise here.
        vk::PipelineRasterizationStateCreateInfo raster(
            {}, false, false, vk::PolygonMode::eFill,
            spec.cull_back ? vk::CullModeFlagBits::eBack : vk::CullModeFlagBits::eNone,
            vk::FrontFace::eCounterClockwise, false, 0, 0, 0, 1.0f);
        vk::PipelineMultisampleStateCreateInfo multisample;
        using C = vk::ColorComponentFlagBits;
        std::vector<vk::PipelineColorBlendAttachmentState> blend(images_.size());
        for (auto& b : blend) b.colorWriteMask = C::eR | C::eG | C::eB | C::eA;
        vk::PipelineColorBlendStateCreateInfo blending({}, false, vk::LogicOp::eCopy, blend);
        vk::GraphicsPipelineCreateInfo info({}, stages, &input, &assembly, nullptr, &viewports, &raster, &multisample,
                                            nullptr, &blending, nullptr, layout, *render_pass_, 0);
        return vk::raii::Pipeline(h_.device, nullptr, info);
    }

    void record(vk::raii::CommandBuffer& cmd, const Draw& d, vk::DescriptorPool pool,
                std::vector<vk::raii::DescriptorSet>& sets)
    {
        const auto& p = static_cast<const VulkanGraphicsPipeline&>(*d.pipeline);
        if (d.buffers.size() != p.buffer_count)
            throw Error("internal: draw gives " + std::to_string(d.buffers.size()) +
                        " buffers to a pipeline that takes " + std::to_string(p.buffer_count));
        std::vector<vk::ClearValue> clears(images_.size(), vk::ClearColorValue(std::array<float, 4>{0, 0, 0, 0}));
        cmd.beginRenderPass({*render_pass_, *framebuffer_, {{0, 0}, {width_, height_}}, clears},
                            vk::SubpassContents::eInline);
        cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *p.pipeline);
        if (p.buffer_count) {
            auto made = vk::raii::DescriptorSets(h_.device, {pool, *p.set_layout});
            std::vector<vk::DescriptorBufferInfo> infos;
            for (auto* b : d.buffers) infos.emplace_back(detail::buffer_handle(*b), 0, VK_WHOLE_SIZE);
            std::vector<vk::WriteDescriptorSet> writes;
            for (std::uint32_t b = 0; b < infos.size(); ++b)
                writes.emplace_back(*made[0], b, 0, 1, vk::DescriptorType::eStorageBuffer, nullptr, &infos[b]);
            h_.device.updateDescriptorSets(writes, {});
            cmd.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *p.layout, 0, *made[0], {});
            sets.push_back(std::move(made[0]));
        }
        if (p.push_bytes) cmd.pushConstants<std::uint32_t>(*p.layout, both_stages, 0, d.push);
        cmd.draw(d.vertex_count, 1, 0, 0);
        cmd.endRenderPass();
    }

    std::vector<double> read_times(vk::raii::QueryPool& queries, std::uint32_t count)
    {
        auto [result, ticks] = queries.getResults<std::uint64_t>(
            0, 2 * count, 2 * count * sizeof(std::uint64_t), sizeof(std::uint64_t),
            vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
        if (result != vk::Result::eSuccess) throw Error("timestamp queries did not complete");
        const std::uint64_t mask = valid_bits_ >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << valid_bits_) - 1;
        std::vector<double> times;
        for (std::uint32_t i = 0; i < count; ++i)
            times.push_back(double((ticks[2 * i + 1] - ticks[2 * i]) & mask) * period_ns_);
        return times;
    }

    vk::raii::CommandBuffer begin()
    {
        auto cmds = vk::raii::CommandBuffers(h_.device, {*pool_, vk::CommandBufferLevel::ePrimary, 1});
        auto cmd = std::move(cmds[0]);
        cmd.begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
        return cmd;
    }

    void submit(vk::raii::CommandBuffer& cmd)
    {
        cmd.end();
        vk::raii::Fence fence(h_.device, vk::FenceCreateInfo{});
        vk::CommandBuffer handle = *cmd;
        queue_.submit(vk::SubmitInfo({}, {}, handle), *fence);
        if (h_.device.waitForFences(*fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
            throw Error("Vulkan device '" + device_.info().name + "' did not finish its draws");
    }

    Device& device_;
    detail::Handles h_;
    std::uint32_t width_, height_;
    std::uint32_t valid_bits_ = 0;
    double period_ns_ = 1;
    vk::raii::Queue queue_{nullptr};
    vk::raii::CommandPool pool_{nullptr};
    vk::raii::RenderPass render_pass_{nullptr};
    std::vector<ColourImage> images_;
    vk::raii::Framebuffer framebuffer_{nullptr};
};

} // namespace

std::unique_ptr<Offscreen> Offscreen::create(Device& device, std::uint32_t width, std::uint32_t height,
                                             std::uint32_t colour_images)
{
    if (width == 0 || height == 0 || colour_images == 0)
        throw Error("internal: empty offscreen target");
    return std::make_unique<VulkanOffscreen>(device, width, height, colour_images);
}

} // namespace onb::gpu
