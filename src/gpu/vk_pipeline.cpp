// vk_pipeline.cpp — the plumbing compute and draws share (vk_pipeline.hpp).
#include "gpu/vk_pipeline.hpp"

#include <algorithm>

namespace onb::gpu::detail {

Pipeline::Pipeline(const vk::raii::Device& device, vk::PipelineBindPoint bind_point, vk::ShaderStageFlags stages,
                   std::uint32_t buffer_count, std::uint32_t push_bytes)
    : bind_point(bind_point), stages(stages), buffer_count(buffer_count), push_bytes(push_bytes)
{
    std::vector<vk::DescriptorSetLayoutBinding> bindings;
    for (std::uint32_t b = 0; b < buffer_count; ++b)
        bindings.emplace_back(b, vk::DescriptorType::eStorageBuffer, 1, stages);
    set_layout = vk::raii::DescriptorSetLayout(device, {{}, bindings});
    vk::PushConstantRange range(stages, 0, push_bytes);
    vk::PipelineLayoutCreateInfo layout_info({}, *set_layout);
    if (push_bytes) layout_info.setPushConstantRanges(range);
    layout = vk::raii::PipelineLayout(device, layout_info);
}

Specialization::Specialization(std::span<const SpecConstant> constants)
{
    for (std::size_t i = 0; i < constants.size(); ++i) {
        entries_.emplace_back(constants[i].id, std::uint32_t(4 * i), 4);
        values_.push_back(constants[i].value);
    }
    info_ = vk::SpecializationInfo(entries_, vk::ArrayProxyNoTemporaries<const std::uint32_t>(values_));
}

Queue::Queue(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, std::uint32_t family,
             std::string device_name, std::string what, std::string work)
    : device_(device), device_name_(std::move(device_name)), what_(std::move(what)), work_(std::move(work)),
      valid_bits_(physical.getQueueFamilyProperties()[family].timestampValidBits),
      period_ns_(physical.getProperties().limits.timestampPeriod)
{
    queue_ = device.getQueue(family, 0);
    pool_ = vk::raii::CommandPool(device, {vk::CommandPoolCreateFlagBits::eResetCommandBuffer, family});
}

vk::raii::CommandBuffer Queue::begin()
{
    auto cmds = vk::raii::CommandBuffers(device_, {*pool_, vk::CommandBufferLevel::ePrimary, 1});
    auto cmd = std::move(cmds[0]);
    cmd.begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    return cmd;
}

void Queue::submit(vk::raii::CommandBuffer& cmd)
{
    cmd.end();
    vk::raii::Fence fence(device_, vk::FenceCreateInfo{});
    vk::CommandBuffer handle = *cmd;
    queue_.submit(vk::SubmitInfo({}, {}, handle), *fence);
    if (device_.waitForFences(*fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
        throw Error("Vulkan device '" + device_name_ + "' did not finish its " + work_);
}

void Queue::require_timestamps() const
{
    if (valid_bits_ == 0)
        throw Error("Vulkan device '" + device_name_ + "' has no timestamps on its " + what_ + " queue");
}

Submission::Submission(Queue& queue, std::uint32_t count, std::uint32_t total_buffers, bool timed)
    : queue_(queue), count_(count)
{
    if (timed) queue.require_timestamps();
    const auto& device = queue.device();
    vk::DescriptorPoolSize size(vk::DescriptorType::eStorageBuffer, std::max(1u, total_buffers));
    pool_ = vk::raii::DescriptorPool(device, {vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, count, size});
    if (timed) queries_ = vk::raii::QueryPool(device, {{}, vk::QueryType::eTimestamp, 2 * count});
}

vk::raii::CommandBuffer Submission::begin()
{
    auto cmd = queue_.begin();
    if (*queries_) cmd.resetQueryPool(*queries_, 0, 2 * count_);
    return cmd;
}

void Submission::bind(vk::raii::CommandBuffer& cmd, const Pipeline& p, const std::vector<Buffer*>& buffers,
                      const std::vector<std::uint32_t>& push, const char* step, const char* takes)
{
    if (buffers.size() != p.buffer_count)
        throw Error(std::string("internal: ") + step + " gives " + std::to_string(buffers.size()) + " buffers to a " +
                    takes + " that takes " + std::to_string(p.buffer_count));
    cmd.bindPipeline(p.bind_point, *p.pipeline);
    if (p.buffer_count) {
        auto made = vk::raii::DescriptorSets(queue_.device(), {*pool_, *p.set_layout});
        std::vector<vk::DescriptorBufferInfo> infos;
        for (auto* b : buffers) infos.emplace_back(buffer_handle(*b), 0, VK_WHOLE_SIZE);
        std::vector<vk::WriteDescriptorSet> writes;
        for (std::uint32_t b = 0; b < infos.size(); ++b)
            writes.emplace_back(*made[0], b, 0, 1, vk::DescriptorType::eStorageBuffer, nullptr, &infos[b]);
        queue_.device().updateDescriptorSets(writes, {});
        cmd.bindDescriptorSets(p.bind_point, *p.layout, 0, *made[0], {});
        sets_.push_back(std::move(made[0]));
    }
    if (p.push_bytes) cmd.pushConstants<std::uint32_t>(*p.layout, p.stages, 0, push);
}

void Submission::time_before(vk::raii::CommandBuffer& cmd, std::uint32_t i)
{
    if (*queries_) cmd.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queries_, 2 * i);
}

void Submission::time_after(vk::raii::CommandBuffer& cmd, std::uint32_t i)
{
    if (*queries_) cmd.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *queries_, 2 * i + 1);
}

std::vector<double> Submission::finish(vk::raii::CommandBuffer& cmd)
{
    queue_.submit(cmd);
    if (!*queries_) return {};
    auto [result, ticks] =
        queries_.getResults<std::uint64_t>(0, 2 * count_, 2 * count_ * sizeof(std::uint64_t), sizeof(std::uint64_t),
                                           vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    if (result != vk::Result::eSuccess) throw Error("timestamp queries did not complete");
    const std::uint32_t bits = queue_.timestamp_valid_bits();
    const std::uint64_t mask = bits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << bits) - 1;
    std::vector<double> times;
    for (std::uint32_t i = 0; i < count_; ++i)
        times.push_back(double((ticks[2 * i + 1] - ticks[2 * i]) & mask) * queue_.timestamp_period_ns());
    return times;
}

std::optional<std::uint32_t> memory_type(const vk::PhysicalDeviceMemoryProperties& memory, std::uint32_t allowed,
                                         std::initializer_list<vk::MemoryPropertyFlags> preferences)
{
    for (const auto want : preferences)
        for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i)
            if ((allowed & (1u << i)) && (memory.memoryTypes[i].propertyFlags & want) == want) return i;
    return std::nullopt;
}

} // namespace onb::gpu::detail
