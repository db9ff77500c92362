// fault_loader.cpp — a libvulkan.so.1 that forwards every call to the real
// loader (ONB_REAL_VULKAN, an absolute path) but gives the driver the SPIR-V
// of ONB_FAULT_SPIRV for every shader module `onb` creates. cli_test.sh puts
// it first on LD_LIBRARY_PATH to run the real `onb check` with a kernel that
// computes one frame wrong (tests/wrong_frames.comp): the program users run
// has no test hook, so the fault comes from below it.
#include <dlfcn.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <vulkan/vulkan.h>

namespace {

PFN_vkGetInstanceProcAddr real_instance_proc;
PFN_vkGetDeviceProcAddr real_device_proc;
PFN_vkCreateShaderModule real_create_shader_module;
std::vector<std::uint32_t> substitute;

void load()
{
    if (real_instance_proc) return;
    const char* path = std::getenv("ONB_REAL_VULKAN");
    const char* spirv = std::getenv("ONB_FAULT_SPIRV");
    void* loader = path ? dlopen(path, RTLD_NOW | RTLD_LOCAL) : nullptr;
    std::ifstream in(spirv ? spirv : "", std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
    if (!loader || bytes.empty() || bytes.size() % 4) {
        std::fprintf(stderr, "fault_loader: set ONB_REAL_VULKAN (a loader) and ONB_FAULT_SPIRV (a module)\n");
        std::abort();
    }
    substitute.resize(bytes.size() / 4);
    std::memcpy(substitute.data(), bytes.data(), bytes.size());
    real_instance_proc = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(loader, "vkGetInstanceProcAddr"));
}

VKAPI_ATTR VkResult VKAPI_CALL create_shader_module(VkDevice device, const VkShaderModuleCreateInfo* info,
                                                    const VkAllocationCallbacks* allocator, VkShaderModule* module)
{
    VkShaderModuleCreateInfo changed = *info;
    changed.codeSize = substitute.size() * 4;
    changed.pCode = substitute.data();
    return real_create_shader_module(device, &changed, allocator, module);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL device_proc(VkDevice device, const char* name)
{
    // Vulkan-Hpp asks this function for itself again, then for the rest.
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&device_proc);
    if (std::strcmp(name, "vkCreateShaderModule") == 0) {
        real_create_shader_module = reinterpret_cast<PFN_vkCreateShaderModule>(real_device_proc(device, name));
        return reinterpret_cast<PFN_vkVoidFunction>(&create_shader_module);
    }
    return real_device_proc(device, name);
}

} // namespace

extern "C" VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetInstanceProcAddr(VkInstance instance, const char* name)
{
    load();
    const PFN_vkVoidFunction real = real_instance_proc(instance, name);
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) {
        real_device_proc = reinterpret_cast<PFN_vkGetDeviceProcAddr>(real);
        return reinterpret_cast<PFN_vkVoidFunction>(&device_proc);
    }
    if (std::strcmp(name, "vkCreateShaderModule") == 0 && real) {
        real_create_shader_module = reinterpret_cast<PFN_vkCreateShaderModule>(real);
        return reinterpret_cast<PFN_vkVoidFunction>(&create_shader_module);
    }
    return real;
}
