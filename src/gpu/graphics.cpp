// graphics.cpp — offscreen graphics pipelines (graphics.hpp) on the device
// that device.cpp opened. Plain render passes (Vulkan 1.0) into RGBA8 images,
// so nothing beyond the device's 1.2 core and two features is needed.
#include "gpu/graphics.hpp"

#include "gpu/vk_pipeline.hpp"

namespace onb::gpu {
namespace {

constexpr vk::Format colour_format = vk::Format::eR8G8B8A8Unorm;
constexpr auto both_stages = vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment;

class VulkanGraphicsPipeline final : public GraphicsPipeline {
public:
    VulkanGraphicsPipeline(const vk::raii::Device& device, std::uint32_t buffer_count, std::uint32_t push_bytes)
        : pipeline(device, vk::PipelineBindPoint::eGraphics, both_stages, buffer_count, push_bytes)
    {
    }
    detail::Pipeline pipeline;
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
        // Not enabled: not asked for, or only desired and absent (a device
        // that lacks what is required is refused at open, naming it).
        if (!h_.graphics_family || !h_.shader_stores)
            throw Error("Vulkan device '" + device.info().name +
                        "' has no graphics queue and fragment stores "
                        "enabled (require Offscreen::needs in DeviceOptions)");
        try {
            queue_.emplace(h_.physical, h_.device, *h_.graphics_family, device.info().name, "graphics", "draws");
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
        try {
            auto p = std::make_unique<VulkanGraphicsPipeline>(h_.device, spec.buffer_count, spec.push_bytes);
            p->pipeline.pipeline = build(spec, *p->pipeline.layout);
            return p;
        } catch (const vk::SystemError& e) {
            detail::fail("cannot create a graphics pipeline on '" + device_.info().name + "'", e);
        }
    }

    std::vector<double> run(std::span<const Draw> draws, bool timed) override
    {
        if (draws.empty()) return {};
        try {
            detail::Submission submission(*queue_, draws, timed);
            auto cmd = submission.begin();
            for (std::uint32_t i = 0; i < draws.size(); ++i) {
                submission.time_before(cmd, i);
                record(cmd, draws[i], submission);
                submission.time_after(cmd, i);
            }
            return submission.finish(cmd);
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
            auto cmd = queue_->begin();
            // The render pass left the image in TRANSFER_SRC_OPTIMAL, its
            // writes made available to transfers (render_pass_dependencies).
            vk::BufferImageCopy region(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
                                       {width_, height_, 1});
            cmd.copyImageToBuffer(*images_[index].image, vk::ImageLayout::eTransferSrcOptimal,
                                  detail::buffer_handle(*staging), region);
            vk::MemoryBarrier to_host(vk::AccessFlagBits::eTransferWrite,
                                      vk::AccessFlagBits::eHostRead | vk::AccessFlagBits::eTransferRead);
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer,
                                vk::PipelineStageFlagBits::eHost | vk::PipelineStageFlagBits::eTransfer, {}, to_host,
                                {}, {});
            queue_->submit(cmd);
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
        c.image = vk::raii::Image(h_.device,
                                  {{},
                                   vk::ImageType::e2D,
                                   colour_format,
                                   {width_, height_, 1},
                                   1,
                                   1,
                                   vk::SampleCountFlagBits::e1,
                                   vk::ImageTiling::eOptimal,
                                   vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferSrc});
        const auto req = c.image.getMemoryRequirements();
        // Device-local where it can be, else any.
        const auto type = detail::memory_type(h_.physical.getMemoryProperties(), req.memoryTypeBits,
                                              {vk::MemoryPropertyFlagBits::eDeviceLocal, {}});
        if (!type) throw Error("Vulkan device '" + device_.info().name + "' has no memory type for colour images");
        c.memory = vk::raii::DeviceMemory(h_.device, {req.size, *type});
        c.image.bindMemory(*c.memory, 0);
        c.view = vk::raii::ImageView(
            h_.device,
            {{}, *c.image, vk::ImageViewType::e2D, colour_format, {}, {vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1}});
        return c;
    }

    vk::raii::Pipeline build(const GraphicsPipelineSpec& spec, vk::PipelineLayout layout)
    {
        vk::raii::ShaderModule vs(h_.device, {{}, spec.vertex.size_bytes(), spec.vertex.data()});
        vk::raii::ShaderModule fs(h_.device, {{}, spec.fragment.size_bytes(), spec.fragment.data()});
        const detail::Specialization specialization(spec.constants);
        const vk::SpecializationInfo* sp = specialization.info();
        const vk::PipelineShaderStageCreateInfo stages[] = {{{}, vk::ShaderStageFlagBits::eVertex, *vs, "main", sp},
                                                            {{}, vk::ShaderStageFlagBits::eFragment, *fs, "main", sp}};
        vk::PipelineVertexInputStateCreateInfo input;
        vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
        vk::Viewport viewport(0, 0, float(width_), float(height_), 0, 1);
        vk::Rect2D scissor({0, 0}, {width_, height_});
        vk::PipelineViewportStateCreateInfo viewports({}, viewport, scissor);
        // The vertex shaders flip y for Vulkan's downward framebuffer y, so
        // counter-clockwise with y up stays counter-clockwise here.
        vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill,
                                                        spec.cull_back ? vk::CullModeFlagBits::eBack
                                                                       : vk::CullModeFlagBits::eNone,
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

    void record(vk::raii::CommandBuffer& cmd, const Draw& d, detail::Submission& submission)
    {
        const auto& p = static_cast<const VulkanGraphicsPipeline&>(*d.pipeline);
        std::vector<vk::ClearValue> clears(images_.size(), vk::ClearColorValue(std::array<float, 4>{0, 0, 0, 0}));
        cmd.beginRenderPass({*render_pass_, *framebuffer_, {{0, 0}, {width_, height_}}, clears},
                            vk::SubpassContents::eInline);
        submission.bind(cmd, p.pipeline, d.buffers, d.push, "draw", "pipeline");
        cmd.draw(d.vertex_count, 1, 0, 0);
        cmd.endRenderPass();
    }

    Device& device_;
    detail::Handles h_;
    std::uint32_t width_, height_;
    std::optional<detail::Queue> queue_;
    vk::raii::RenderPass render_pass_{nullptr};
    std::vector<ColourImage> images_;
    vk::raii::Framebuffer framebuffer_{nullptr};
};

} // namespace

std::unique_ptr<Offscreen> Offscreen::create(Device& device, std::uint32_t width, std::uint32_t height,
                                             std::uint32_t colour_images)
{
    if (width == 0 || height == 0 || colour_images == 0) throw Error("internal: empty offscreen target");
    return std::make_unique<VulkanOffscreen>(device, width, height, colour_images);
}

} // namespace onb::gpu
