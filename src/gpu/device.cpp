// device.cpp — device, buffers and compute kernels (Vulkan-Hpp). The
// instance is vk_instance.cpp's, the pipeline plumbing vk_pipeline.cpp's;
// graphics.cpp shares the handles through vk_internal.hpp.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <optional>

#include "gpu/vk_instance.hpp"
#include "gpu/vk_pipeline.hpp"

namespace onb::gpu {

void detail::fail(const std::string& what, const vk::SystemError& e)
{
    Error err(what + ": " + e.what());
    err.out_of_memory =
        e.code() == vk::Result::eErrorOutOfDeviceMemory || e.code() == vk::Result::eErrorOutOfHostMemory;
    throw err;
}

namespace {

std::string version_string(std::uint32_t v)
{
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

using detail::fail;
using detail::Instance;

const char* type_name(vk::PhysicalDeviceType t)
{
    switch (t) {
    case vk::PhysicalDeviceType::eCpu: return "cpu";
    case vk::PhysicalDeviceType::eDiscreteGpu: return "discrete-gpu";
    case vk::PhysicalDeviceType::eIntegratedGpu: return "integrated-gpu";
    case vk::PhysicalDeviceType::eVirtualGpu: return "virtual-gpu";
    default: return "other";
    }
}

std::optional<std::uint32_t> compute_queue_family(const vk::raii::PhysicalDevice& pd)
{
    const auto families = pd.getQueueFamilyProperties();
    // Prefer a compute-only family (async compute on real GPUs), else any with compute.
    for (std::uint32_t i = 0; i < families.size(); ++i)
        if ((families[i].queueFlags & vk::QueueFlagBits::eCompute) &&
            !(families[i].queueFlags & vk::QueueFlagBits::eGraphics))
            return i;
    for (std::uint32_t i = 0; i < families.size(); ++i)
        if (families[i].queueFlags & vk::QueueFlagBits::eCompute) return i;
    return std::nullopt;
}

// The first family with graphics, when a caller asks for one.
std::optional<std::uint32_t> graphics_queue_family(const vk::raii::PhysicalDevice& pd)
{
    const auto families = pd.getQueueFamilyProperties();
    for (std::uint32_t i = 0; i < families.size(); ++i)
        if (families[i].queueFlags & vk::QueueFlagBits::eGraphics) return i;
    return std::nullopt;
}

DeviceInfo describe(const vk::raii::PhysicalDevice& pd, std::uint32_t index)
{
    const auto chain = pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceVulkan11Properties,
                                         vk::PhysicalDeviceDriverProperties>();
    const auto& p = chain.get<vk::PhysicalDeviceProperties2>().properties;
    const auto& p11 = chain.get<vk::PhysicalDeviceVulkan11Properties>();
    const auto& drv = chain.get<vk::PhysicalDeviceDriverProperties>();
    const auto f = pd.getFeatures();
    DeviceInfo d;
    d.index = index;
    d.name = p.deviceName.data();
    // SwiftShader's driverInfo is empty: no trailing space then.
    const std::string info = drv.driverInfo.data();
    d.driver = std::string(drv.driverName.data()) + (info.empty() ? "" : " " + info);
    d.type = type_name(p.deviceType);
    d.api_version = version_string(p.apiVersion);
    d.subgroup_size = p11.subgroupSize;
    d.float64 = f.shaderFloat64;
    d.int64 = f.shaderInt64;
    d.timestamp_period_ns = p.limits.timestampPeriod;
    if (auto q = compute_queue_family(pd))
        d.timestamp_valid_bits = pd.getQueueFamilyProperties()[*q].timestampValidBits;
    d.max_group_count_x = p.limits.maxComputeWorkGroupCount[0];
    d.max_local_size_x = std::min(p.limits.maxComputeWorkGroupSize[0], p.limits.maxComputeWorkGroupInvocations);
    d.max_storage_buffer_range = p.limits.maxStorageBufferRange;
    d.buffer_device_address = pd.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan12Features>()
                                  .get<vk::PhysicalDeviceVulkan12Features>()
                                  .bufferDeviceAddress;
    if (p.apiVersion >= VK_API_VERSION_1_2)
        d.rounding_rte_float32 =
            pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceFloatControlsProperties>()
                .get<vk::PhysicalDeviceFloatControlsProperties>()
                .shaderRoundingModeRTEFloat32;
    d.max_allocation_size = pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceMaintenance3Properties>()
                                .get<vk::PhysicalDeviceMaintenance3Properties>()
                                .maxMemoryAllocationSize;
    const auto memory = pd.getMemoryProperties();
    for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h)
        if (memory.memoryHeaps[h].flags & vk::MemoryHeapFlagBits::eDeviceLocal)
            d.largest_device_heap = std::max<std::uint64_t>(d.largest_device_heap, memory.memoryHeaps[h].size);
    return d;
}

std::uint32_t pick(const std::vector<DeviceInfo>& all, const std::string& selector)
{
    if (selector.empty()) {
        for (const auto& d : all)
            if (d.is_lavapipe()) return d.index;
        if (all.size() == 1) return 0;
        throw Error("lavapipe not found and several devices present: choose one with --device (see 'onb devices')");
    }
    if (std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); })) {
        const unsigned long i = selector.size() > 9 ? all.size() : std::stoul(selector);
        if (i >= all.size())
            throw Error("no Vulkan device " + selector + " (" + std::to_string(all.size()) +
                        " present; see 'onb devices')");
        return std::uint32_t(i);
    }
    // The driver's everyday name first ("lavapipe" names a device that
    // calls itself llvmpipe), then a substring of the device name.
    for (const auto& d : all)
        if (!d.alias().empty() && d.alias() == lower(selector)) return d.index;
    for (const auto& d : all)
        if (lower(d.name).find(lower(selector)) != std::string::npos) return d.index;
    throw Error("no Vulkan device matches '" + selector + "' (see 'onb devices')");
}

