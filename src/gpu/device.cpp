// device.cpp — instance, device, buffers and compute kernels (Vulkan-Hpp;
// graphics.cpp shares the handles through vk_internal.hpp).
#include "gpu/vk_internal.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

namespace onb::gpu {

void detail::fail(const std::string& what, const vk::SystemError& e)
{
    Error err(what + ": " + e.what());
    err.out_of_memory = e.code() == vk::Result::eErrorOutOfDeviceMemory ||
                        e.code() == vk::Result::eErrorOutOfHostMemory;
    throw err;
}

namespace {

constexpr std::uint32_t api_version = VK_API_VERSION_1_2;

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

// SwiftShader's ICD manifest from Debian's chromium-common: in chromium's
// library folder, or wherever dpkg's file list of the package puts it.
std::string swiftshader_manifest()
{
    namespace fs = std::filesystem;
    const char* const name = "vk_swiftshader_icd.json";
    std::error_code ec;
    if (fs::is_regular_file(std::string("/usr/lib/chromium/") + name, ec))
        return std::string("/usr/lib/chromium/") + name;
    for (const auto& e : fs::directory_iterator("/var/lib/dpkg/info", ec)) {
        const std::string file = e.path().filename().string();
        if (file.rfind("chromium-common", 0) != 0 || e.path().extension() != ".list") continue;
        std::ifstream list(e.path());
        for (std::string line; std::getline(list, line);)
            if (fs::path(line).filename() == name && fs::is_regular_file(line, ec)) return line;
    }
    return "";
}

// SwiftShader is not registered with the loader; add it beside the system's
// drivers (VK_ADD_DRIVER_FILES, read when the instance is created) unless the
// user chose the driver list with VK_DRIVER_FILES or VK_ICD_FILENAMES, which
// is also how to opt out. Once per process.
void add_swiftshader_driver()
{
    static const bool done = [] {
        if (std::getenv("VK_DRIVER_FILES") || std::getenv("VK_ICD_FILENAMES")) return true;
        const std::string manifest = swiftshader_manifest();
        if (manifest.empty()) return true;
        std::string list = std::getenv("VK_ADD_DRIVER_FILES") ? std::getenv("VK_ADD_DRIVER_FILES") : "";
        if (list.find(manifest) != std::string::npos) return true;
        list += (list.empty() ? "" : ":") + manifest;
        setenv("VK_ADD_DRIVER_FILES", list.c_str(), 1);
        return true;
    }();
    (void)done;
}

// Loader and instance, shared by list_devices() and Device::open().
struct Instance {
    vk::raii::Context context;
    vk::raii::Instance instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger{nullptr};
    std::atomic<std::uint64_t> messages{0};

    static vk::raii::Context load()
    {
        try {
            // raii::Context calls vkGetInstanceProcAddr unchecked: a libvulkan
            // without it (a broken or stub library first on the path) would
            // crash there, so probe with the same loader first.
            vk::DynamicLoader probe;
            if (!probe.getProcAddress<PFN_vkGetInstanceProcAddr>("vkGetInstanceProcAddr"))
                throw Error("no Vulkan loader: the libvulkan found has no vkGetInstanceProcAddr (install "
                            "libvulkan1)");
            return vk::raii::Context();
        } catch (const Error&) {
            throw;
        } catch (const std::exception&) {
            throw Error("no Vulkan loader: libvulkan.so.1 could not be loaded (install libvulkan1 and "
                        "mesa-vulkan-drivers)");
        }
    }

    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                     void* user)
    {
        static_cast<Instance*>(user)->messages++;
        std::fprintf(stderr, "onb: validation: %s\n", data->pMessage ? data->pMessage : "(no text)");
        return VK_FALSE;
    }

