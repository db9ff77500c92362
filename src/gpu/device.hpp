// device.hpp — the Vulkan compute layer: pick a device, make storage buffers
// and compute kernels, run dispatches (optionally timed). Vulkan types stay in
// device.cpp (and graphics.cpp, through vk_internal.hpp); everything else
// talks through these few types and gpu/graphics.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace onb::gpu {

// Everything that goes wrong in here: one line for the user, naming what
// failed (no loader, no device, a missing feature, an allocation, ...).
// The 32-bit pattern output buffers are filled with before a dispatch: a
// signalling NaN that no arithmetic produces.
inline constexpr std::uint32_t poison_word = 0x7fa5a5a5u;

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
    // True when the failure was running out of host or device memory, which
    // callers may answer by retrying with smaller buffers.
    bool out_of_memory = false;
};

struct DeviceInfo {
    std::uint32_t index = 0;
    std::string name;
    std::string driver;      // driverName and driverInfo
    std::string type;        // "cpu", "discrete-gpu", ...
    std::string api_version; // "1.3.230"
    std::uint32_t subgroup_size = 0;
    bool float64 = false;                   // shaderFloat64
    bool int64 = false;                     // shaderInt64
    bool rounding_rte_float32 = false;      // shaderRoundingModeRTEFloat32 (float controls, Vulkan 1.2)
    double timestamp_period_ns = 0;         // ns per timestamp tick
    std::uint32_t timestamp_valid_bits = 0; // of the compute queue; 0: no timestamps
    std::uint32_t max_group_count_x = 0;
    std::uint32_t max_local_size_x = 0; // min(maxComputeWorkGroupSize[0], maxComputeWorkGroupInvocations)
    std::uint64_t max_storage_buffer_range = 0;
    std::uint64_t max_allocation_size = 0;
    std::uint64_t largest_device_heap = 0; // bytes of the largest DEVICE_LOCAL memory heap
    // bufferDeviceAddress (Vulkan 1.2): enabled when supported, and then every
    // Buffer has a device_address() for kernels that take pointers
    // (GL_EXT_buffer_reference) in push constants instead of descriptors.
    bool buffer_device_address = false;
    bool is_lavapipe() const;    // Mesa's lavapipe (it calls itself llvmpipe)
    bool is_swiftshader() const; // Google's SwiftShader
    // A CPU driver measured to divide with IEEE division and never contract
    // a multiply-add (lavapipe, SwiftShader): its frames must match the C++
    // reference bit for bit (docs/tolerance.md, docs/drivers.md).
    bool is_exact_cpu_driver() const { return is_lavapipe() || is_swiftshader(); }
    // "lavapipe" or "swiftshader" for those drivers, which --device also
    // takes by that name; "" for any other.
    std::string alias() const;
};

// All Vulkan devices the loader sees. Throws Error when there is no loader,
// no driver or no device.
std::vector<DeviceInfo> list_devices();

// What a caller needs of a device beyond compute, asked for when opening it
// (the way vk-bootstrap's selectors take required and desired features), so
// that the device layer enables no more than its callers use.
struct DeviceFeatures {
    // A queue family with graphics, whose queue 0 gpu::Offscreen draws on.
    bool graphics_queue = false;
    // vertexPipelineStoresAndAtomics and fragmentStoresAndAtomics: vertex and
    // fragment shaders that write storage buffers.
    bool shader_stores = false;
};

struct DeviceOptions {
    // A constructor, so that callers may leave out the trailing members;
    // explicit, so that a string does not pass for options.
    explicit DeviceOptions(std::string selector = "", bool validation = false, DeviceFeatures required = {},
                           DeviceFeatures desired = {})
        : selector(std::move(selector)), validation(validation), required(required), desired(desired)
    {
    }
    // "" picks lavapipe (or the only device); digits pick by index;
    // "lavapipe", "llvmpipe" or "swiftshader" (any case) pick that driver;
    // anything else is a case-insensitive substring of the device name.
    std::string selector;
    // Enable VK_LAYER_KHRONOS_validation with synchronization validation; every
    // message it sends is printed to stderr and counted.
    bool validation;
    // open() throws Error naming the first feature of `required` the device
    // lacks; of `desired` it enables what the device has.
    DeviceFeatures required;
    DeviceFeatures desired;
};

class Device;

// A storage buffer the host can fill and read. Device-local; when that memory
// is not host-visible, reads and writes go through a staging copy.
class Buffer {
public:
    virtual ~Buffer() = default;
    virtual std::size_t size() const = 0;
    virtual void write(const void* src, std::size_t bytes, std::size_t offset = 0) = 0;
    virtual void read(void* dst, std::size_t bytes, std::size_t offset = 0) = 0;
    // Its address for GL_EXT_buffer_reference. Throws Error when the device
    // lacks bufferDeviceAddress (DeviceInfo::buffer_device_address).
    virtual std::uint64_t device_address() const = 0;
};

struct SpecConstant {
    std::uint32_t id;
    std::uint32_t value;
};

// A compute pipeline with `buffer_count` storage buffers at bindings 0..n-1 of
// set 0 and `push_bytes` of push constants.
class Kernel {
public:
    virtual ~Kernel() = default;
};

struct Dispatch {
    const Kernel* kernel = nullptr;
    std::vector<Buffer*> buffers;
    std::vector<std::uint32_t> push; // push-constant words
    std::uint32_t groups = 1;        // workgroups along x
};

// The dispatches that cover `invocations` invocations of a 1-D kernel with
// `local_size` invocations per workgroup, at most `max_groups` workgroups
// each. Push word 0 of each is its first invocation, then `push_tail`.
std::vector<Dispatch> split_dispatches(const Kernel& kernel, const std::vector<Buffer*>& buffers,
                                       std::size_t invocations, std::uint32_t local_size, std::uint32_t max_groups,
                                       const std::vector<std::uint32_t>& push_tail);

class Device {
public:
    // Throws Error naming what is missing.
    static std::unique_ptr<Device> open(const DeviceOptions& options);
    virtual ~Device() = default;

    virtual const DeviceInfo& info() const = 0;
    virtual std::unique_ptr<Buffer> make_buffer(std::size_t bytes) = 0;
    virtual std::unique_ptr<Kernel> make_kernel(std::span<const std::uint32_t> spirv, std::uint32_t buffer_count,
                                                std::uint32_t push_bytes, std::span<const SpecConstant> constants) = 0;
    // Records the dispatches in order, with a barrier between each, submits
    // them and waits. With `timed`, returns each dispatch's GPU time in ns
    // (timestamps scaled by timestampPeriod, masked by timestampValidBits);
    // otherwise an empty vector.
    virtual std::vector<double> run(std::span<const Dispatch> dispatches, bool timed = false) = 0;
    // Messages the validation layer has sent so far (0 when it is off).
    virtual std::uint64_t validation_messages() const = 0;
};

} // namespace onb::gpu
