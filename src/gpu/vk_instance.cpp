// vk_instance.cpp — the Vulkan loader and instance (vk_instance.hpp).
#include "gpu/vk_instance.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace onb::gpu::detail {

namespace {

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

vk::raii::Context load()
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

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
{
    static_cast<Instance*>(user)->messages++;
    std::fprintf(stderr, "onb: validation: %s\n", data->pMessage ? data->pMessage : "(no text)");
    return VK_FALSE;
}

} // namespace

Instance::Instance(bool validation) : context((add_swiftshader_driver(), load()))
{
    vk::ApplicationInfo app("onb", 1, "onb", 1, api_version);
    std::vector<const char*> layers, extensions;
    if (validation) {
        const char* layer = "VK_LAYER_KHRONOS_validation";
        bool found = false;
        for (const auto& l : context.enumerateInstanceLayerProperties()) found |= std::strcmp(l.layerName, layer) == 0;
        if (!found)
            throw Error("validation requested but VK_LAYER_KHRONOS_validation is not installed "
                        "(Debian package vulkan-validationlayers)");
        layers.push_back(layer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    }
    const vk::ValidationFeatureEnableEXT enables[] = {vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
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
                                               T::eGeneral | T::eValidation | T::ePerformance, &on_message, this);
        messenger = vk::raii::DebugUtilsMessengerEXT(instance, m);
    }
}

std::vector<vk::raii::PhysicalDevice> Instance::physical_devices() const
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

} // namespace onb::gpu::detail