class VulkanDevice;

class VulkanBuffer final : public Buffer {
public:
    VulkanBuffer(VulkanDevice& dev, std::size_t bytes);
    std::size_t size() const override { return size_; }
    void write(const void* src, std::size_t bytes, std::size_t offset) override;
    void read(void* dst, std::size_t bytes, std::size_t offset) override;
    std::uint64_t device_address() const override;
    vk::Buffer handle() const { return *buffer_; }

private:
    friend class VulkanDevice;
    VulkanDevice& dev_;
    std::size_t size_;
    vk::raii::Buffer buffer_{nullptr};
    vk::raii::DeviceMemory memory_{nullptr};
    void* mapped_ = nullptr; // null when the memory is not host-visible
};

class VulkanKernel final : public Kernel {
public:
    VulkanKernel(const vk::raii::Device& device, std::uint32_t buffer_count, std::uint32_t push_bytes)
        : pipeline(device, vk::PipelineBindPoint::eCompute, vk::ShaderStageFlagBits::eCompute, buffer_count, push_bytes)
    {
    }
    detail::Pipeline pipeline;
};

// Whether the device has what DeviceFeatures::shader_stores asks for.
bool has_shader_stores(const vk::raii::PhysicalDevice& pd)
{
    const auto f = pd.getFeatures();
    return f.fragmentStoresAndAtomics && f.vertexPipelineStoresAndAtomics;
}

// Throws Error naming the first of `required` that `got` lacks.
void require(const DeviceFeatures& required, const DeviceFeatures& got, const std::string& device)
{
    if (required.graphics_queue && !got.graphics_queue)
        throw Error("Vulkan device '" + device + "' has no graphics queue");
    if (required.shader_stores && !got.shader_stores)
        throw Error("Vulkan device '" + device + "' lacks fragmentStoresAndAtomics or vertexPipelineStoresAndAtomics");
}