    explicit Instance(bool validation) : context((add_swiftshader_driver(), load()))
    {
        vk::ApplicationInfo app("onb", 1, "onb", 1, api_version);
        std::vector<const char*> layers, extensions;
        if (validation) {
            const char* layer = "VK_LAYER_KHRONOS_validation";
            bool found = false;
            for (const auto& l : context.enumerateInstanceLayerProperties())
                found |= std::strcmp(l.layerName, layer) == 0;
            if (!found)
                throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                            "(Debian package vulkan-validationlayers)");
            layers.push_back(layer);
            extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
            extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        }
        const vk::ValidationFeatureEnableEXT enables[] = {
            vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
        vk::ValidationFeaturesEXT features(enables, {});
        vk::InstanceCreateInfo info({}, &app, layers, extensions, validation ? &features : nullptr);
        try {
            instance = vk::raii::Instance(context, info);
        } catch (const vk::SystemError& e) {
            if (e.code() == vk::Result::eErrorIncompatibleDriver)
                throw Error("no Vulkan driver: the loader found no driver for Vulkan 1.2 (install "
                            "mesa-vulkan-drivers for lavapipe)");
            fail("cannot create a Vulkan instance", e);
        }
        if (validation) {
            using S = vk::DebugUtilsMessageSeverityFlagBitsEXT;
            using T = vk::DebugUtilsMessageTypeFlagBitsEXT;
            vk::DebugUtilsMessengerCreateInfoEXT m({}, S::eWarning | S::eError,
                                                   T::eGeneral | T::eValidation | T::ePerformance,
                                                   &on_message, this);
            messenger = vk::raii::DebugUtilsMessengerEXT(instance, m);
        }
    }

