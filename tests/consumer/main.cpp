// main.cpp — a consumer of onb, as a renderer would be: runs its own kernel
// (shading_frames.comp, which includes onb.glsl, and its HLSL twin
// shading_frames.comp.hlsl, which includes onb.hlsl) on lavapipe with a
// minimal Vulkan host, and compares every result with onb's GLM reference
// headers.
//
// Frames must match bit for bit: lavapipe divides correctly rounded and does
// not fuse multiply-adds, and this file is built with -ffp-contract=off.
// The two matrix products may sum their three terms in another order (or
// fused; Vulkan allows both), so they are held to that rounding bound instead.
//
// Usage: onb_consumer [file.spv]...   (default: both built kernels)
// exit 0: all agree, 1: a mismatch, 2: setup failed
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <glm/vec4.hpp>
#include <onb/onb.hpp>
#include <vulkan/vulkan.h>

namespace {

struct Sample {
    glm::vec4 normal, local_dir;
};
struct Result {
    glm::vec4 b1, b2, world, back, cont_b1, cont_b2;
};
constexpr std::uint32_t local_size = 64; // shading_frames.comp's local_size_x, the HLSL one's [numthreads]

[[noreturn]] void fail_setup(const std::string& why)
{
    std::fprintf(stderr, "onb_consumer: %s\n", why.c_str());
    std::exit(2);
}

void check(VkResult r, const char* what)
{
    if (r != VK_SUCCESS) fail_setup(std::string(what) + " failed (VkResult " + std::to_string(r) + ")");
}

int validation_errors = 0;

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void*)
{
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        ++validation_errors;
        std::fprintf(stderr, "validation: %s\n", data->pMessage);
    }
    return VK_FALSE;
}

std::vector<std::uint32_t> read_spirv(const char* path)
{
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : 0;
    std::vector<std::uint32_t> words(static_cast<std::size_t>(size) / 4);
    in.seekg(0);
    if (size <= 0 || size % 4 != 0 || !in.read(reinterpret_cast<char*>(words.data()), size))
        fail_setup(std::string("cannot read SPIR-V module ") + path);
    return words;
}

// Unit normals: the axes, the signed zeros that decide onb.glsl's hemisphere,
// then random ones. Local directions: cosine-weighted around +z.
std::vector<Sample> make_samples(std::size_t random_count)
{
    std::vector<glm::vec3> normals = {
        {1, 0, 0},     {-1, 0, 0},    {0, 1, 0},       {0, -1, 0},          {0, 0, 1},        {0, 0, -1},
        {1, 0, -0.0f}, {0, 1, -0.0f}, {0.6f, 0.8f, 0}, {0.6f, 0.8f, -0.0f}, {0.6f, 0, -0.8f},
    };
    std::mt19937 rng(20260214);
    std::normal_distribution<float> gauss;
    while (normals.size() < random_count) {
        const glm::vec3 g(gauss(rng), gauss(rng), gauss(rng));
        if (glm::dot(g, g) > 1e-6f) normals.push_back(glm::normalize(g));
    }
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    std::vector<Sample> samples;
    for (const glm::vec3& n : normals) {
        const float u1 = uniform(rng), u2 = uniform(rng);
        const float r = std::sqrt(u1), phi = 6.28318531f * u2;
        const glm::vec3 local(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u1)));
        samples.push_back({glm::vec4(n, 0), glm::vec4(local, 0)});
    }
    return samples;
}

bool same_bits(const glm::vec3& a, const glm::vec3& b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Two evaluations of sum_j m(row, j) * v[j], each with float mul and add in
// any order (or fused), differ by at most 2 * gamma_3 * sum_j |m(row, j) v[j]|,
// gamma_3 = 3u / (1 - 3u), u = 2^-24.
bool within_product_bound(const onb::mat3<float>& m, const glm::vec3& v, const glm::vec3& gpu, const glm::vec3& cpu,
                          bool transposed)
{
    const double u = std::ldexp(1.0, -24), gamma3 = 3 * u / (1 - 3 * u);
    for (int row = 0; row < 3; ++row) {
        double magnitude = 0;
        for (int j = 0; j < 3; ++j) magnitude += std::abs(double(transposed ? m[row][j] : m[j][row]) * double(v[j]));
        if (std::abs(double(gpu[row]) - double(cpu[row])) > 2 * gamma3 * magnitude) return false;
    }
    return true;
}

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
};