class VulkanDevice final : public Device {
public:
    explicit VulkanDevice(const DeviceOptions& options) : instance_(options.validation)
    {
        auto physical = instance_.physical_devices();
        std::vector<DeviceInfo> all;
        for (std::uint32_t i = 0; i < physical.size(); ++i) all.push_back(describe(physical[i], i));
        const std::uint32_t chosen = pick(all, options.selector);
        info_ = all[chosen];
        physical_ = std::move(physical[chosen]);
        const auto family = compute_queue_family(physical_);
        if (!family) throw Error("Vulkan device '" + info_.name + "' has no compute queue");
        family_ = *family;
        const auto& req = options.required;
        const auto& des = options.desired;
        if (req.graphics_queue || des.graphics_queue) graphics_family_ = graphics_queue_family(physical_);
        shader_stores_ = (req.shader_stores || des.shader_stores) && has_shader_stores(physical_);
        require(req, {graphics_family_.has_value(), shader_stores_}, info_.name);
        open_device();
        queue_.emplace(physical_, device_, family_, info_.name, "compute", "work");
        memory_ = physical_.getMemoryProperties();
    }

    const DeviceInfo& info() const override { return info_; }
    const vk::raii::Device& device() const { return device_; }
    detail::Handles handles() const { return {physical_, device_, graphics_family_, shader_stores_}; }
    std::uint64_t validation_messages() const override { return instance_.messages.load(); }

    std::unique_ptr<Buffer> make_buffer(std::size_t bytes) override
    {
        return std::make_unique<VulkanBuffer>(*this, bytes);
    }

    std::unique_ptr<Kernel> make_kernel(std::span<const std::uint32_t> spirv, std::uint32_t buffer_count,
                                        std::uint32_t push_bytes, std::span<const SpecConstant> constants) override
    {
        try {
            auto k = std::make_unique<VulkanKernel>(device_, buffer_count, push_bytes);
            vk::raii::ShaderModule module(device_, {{}, spirv.size_bytes(), spirv.data()});
            const detail::Specialization spec(constants);
            vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *module, "main",
                                                    spec.info());
            k->pipeline.pipeline =
                vk::raii::Pipeline(device_, nullptr, vk::ComputePipelineCreateInfo({}, stage, *k->pipeline.layout));
            return k;
        } catch (const vk::SystemError& e) {
            fail("cannot create a compute pipeline on '" + info_.name + "'", e);
        }
    }

    std::vector<double> run(std::span<const Dispatch> dispatches, bool timed) override
    {
        if (dispatches.empty()) return {};
        try {
            detail::Submission submission(*queue_, dispatches, timed);
            auto cmd = submission.begin();
            for (std::uint32_t i = 0; i < dispatches.size(); ++i) {
                const auto& d = dispatches[i];
                if (i > 0) compute_barrier(cmd);
                const auto& k = static_cast<const VulkanKernel&>(*d.kernel);
                submission.bind(cmd, k.pipeline, d.buffers, d.push, "dispatch", "kernel");
                submission.time_before(cmd, i);
                cmd.dispatch(d.groups, 1, 1);
                submission.time_after(cmd, i);
            }
            vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite,
                                      vk::AccessFlagBits::eHostRead | vk::AccessFlagBits::eTransferRead);
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader,
                                vk::PipelineStageFlagBits::eHost | vk::PipelineStageFlagBits::eTransfer, {}, to_host,
                                {}, {});
            return submission.finish(cmd);
        } catch (const vk::SystemError& e) {
            fail("dispatch failed on '" + info_.name + "'", e);
        }
    }

    // One buffer with its memory; host-visible memory is mapped.
    void allocate(std::size_t bytes, vk::BufferUsageFlags usage, bool want_host, vk::raii::Buffer& buffer,
                  vk::raii::DeviceMemory& memory, void*& mapped)
    {
        if (bytes == 0) throw Error("internal: zero-sized buffer");
        if (bytes > info_.max_allocation_size)
            throw Error("buffer of " + std::to_string(bytes) + " bytes exceeds maxMemoryAllocationSize of '" +
                        info_.name + "'");
        try {
            // Shared with the graphics queue when that is another family.
            const std::uint32_t families[] = {family_, graphics_family_.value_or(family_)};
            vk::BufferCreateInfo create({}, bytes, usage, vk::SharingMode::eExclusive);
            if (families[1] != families[0])
                create.setSharingMode(vk::SharingMode::eConcurrent).setQueueFamilyIndices(families);
            buffer = vk::raii::Buffer(device_, create);
            const auto req = buffer.getMemoryRequirements();
            const std::uint32_t type = memory_type(req.memoryTypeBits, want_host);
            // Storage buffers get addresses (usage eShaderDeviceAddress) where
            // the device has them; their memory must be allocated for it.
            vk::MemoryAllocateFlagsInfo flags(vk::MemoryAllocateFlagBits::eDeviceAddress);
            vk::MemoryAllocateInfo alloc(req.size, type);
            if (usage & vk::BufferUsageFlagBits::eShaderDeviceAddress) alloc.setPNext(&flags);
            memory = vk::raii::DeviceMemory(device_, alloc);
            buffer.bindMemory(*memory, 0);
            mapped = (memory_.memoryTypes[type].propertyFlags & host_coherent) == host_coherent
                         ? memory.mapMemory(0, VK_WHOLE_SIZE)
                         : nullptr;
        } catch (const vk::SystemError& e) {
            fail("cannot allocate " + std::to_string(bytes) + " bytes on '" + info_.name + "'", e);
        }
    }

    // Copy between a device-local buffer and host memory through a staging buffer.
    void staged_copy(vk::Buffer target, std::size_t offset, void* host, std::size_t bytes, bool to_device)
    {
        vk::raii::Buffer staging{nullptr};
        vk::raii::DeviceMemory memory{nullptr};
        void* mapped = nullptr;
        allocate(bytes, vk::BufferUsageFlagBits::eTransferSrc | vk::BufferUsageFlagBits::eTransferDst, true, staging,
                 memory, mapped);
        if (to_device) std::memcpy(mapped, host, bytes);
        auto cmd = queue_->begin();
        if (to_device)
            cmd.copyBuffer(*staging, target, vk::BufferCopy(0, offset, bytes));
        else
            cmd.copyBuffer(target, *staging, vk::BufferCopy(offset, 0, bytes));
        vk::MemoryBarrier b(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead |
                                                                    vk::AccessFlagBits::eShaderWrite |
                                                                    vk::AccessFlagBits::eHostRead);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer,
                            vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eHost, {}, b, {},
                            {});
        queue_->submit(cmd);
        if (!to_device) std::memcpy(host, mapped, bytes);
    }

