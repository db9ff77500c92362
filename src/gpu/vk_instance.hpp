// vk_instance.hpp — the Vulkan loader and instance behind list_devices() and
// Device::open(): SwiftShader added to the loader's drivers, the validation
// layer and its messenger. Include it only from src/gpu/*.cpp.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "gpu/vk_internal.hpp"

namespace onb::gpu::detail {

// The Vulkan version the instance asks for and the kernels are built for.
inline constexpr std::uint32_t api_version = VK_API_VERSION_1_2;

struct Instance {
    // Throws Error when there is no loader or driver, or `validation` is
    // asked for and the layer is not installed.
    explicit Instance(bool validation);
    // Throws Error when there is no device.
    std::vector<vk::raii::PhysicalDevice> physical_devices() const;

    vk::raii::Context context;
    vk::raii::Instance instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger{nullptr};
    // Messages the validation layer has sent.
    std::atomic<std::uint64_t> messages{0};
};

} // namespace onb::gpu::detail