Buffer make_buffer(VkPhysicalDevice physical, VkDevice device, VkDeviceSize size)
{
    Buffer b;
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.size = size;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    check(vkCreateBuffer(device, &info, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.buffer, &req);
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(physical, &props);
    const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    std::uint32_t type = props.memoryTypeCount;
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((req.memoryTypeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) {
            type = i;
            break;
        }
    if (type == props.memoryTypeCount) fail_setup("no host-visible coherent memory type");
    VkMemoryAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = type;
    check(vkAllocateMemory(device, &alloc, nullptr, &b.memory), "vkAllocateMemory");
    check(vkBindBufferMemory(device, b.buffer, b.memory, 0), "vkBindBufferMemory");
    check(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
}

void destroy_buffer(VkDevice device, Buffer& b)
{
    vkUnmapMemory(device, b.memory);
    vkDestroyBuffer(device, b.buffer, nullptr);
    vkFreeMemory(device, b.memory, nullptr);
}

// The instance (with the validation layer when the test suite asks for it),
// lavapipe (the CPU device) and its compute queue.
struct Gpu {
    bool validate = false;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties props{};
    std::uint32_t family = 0;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
};

void create_instance(Gpu& g)
{
    const char* env = std::getenv("ONB_TEST_VALIDATION");
    g.validate = env && std::string(env) == "1";
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* debug_ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "onb_consumer";
    app.apiVersion = VK_API_VERSION_1_2; // the shader is built for vulkan1.2
    VkInstanceCreateInfo instance_info{};
    instance_info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    instance_info.pApplicationInfo = &app;
    if (g.validate) {
        instance_info.enabledLayerCount = 1;
        instance_info.ppEnabledLayerNames = &layer;
        instance_info.enabledExtensionCount = 1;
        instance_info.ppEnabledExtensionNames = &debug_ext;
    }
    check(vkCreateInstance(&instance_info, nullptr, &g.instance), "vkCreateInstance");
    if (!g.validate) return;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(g.instance, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) fail_setup("validation asked for, but vkCreateDebugUtilsMessengerEXT is missing");
    VkDebugUtilsMessengerCreateInfoEXT info{};
    info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    info.pfnUserCallback = on_validation_message;
    check(create(g.instance, &info, nullptr, &g.messenger), "vkCreateDebugUtilsMessengerEXT");
}

void open_lavapipe(Gpu& g)
{
    std::uint32_t n_devices = 0;
    check(vkEnumeratePhysicalDevices(g.instance, &n_devices, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devices(n_devices);
    check(vkEnumeratePhysicalDevices(g.instance, &n_devices, devices.data()), "vkEnumeratePhysicalDevices");
    for (VkPhysicalDevice d : devices) {
        vkGetPhysicalDeviceProperties(d, &g.props);
        if (g.props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) {
            g.physical = d;
            break;
        }
    }
    if (!g.physical) fail_setup("no CPU Vulkan device (lavapipe: Debian package mesa-vulkan-drivers)");
    std::uint32_t n_families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(g.physical, &n_families, nullptr);
    std::vector<VkQueueFamilyProperties> families(n_families);
    vkGetPhysicalDeviceQueueFamilyProperties(g.physical, &n_families, families.data());
    g.family = n_families;
    for (std::uint32_t i = 0; i < n_families; ++i)
        if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
            g.family = i;
            break;
        }
    if (g.family == n_families) fail_setup(std::string(g.props.deviceName) + " has no compute queue");

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{};
    queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queue_info.queueFamilyIndex = g.family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkDeviceCreateInfo device_info{};
    device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    check(vkCreateDevice(g.physical, &device_info, nullptr, &g.device), "vkCreateDevice");
    vkGetDeviceQueue(g.device, g.family, 0, &g.queue);
}

void close_gpu(Gpu& g)
{
    vkDestroyDevice(g.device, nullptr);
    if (g.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(g.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(g.instance, g.messenger, nullptr);
    }
    vkDestroyInstance(g.instance, nullptr);
}

// A compute pipeline with two storage buffers (in, out) and the element count
// as a push constant, and its descriptor set.
struct Pipeline {
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkShaderModule module = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VkDescriptorSet set = VK_NULL_HANDLE;
};

void create_layouts(VkDevice device, Pipeline& p)
{
    VkDescriptorSetLayoutBinding bindings[2] = {};
    for (std::uint32_t i = 0; i < 2; ++i) {
        bindings[i].binding = i;
        bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        bindings[i].descriptorCount = 1;
        bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo set_layout_info{};
    set_layout_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    set_layout_info.bindingCount = 2;
    set_layout_info.pBindings = bindings;
    check(vkCreateDescriptorSetLayout(device, &set_layout_info, nullptr, &p.set_layout), "vkCreateDescriptorSetLayout");
    const VkPushConstantRange push_range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(std::uint32_t)};
    VkPipelineLayoutCreateInfo layout_info{};
    layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &p.set_layout;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push_range;
    check(vkCreatePipelineLayout(device, &layout_info, nullptr, &p.layout), "vkCreatePipelineLayout");
}

void create_pipeline(VkDevice device, const std::vector<std::uint32_t>& spirv, Pipeline& p)
{
    VkShaderModuleCreateInfo module_info{};
    module_info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    module_info.codeSize = spirv.size() * sizeof(std::uint32_t);
    module_info.pCode = spirv.data();
    check(vkCreateShaderModule(device, &module_info, nullptr, &p.module), "vkCreateShaderModule");
    VkComputePipelineCreateInfo pipeline_info{};
    pipeline_info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    pipeline_info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    pipeline_info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pipeline_info.stage.module = p.module;
    pipeline_info.stage.pName = "main";
    pipeline_info.layout = p.layout;
    check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pipeline_info, nullptr, &p.pipeline),
          "vkCreateComputePipelines");
}

void bind_buffers(VkDevice device, Pipeline& p, const Buffer& in, const Buffer& out)
{
    const VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
    VkDescriptorPoolCreateInfo pool_info{};
    pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pool_info.maxSets = 1;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &pool_size;
    check(vkCreateDescriptorPool(device, &pool_info, nullptr, &p.pool), "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo set_info{};
    set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    set_info.descriptorPool = p.pool;
    set_info.descriptorSetCount = 1;
    set_info.pSetLayouts = &p.set_layout;
    check(vkAllocateDescriptorSets(device, &set_info, &p.set), "vkAllocateDescriptorSets");
    const VkDescriptorBufferInfo buffer_infos[2] = {{in.buffer, 0, VK_WHOLE_SIZE}, {out.buffer, 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet writes[2] = {};
    for (std::uint32_t i = 0; i < 2; ++i) {
        writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[i].dstSet = p.set;
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &buffer_infos[i];
    }
    vkUpdateDescriptorSets(device, 2, writes, 0, nullptr);
}

void destroy_pipeline(VkDevice device, Pipeline& p)
{
    vkDestroyDescriptorPool(device, p.pool, nullptr);
    vkDestroyPipeline(device, p.pipeline, nullptr);
    vkDestroyShaderModule(device, p.module, nullptr);
    vkDestroyPipelineLayout(device, p.layout, nullptr);
    vkDestroyDescriptorSetLayout(device, p.set_layout, nullptr);
}

// One dispatch over `count` elements, waited for; the barrier makes the
// shader's writes visible to the host.
void dispatch(const Gpu& g, const Pipeline& p, std::uint32_t count)
{
    VkCommandPoolCreateInfo command_pool_info{};
    command_pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    command_pool_info.queueFamilyIndex = g.family;
    VkCommandPool command_pool;
    check(vkCreateCommandPool(g.device, &command_pool_info, nullptr, &command_pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo command_info{};
    command_info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    command_info.commandPool = command_pool;
    command_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    command_info.commandBufferCount = 1;
    VkCommandBuffer commands;
    check(vkAllocateCommandBuffers(g.device, &command_info, &commands), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(commands, &begin), "vkBeginCommandBuffer");
    vkCmdBindPipeline(commands, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    vkCmdBindDescriptorSets(commands, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &p.set, 0, nullptr);
    vkCmdPushConstants(commands, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof count, &count);
    vkCmdDispatch(commands, (count + local_size - 1) / local_size, 1, 1);
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                         nullptr, 0, nullptr);
    check(vkEndCommandBuffer(commands), "vkEndCommandBuffer");
    VkFenceCreateInfo fence_info{};
    fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    VkFence fence;
    check(vkCreateFence(g.device, &fence_info, nullptr, &fence), "vkCreateFence");
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &commands;
    check(vkQueueSubmit(g.queue, 1, &submit, fence), "vkQueueSubmit");
    check(vkWaitForFences(g.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    vkDestroyFence(g.device, fence, nullptr);
    vkDestroyCommandPool(g.device, command_pool, nullptr);
}

// The device's results against the reference.
struct Comparison {
    int mismatches = 0;
    std::uint32_t exact_transforms = 0;
    double worst_round_trip = 0;
};

Comparison compare(const std::vector<Sample>& samples, const std::vector<Result>& results)
{
    Comparison c;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const glm::vec3 n(samples[i].normal), local(samples[i].local_dir);
        const Result& r = results[i];
        const onb::mat3<float> frame = onb::frame(n);
        glm::vec3 c1, c2;
        onb::continuous(n, c1, c2);
        const glm::vec3 world(r.world), back(r.back);
        const glm::vec3 cpu_world = onb::to_world(frame, local);
        // From the device's world vector, so only the last product is compared.
        const glm::vec3 cpu_back = onb::to_local(frame, world);
        const bool frames_ok = same_bits(glm::vec3(r.b1), frame[0]) && same_bits(glm::vec3(r.b2), frame[1]) &&
                               same_bits(glm::vec3(r.cont_b1), c1) && same_bits(glm::vec3(r.cont_b2), c2);
        const bool transforms_ok = within_product_bound(frame, local, world, cpu_world, false) &&
                                   within_product_bound(frame, world, back, cpu_back, true);
        if (same_bits(world, cpu_world) && same_bits(back, cpu_back)) ++c.exact_transforms;
        // The example's promise, on the reference: onb_to_local undoes
        // onb_to_world. A float frame is orthonormal to about 1.2e-7 (onb.glsl)
        // and each product adds a few 6e-8 roundings, so 1e-6 has margin.
        const glm::vec3 cpu_round_trip = onb::to_local(frame, cpu_world);
        for (int k = 0; k < 3; ++k)
            c.worst_round_trip = std::max(c.worst_round_trip, std::abs(double(cpu_round_trip[k]) - double(local[k])));
        if (!frames_ok || !transforms_ok) {
            if (++c.mismatches <= 5)
                std::fprintf(stderr, "mismatch at %zu, n = (%.9g, %.9g, %.9g): %s\n", i, n.x, n.y, n.z,
                             frames_ok ? "a transform is outside the rounding bound" : "frame bits differ");
        }
    }
    return c;
}

} // namespace

// Runs one module over the samples; 0 when all agree, 1 on a mismatch.
int run_module(const char* path)
{
    const std::vector<std::uint32_t> spirv = read_spirv(path);
    const std::vector<Sample> samples = make_samples(4096);
    const auto count = static_cast<std::uint32_t>(samples.size());

    Gpu g;
    create_instance(g);
    open_lavapipe(g);
    Buffer in = make_buffer(g.physical, g.device, sizeof(Sample) * count);
    Buffer out = make_buffer(g.physical, g.device, sizeof(Result) * count);
    std::memcpy(in.mapped, samples.data(), sizeof(Sample) * count);
    Pipeline p;
    create_layouts(g.device, p);
    create_pipeline(g.device, spirv, p);
    bind_buffers(g.device, p, in, out);
    dispatch(g, p, count);
    std::vector<Result> results(count);
    std::memcpy(results.data(), out.mapped, sizeof(Result) * count);
    const Comparison c = compare(samples, results);
    destroy_pipeline(g.device, p);
    destroy_buffer(g.device, in);
    destroy_buffer(g.device, out);
    close_gpu(g);

    std::printf("onb_consumer on %s, %s: %u samples, %d mismatches (frames bit for bit, transforms within the "
                "rounding bound; %u transforms bit-identical), largest round-trip error %.3g%s\n",
                g.props.deviceName, path, count, c.mismatches, c.exact_transforms, c.worst_round_trip,
                g.validate ? ", validation on" : "");
    if (validation_errors) std::fprintf(stderr, "onb_consumer: %d validation errors\n", validation_errors);
    if (c.worst_round_trip > 1e-6) std::fprintf(stderr, "onb_consumer: onb_to_local does not undo onb_to_world\n");
    return c.mismatches || validation_errors || c.worst_round_trip > 1e-6 ? 1 : 0;
}

int main(int argc, char** argv)
{
    std::vector<const char*> modules(argv + 1, argv + argc);
    if (modules.empty()) modules = {CONSUMER_SPIRV, CONSUMER_HLSL_SPIRV};
    int rc = 0;
    for (const char* m : modules) rc = std::max(rc, run_module(m));
    return rc;
}