private:
    static constexpr vk::MemoryPropertyFlags host_coherent =
        vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;

    // The device with the compute queue, and the graphics queue and features
    // when asked for (DeviceOptions).
    void open_device()
    {
        const float priority = 1.0f;
        std::vector<vk::DeviceQueueCreateInfo> queues{{{}, family_, 1, &priority}};
        if (graphics_family_ && *graphics_family_ != family_) queues.push_back({{}, *graphics_family_, 1, &priority});
        vk::PhysicalDeviceFeatures features;
        features.shaderFloat64 = info_.float64;
        features.shaderInt64 = info_.int64;
        features.fragmentStoresAndAtomics = shader_stores_;
        features.vertexPipelineStoresAndAtomics = shader_stores_;
        // Only when supported: the features struct then goes in the chain.
        vk::PhysicalDeviceVulkan12Features features12;
        features12.bufferDeviceAddress = info_.buffer_device_address;
        vk::DeviceCreateInfo create({}, queues, {}, {}, &features);
        if (info_.buffer_device_address) create.setPNext(&features12);
        try {
            device_ = vk::raii::Device(physical_, create);
        } catch (const vk::SystemError& e) {
            fail("cannot open Vulkan device '" + info_.name + "'", e);
        }
    }

    // Memory for a buffer: device-local and host-visible if there is such,
    // else device-local (then it is not mapped and transfers stage); staging
    // buffers (`want_host`) host-visible.
    std::uint32_t memory_type(std::uint32_t allowed, bool want_host) const
    {
        const auto type = want_host ? detail::memory_type(memory_, allowed, {host_coherent})
                                    : detail::memory_type(memory_, allowed,
                                                          {vk::MemoryPropertyFlagBits::eDeviceLocal | host_coherent,
                                                           vk::MemoryPropertyFlagBits::eDeviceLocal});
        if (!type) throw Error("Vulkan device '" + info_.name + "' has no usable memory type for storage buffers");
        return *type;
    }

    static void compute_barrier(vk::raii::CommandBuffer& cmd)
    {
        vk::MemoryBarrier b(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead,
                            vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eComputeShader, {}, b,
                            {}, {});
    }

    Instance instance_;
    DeviceInfo info_;
    vk::raii::PhysicalDevice physical_{nullptr};
    std::uint32_t family_ = 0;
    // What of DeviceOptions::required and desired was enabled: a graphics
    // family (nullopt when not asked for or absent) and shader stores.
    std::optional<std::uint32_t> graphics_family_;
    bool shader_stores_ = false;
    vk::raii::Device device_{nullptr};
    std::optional<detail::Queue> queue_;
    vk::PhysicalDeviceMemoryProperties memory_;
};