    std::vector<vk::raii::PhysicalDevice> physical_devices() const
    {
        std::vector<vk::raii::PhysicalDevice> all;
        try {
            all = vk::raii::PhysicalDevices(instance);
        } catch (const vk::SystemError& e) {
            fail("cannot list Vulkan devices", e);
        }
        if (all.empty())
            throw Error("no Vulkan device: the loader found a driver but no device (for lavapipe install "
                        "mesa-vulkan-drivers)");
        return all;
    }
};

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

// The first family with graphics, for graphics.cpp's draws.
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
    d.driver = std::string(drv.driverName.data()) + " " + drv.driverInfo.data();
    d.type = type_name(p.deviceType);
    d.api_version = version_string(p.apiVersion);
    d.subgroup_size = p11.subgroupSize;
    d.float64 = f.shaderFloat64;
    d.int64 = f.shaderInt64;
    d.timestamp_period_ns = p.limits.timestampPeriod;
    if (auto q = compute_queue_family(pd)) d.timestamp_valid_bits = pd.getQueueFamilyProperties()[*q].timestampValidBits;
    d.max_group_count_x = p.limits.maxComputeWorkGroupCount[0];
    d.max_local_size_x = std::min(p.limits.maxComputeWorkGroupSize[0], p.limits.maxComputeWorkGroupInvocations);
    d.max_storage_buffer_range = p.limits.maxStorageBufferRange;
    d.buffer_device_address = pd.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan12Features>()
                                  .get<vk::PhysicalDeviceVulkan12Features>()
                                  .bufferDeviceAddress;
    d.max_allocation_size = pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceMaintenance3Properties>()
                                .get<vk::PhysicalDeviceMaintenance3Properties>()
                                .maxMemoryAllocationSize;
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
    vk::raii::DescriptorSetLayout set_layout{nullptr};
    vk::raii::PipelineLayout layout{nullptr};
    vk::raii::Pipeline pipeline{nullptr};
    std::uint32_t buffer_count = 0;
    std::uint32_t push_bytes = 0;
};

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

        graphics_family_ = graphics_queue_family(physical_);

        const float priority = 1.0f;
        std::vector<vk::DeviceQueueCreateInfo> queues{{{}, family_, 1, &priority}};
        if (graphics_family_ && *graphics_family_ != family_) queues.push_back({{}, *graphics_family_, 1, &priority});
        const auto supported = physical_.getFeatures();
        vk::PhysicalDeviceFeatures features;
        features.shaderFloat64 = info_.float64;
        features.shaderInt64 = info_.int64;
        // For graphics.cpp: vertex and fragment shaders that write storage buffers.
        features.fragmentStoresAndAtomics = supported.fragmentStoresAndAtomics;
        features.vertexPipelineStoresAndAtomics = supported.vertexPipelineStoresAndAtomics;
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
        queue_ = device_.getQueue(family_, 0);
        pool_ = vk::raii::CommandPool(device_, {vk::CommandPoolCreateFlagBits::eResetCommandBuffer, family_});
        memory_ = physical_.getMemoryProperties();
    }

    const DeviceInfo& info() const override { return info_; }
    const vk::raii::Device& device() const { return device_; }
    detail::Handles handles() const { return {physical_, device_, graphics_family_}; }
    std::uint64_t validation_messages() const override { return instance_.messages.load(); }

    std::unique_ptr<Buffer> make_buffer(std::size_t bytes) override
    {
        return std::make_unique<VulkanBuffer>(*this, bytes);
    }

    std::unique_ptr<Kernel> make_kernel(std::span<const std::uint32_t> spirv, std::uint32_t buffer_count,
                                        std::uint32_t push_bytes,
                                        std::span<const SpecConstant> constants) override
    {
        auto k = std::make_unique<VulkanKernel>();
        k->buffer_count = buffer_count;
        k->push_bytes = push_bytes;
        try {
            std::vector<vk::DescriptorSetLayoutBinding> bindings;
            for (std::uint32_t b = 0; b < buffer_count; ++b)
                bindings.emplace_back(b, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eCompute);
            k->set_layout = vk::raii::DescriptorSetLayout(device_, {{}, bindings});
            vk::PushConstantRange range(vk::ShaderStageFlagBits::eCompute, 0, push_bytes);
            vk::PipelineLayoutCreateInfo layout_info({}, *k->set_layout);
            if (push_bytes) layout_info.setPushConstantRanges(range);
            k->layout = vk::raii::PipelineLayout(device_, layout_info);
            vk::raii::ShaderModule module(device_, {{}, spirv.size_bytes(), spirv.data()});
            std::vector<vk::SpecializationMapEntry> entries;
            std::vector<std::uint32_t> values;
            for (std::size_t i = 0; i < constants.size(); ++i) {
                entries.emplace_back(constants[i].id, std::uint32_t(4 * i), 4);
                values.push_back(constants[i].value);
            }
            vk::SpecializationInfo spec(entries, vk::ArrayProxyNoTemporaries<const std::uint32_t>(values));
            vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *module, "main",
                                                    constants.empty() ? nullptr : &spec);
            k->pipeline = vk::raii::Pipeline(device_, nullptr, vk::ComputePipelineCreateInfo({}, stage, *k->layout));
        } catch (const vk::SystemError& e) {
            fail("cannot create a compute pipeline on '" + info_.name + "'", e);
        }
        return k;
    }

    std::vector<double> run(std::span<const Dispatch> dispatches, bool timed) override
    {
        if (dispatches.empty()) return {};
        if (timed && info_.timestamp_valid_bits == 0)
            throw Error("Vulkan device '" + info_.name + "' has no timestamps on its compute queue");
        const auto count = std::uint32_t(dispatches.size());
        try {
            std::uint32_t total_buffers = 0;
            for (const auto& d : dispatches) total_buffers += std::uint32_t(d.buffers.size());
            vk::DescriptorPoolSize pool_size(vk::DescriptorType::eStorageBuffer, std::max(1u, total_buffers));
            vk::raii::DescriptorPool descriptors(device_, {vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, count, pool_size});
            vk::raii::QueryPool queries{nullptr};
            if (timed) queries = vk::raii::QueryPool(device_, {{}, vk::QueryType::eTimestamp, 2 * count});

            auto cmd = begin();
            if (timed) cmd.resetQueryPool(*queries, 0, 2 * count);
            for (std::uint32_t i = 0; i < count; ++i) {
                const auto& d = dispatches[i];
                const auto& k = static_cast<const VulkanKernel&>(*d.kernel);
                if (d.buffers.size() != k.buffer_count)
                    throw Error("internal: dispatch gives " + std::to_string(d.buffers.size()) +
                                " buffers to a kernel that takes " + std::to_string(k.buffer_count));
                auto sets = vk::raii::DescriptorSets(device_, {*descriptors, *k.set_layout});
                std::vector<vk::DescriptorBufferInfo> infos;
                for (auto* b : d.buffers)
                    infos.emplace_back(static_cast<VulkanBuffer*>(b)->handle(), 0, VK_WHOLE_SIZE);
                std::vector<vk::WriteDescriptorSet> writes;
                for (std::uint32_t b = 0; b < infos.size(); ++b)
                    writes.emplace_back(*sets[0], b, 0, 1, vk::DescriptorType::eStorageBuffer, nullptr, &infos[b]);
                device_.updateDescriptorSets(writes, {});

                if (i > 0) compute_barrier(cmd);
                cmd.bindPipeline(vk::PipelineBindPoint::eCompute, *k.pipeline);
                cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *k.layout, 0, *sets[0], {});
                if (k.push_bytes)
                    cmd.pushConstants<std::uint32_t>(*k.layout, vk::ShaderStageFlagBits::eCompute, 0, d.push);
                if (timed) cmd.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queries, 2 * i);
                cmd.dispatch(d.groups, 1, 1);
                if (timed) cmd.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *queries, 2 * i + 1);
                sets_keepalive_.push_back(std::move(sets[0]));
            }
            vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite,
                                      vk::AccessFlagBits::eHostRead | vk::AccessFlagBits::eTransferRead);
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader,
                                vk::PipelineStageFlagBits::eHost | vk::PipelineStageFlagBits::eTransfer, {}, to_host,
                                {}, {});
            submit(cmd);
            sets_keepalive_.clear();

            std::vector<double> times;
            if (timed) {
                auto [result, ticks] = queries.getResults<std::uint64_t>(
                    0, 2 * count, 2 * count * sizeof(std::uint64_t), sizeof(std::uint64_t),
                    vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
                if (result != vk::Result::eSuccess) throw Error("timestamp queries did not complete");
                const std::uint64_t mask = info_.timestamp_valid_bits >= 64
                                               ? ~std::uint64_t(0)
                                               : (std::uint64_t(1) << info_.timestamp_valid_bits) - 1;
                for (std::uint32_t i = 0; i < count; ++i)
                    times.push_back(double((ticks[2 * i + 1] - ticks[2 * i]) & mask) * info_.timestamp_period_ns);
            }
            return times;
        } catch (const vk::SystemError& e) {
            sets_keepalive_.clear();
            fail("dispatch failed on '" + info_.name + "'", e);
        }
    }

    // Memory for a buffer: device-local and host-visible if there is such,
    // else device-local (then `host_visible` is false and transfers stage).
    std::pair<std::uint32_t, bool> memory_type(std::uint32_t allowed, bool want_host) const
    {
        using M = vk::MemoryPropertyFlagBits;
        const vk::MemoryPropertyFlags both = M::eDeviceLocal | M::eHostVisible | M::eHostCoherent;
        const vk::MemoryPropertyFlags host = M::eHostVisible | M::eHostCoherent;
        auto find = [&](vk::MemoryPropertyFlags want) -> std::optional<std::uint32_t> {
            for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
                if ((allowed & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) return i;
            return std::nullopt;
        };
        if (want_host) {
            if (auto i = find(host)) return {*i, true};
        } else {
            if (auto i = find(both)) return {*i, true};
            if (auto i = find(M::eDeviceLocal)) return {*i, false};
        }
        throw Error("Vulkan device '" + info_.name + "' has no usable memory type for storage buffers");
    }

    vk::raii::CommandBuffer begin()
    {
        auto cmds = vk::raii::CommandBuffers(device_, {*pool_, vk::CommandBufferLevel::ePrimary, 1});
        auto cmd = std::move(cmds[0]);
        cmd.begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
        return cmd;
    }

    void submit(vk::raii::CommandBuffer& cmd)
    {
        cmd.end();
        vk::raii::Fence fence(device_, vk::FenceCreateInfo{});
        vk::CommandBuffer handle = *cmd;
        queue_.submit(vk::SubmitInfo({}, {}, handle), *fence);
        if (device_.waitForFences(*fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
            throw Error("Vulkan device '" + info_.name + "' did not finish its work");
    }

    static void compute_barrier(vk::raii::CommandBuffer& cmd)
    {
        vk::MemoryBarrier b(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead,
                            vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eShaderRead);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eComputeShader, {},
                            b, {}, {});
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
            const auto [type, host] = memory_type(req.memoryTypeBits, want_host);
            // Storage buffers get addresses (usage eShaderDeviceAddress) where
            // the device has them; their memory must be allocated for it.
            vk::MemoryAllocateFlagsInfo flags(vk::MemoryAllocateFlagBits::eDeviceAddress);
            vk::MemoryAllocateInfo alloc(req.size, type);
            if (usage & vk::BufferUsageFlagBits::eShaderDeviceAddress) alloc.setPNext(&flags);
            memory = vk::raii::DeviceMemory(device_, alloc);
            buffer.bindMemory(*memory, 0);
            mapped = host ? memory.mapMemory(0, VK_WHOLE_SIZE) : nullptr;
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
        auto cmd = begin();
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
        submit(cmd);
        if (!to_device) std::memcpy(host, mapped, bytes);
    }

private:
    Instance instance_;
    DeviceInfo info_;
    vk::raii::PhysicalDevice physical_{nullptr};
    std::uint32_t family_ = 0;
    std::optional<std::uint32_t> graphics_family_;
    vk::raii::Device device_{nullptr};
    vk::raii::Queue queue_{nullptr};
    vk::raii::CommandPool pool_{nullptr};
    vk::PhysicalDeviceMemoryProperties memory_;
    std::vector<vk::raii::DescriptorSet> sets_keepalive_;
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
