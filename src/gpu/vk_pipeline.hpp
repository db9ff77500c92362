// vk_pipeline.hpp — the Vulkan plumbing that compute (device.cpp) and draws
// (graphics.cpp) share, written once: a pipeline's set and pipeline layouts
// over storage buffers and push constants, its specialization constants, a
// queue with its begin and submit, one submission's descriptor sets and
// timestamps, and the memory-type choice. Include it only from src/gpu/*.cpp.
#pragma once

#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gpu/vk_internal.hpp"

namespace onb::gpu::detail {

// A pipeline over `buffer_count` storage buffers (set 0, bindings 0..n-1)
// and `push_bytes` of push constants, all seen by `stages`. The constructor
// makes the two layouts; the caller builds `pipeline` on `layout`.
struct Pipeline {
    Pipeline(const vk::raii::Device& device, vk::PipelineBindPoint bind_point, vk::ShaderStageFlags stages,
             std::uint32_t buffer_count, std::uint32_t push_bytes);

    vk::PipelineBindPoint bind_point;
    vk::ShaderStageFlags stages;
    std::uint32_t buffer_count;
    std::uint32_t push_bytes;
    vk::raii::DescriptorSetLayout set_layout{nullptr};
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};
};

// Specialization constants as a shader stage takes them: 4 bytes each.
class Specialization {
public:
    explicit Specialization(std::span<const SpecConstant> constants);
    Specialization(const Specialization&) = delete;
    Specialization& operator=(const Specialization&) = delete;
    // Null when there are none.
    const vk::SpecializationInfo* info() const { return entries_.empty() ? nullptr : &info_; }

private:
    std::vector<vk::SpecializationMapEntry> entries_;
    std::vector<std::uint32_t> values_;
    vk::SpecializationInfo info_;
};

// Queue 0 of a family with its command pool: one-time command buffers,
// submitted one at a time and waited for.
class Queue {
public:
    // `what` names the queue and `work` what it runs, in errors
    // ("compute" and "work", "graphics" and "draws").
    Queue(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device, std::uint32_t family,
          std::string device_name, std::string what, std::string work);
    vk::raii::CommandBuffer begin();
    void submit(vk::raii::CommandBuffer& cmd);
    const vk::raii::Device& device() const { return device_; }
    // Throws Error when the family has no timestamps.
    void require_timestamps() const;
    std::uint32_t timestamp_valid_bits() const { return valid_bits_; }
    double timestamp_period_ns() const { return period_ns_; }

private:
    const vk::raii::Device& device_;
    std::string device_name_, what_, work_;
    std::uint32_t valid_bits_;
    double period_ns_;
    vk::raii::Queue queue_{nullptr};
    vk::raii::CommandPool pool_{nullptr};
};

// One submission of steps (Dispatch or Draw) on a queue: its command
// buffer, descriptor sets and timestamp queries (on the queue's device). The
// sets live as long as it.
class Submission {
public:
    // Throws Error when `timed` and the queue has no timestamps.
    template <class Step>
    Submission(Queue& queue, std::span<const Step> steps, bool timed)
        : Submission(queue, std::uint32_t(steps.size()), total_buffers(steps), timed)
    {
    }
    // A command buffer begun, its queries reset (when timed).
    vk::raii::CommandBuffer begin();
    // Binds `p` with a descriptor set of `buffers` and pushes `push`. Throws
    // when `buffers` is not the pipeline's count; `step` and `takes` name
    // the two in that error ("dispatch", "kernel").
    void bind(vk::raii::CommandBuffer& cmd, const Pipeline& p, const std::vector<Buffer*>& buffers,
              const std::vector<std::uint32_t>& push, const char* step, const char* takes);
    // Timestamps before and after step `i` (when timed).
    void time_before(vk::raii::CommandBuffer& cmd, std::uint32_t i);
    void time_after(vk::raii::CommandBuffer& cmd, std::uint32_t i);
    // Submits `cmd`, waits, and returns each step's GPU time in ns (empty
    // when not timed).
    std::vector<double> finish(vk::raii::CommandBuffer& cmd);

private:
    Submission(Queue& queue, std::uint32_t count, std::uint32_t total_buffers, bool timed);
    template <class Step>
    static std::uint32_t total_buffers(std::span<const Step> steps)
    {
        std::uint32_t n = 0;
        for (const auto& s : steps) n += std::uint32_t(s.buffers.size());
        return n;
    }

    Queue& queue_;
    std::uint32_t count_;
    vk::raii::DescriptorPool pool_{nullptr};
    vk::raii::QueryPool queries_{nullptr};
    std::vector<vk::raii::DescriptorSet> sets_;
};

// The first of `allowed` memory types (a memoryTypeBits) that has every flag
// of a preference, trying the preferences in order; nullopt when none has.
std::optional<std::uint32_t> memory_type(const vk::PhysicalDeviceMemoryProperties& memory, std::uint32_t allowed,
                                         std::initializer_list<vk::MemoryPropertyFlags> preferences);

} // namespace onb::gpu::detail
