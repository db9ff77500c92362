// vk_internal.hpp — what device.cpp shares with the other Vulkan-Hpp
// translation units of this layer (graphics.cpp): the handles behind a
// gpu::Device and a gpu::Buffer. Include it only from src/gpu/*.cpp; the
// public headers stay free of Vulkan types.
#pragma once

#ifndef VULKAN_HPP_NO_TO_STRING
#define VULKAN_HPP_NO_TO_STRING 0
#endif
#include <vulkan/vulkan_raii.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "gpu/device.hpp"

namespace onb::gpu::detail {

struct Handles {
    const vk::raii::PhysicalDevice& physical;
    const vk::raii::Device& device;
    // The queue family with graphics, whose queue 0 device.cpp created;
    // nullopt when it was not asked for (DeviceFeatures) or there is none.
    std::optional<std::uint32_t> graphics_family;
    // Whether it enabled DeviceFeatures::shader_stores (asked for and present).
    bool shader_stores;
};

// The handles of a device made by Device::open().
Handles handles(Device& device);
// The VkBuffer of a buffer made by Device::make_buffer().
vk::Buffer buffer_handle(Buffer& buffer);

// Throws gpu::Error("what: <Vulkan's message>"), flagged out_of_memory when
// it was.
[[noreturn]] void fail(const std::string& what, const vk::SystemError& e);

} // namespace onb::gpu::detail