VulkanBuffer::VulkanBuffer(VulkanDevice& dev, std::size_t bytes) : dev_(dev), size_(bytes)
{
    vk::BufferUsageFlags usage = vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eTransferSrc |
                                 vk::BufferUsageFlagBits::eTransferDst;
    if (dev.info().buffer_device_address) usage |= vk::BufferUsageFlagBits::eShaderDeviceAddress;
    dev.allocate(bytes, usage, false, buffer_, memory_, mapped_);
}

std::uint64_t VulkanBuffer::device_address() const
{
    if (!dev_.info().buffer_device_address)
        throw Error("Vulkan device '" + dev_.info().name + "' has no bufferDeviceAddress");
    return dev_.device().getBufferAddress(vk::BufferDeviceAddressInfo(*buffer_));
}

void VulkanBuffer::write(const void* src, std::size_t bytes, std::size_t offset)
{
    if (offset + bytes > size_) throw Error("internal: buffer write out of range");
    if (mapped_)
        std::memcpy(static_cast<char*>(mapped_) + offset, src, bytes);
    else
        dev_.staged_copy(*buffer_, offset, const_cast<void*>(src), bytes, true);
}

void VulkanBuffer::read(void* dst, std::size_t bytes, std::size_t offset)
{
    if (offset + bytes > size_) throw Error("internal: buffer read out of range");
    if (mapped_)
        std::memcpy(dst, static_cast<const char*>(mapped_) + offset, bytes);
    else
        dev_.staged_copy(*buffer_, offset, dst, bytes, false);
}

} // namespace

std::vector<Dispatch> split_dispatches(const Kernel& kernel, const std::vector<Buffer*>& buffers,
                                       std::size_t invocations, std::uint32_t local_size, std::uint32_t max_groups,
                                       const std::vector<std::uint32_t>& push_tail)
{
    const std::size_t groups = (invocations + local_size - 1) / local_size;
    const std::size_t step = std::max<std::uint32_t>(1, max_groups);
    std::vector<Dispatch> out;
    for (std::size_t g = 0; g < groups; g += step) {
        std::vector<std::uint32_t> push{std::uint32_t(g * local_size)};
        push.insert(push.end(), push_tail.begin(), push_tail.end());
        out.push_back({&kernel, buffers, std::move(push), std::uint32_t(std::min(step, groups - g))});
    }
    return out;
}

detail::Handles detail::handles(Device& device)
{
    return static_cast<VulkanDevice&>(device).handles();
}

vk::Buffer detail::buffer_handle(Buffer& buffer)
{
    return static_cast<VulkanBuffer&>(buffer).handle();
}

bool DeviceInfo::is_lavapipe() const
{
    return lower(name).find("llvmpipe") != std::string::npos;
}

bool DeviceInfo::is_swiftshader() const
{
    return lower(name).find("swiftshader") != std::string::npos;
}

std::string DeviceInfo::alias() const
{
    if (is_lavapipe()) return "lavapipe";
    if (is_swiftshader()) return "swiftshader";
    return "";
}

std::vector<DeviceInfo> list_devices()
{
    Instance instance(false);
    const auto physical = instance.physical_devices();
    std::vector<DeviceInfo> all;
    for (std::uint32_t i = 0; i < physical.size(); ++i) all.push_back(describe(physical[i], i));
    return all;
}

std::unique_ptr<Device> Device::open(const DeviceOptions& options)
{
    return std::make_unique<VulkanDevice>(options);
}

} // namespace onb::gpu
