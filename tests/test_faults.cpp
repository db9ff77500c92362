// Faults injected between FrameRunner and the device: allocations that fail,
// device limits smaller than lavapipe's, and a kernel that skips an element or
// writes outside its range. The runner must retry what can be retried, split
// what does not fit, and throw (never return a frame) when the device output
// is wrong. Runs on lavapipe with the validation layer (ONB_TEST_VALIDATION),
// and again with LVP_POISON_MEMORY=1 (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <fstream>
#include <limits>
#include <string>

#include "study/check.hpp"
#include "gpu/device.hpp"
#include "gpu/runner.hpp"
#include "vectors/sets.hpp"

using namespace onb;

namespace {

gpu::Device& real_device()
{
    static std::unique_ptr<gpu::Device> d = [] {
        const char* sel = std::getenv("ONB_TEST_DEVICE");
        const char* val = std::getenv("ONB_TEST_VALIDATION");
        return gpu::Device::open({sel ? sel : "", val && *val == '1'});
    }();
    return *d;
}

// tests/faulty_frames.comp, compiled by the build (ONB_TEST_SPIRV names it).
std::vector<std::uint32_t> faulty_kernel_spirv()
{
    std::ifstream f(ONB_TEST_SPIRV, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes.empty() || bytes.size() % 4) throw std::runtime_error(ONB_TEST_SPIRV ": missing or not SPIR-V");
    std::vector<std::uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    return words;
}

gpu::Error oom(const std::string& what)
{
    gpu::Error e("injected: " + what);
    e.out_of_memory = true;
    return e;
}

// A decorator over the real device that injects faults.
class FaultyDevice final : public gpu::Device {
public:
    explicit FaultyDevice(gpu::Device& real) : real_(real), info_(real.info()) {}

    // Every make_buffer() of more bytes than this fails as out of memory.
    std::size_t oom_above = std::numeric_limits<std::size_t>::max();
    // The next this many make_buffer() / run() calls fail as out of memory.
    std::size_t oom_next_buffers = 0, oom_next_runs = 0;
    // make_buffer() fails with an error that is not out of memory.
    bool fail_buffers_hard = false;
    // The kernel is replaced by faulty_frames.comp with this FAULT and FAULT_INDEX.
    std::uint32_t fault = 0, fault_index = 0;
    bool substitute_kernel = false;
    // Faults injected so far (each failed call counts one).
    std::size_t injected = 0;
    // The largest buffer made.
    std::size_t largest_buffer = 0;
    // Limits reported instead of the real device's.
    gpu::DeviceInfo& limits() { return info_; }

    const gpu::DeviceInfo& info() const override { return info_; }
    std::unique_ptr<gpu::Buffer> make_buffer(std::size_t bytes) override
    {
        if (fail_buffers_hard) {
            ++injected;
            throw gpu::Error("injected: device lost");
        }
        if (oom_next_buffers) {
            --oom_next_buffers, ++injected;
            throw oom("transient allocation failure");
        }
        if (bytes > oom_above) {
            ++injected;
            throw oom("allocation of " + std::to_string(bytes) + " bytes");
        }
        largest_buffer = std::max(largest_buffer, bytes);
        return real_.make_buffer(bytes);
    }
    std::unique_ptr<gpu::Kernel> make_kernel(std::span<const std::uint32_t> spirv, std::uint32_t buffer_count,
                                             std::uint32_t push_bytes,
                                             std::span<const gpu::SpecConstant> constants) override
    {
        if (!substitute_kernel) return real_.make_kernel(spirv, buffer_count, push_bytes, constants);
        static const std::vector<std::uint32_t> faulty = faulty_kernel_spirv();
        std::vector<gpu::SpecConstant> c(constants.begin(), constants.end());
        c.push_back({2, fault});
        c.push_back({3, fault_index});
        return real_.make_kernel(faulty, buffer_count, push_bytes, c);
    }
    std::vector<double> run(std::span<const gpu::Dispatch> dispatches, bool timed) override
    {
        if (oom_next_runs) {
            --oom_next_runs, ++injected;
            throw oom("dispatch out of memory");
        }
        return real_.run(dispatches, timed);
    }
    std::uint64_t validation_messages() const override { return real_.validation_messages(); }

private:
    gpu::Device& real_;
    gpu::DeviceInfo info_;
};

// Every test ends with the validation layer silent, and prints what it injected.
class Faults : public ::testing::Test {
protected:
    FaultyDevice dev{real_device()};
    void TearDown() override
    {
        EXPECT_EQ(real_device().validation_messages(), 0u) << "validation layer messages";
        std::printf("faults injected: %zu\n", dev.injected);
    }
    // Frames from `runner` are the reference's, bit for bit (lavapipe), or
    // within the Vulkan bound elsewhere.
    static void expect_exact(const Normals& n, const Frames& f)
    {
        ASSERT_EQ(f.size(), n.size());
        const ToleranceMode mode = tolerance_mode(real_device().info());
        const Agreement a = compare(Method::branchless, n, f, mode);
        EXPECT_EQ(a.beyond_tolerance, 0u);
        if (mode == ToleranceMode::bit_exact_where_possible) {
            EXPECT_EQ(a.differing, 0u);
        }
    }
};

std::size_t frames_bytes(std::size_t count) { return (6 * count + 2 * guard_words) * sizeof(float); }

TEST_F(Faults, AllocationsAboveASizeRetryInHalvedChunks)
{
    // Buffers for more than 1000 frames fail. The runner starts at its 2^22
    // chunk and halves: 10007 elements fail until the chunk is 512 (1024 still
    // needs 1152 frames of output), 13 halvings, then 20 chunks of <= 512.
    dev.oom_above = frames_bytes(1000);
    FrameRunner runner(dev);
    const Normals n = uniform_set(10007, 21);
    const Frames f = runner.compute(Method::branchless, n);
    expect_exact(n, f);
    EXPECT_EQ(runner.stats().allocation_retries, 13u);
    EXPECT_EQ(runner.stats().chunks, 20u);
    EXPECT_EQ(dev.injected, 13u);
}

TEST_F(Faults, TransientAllocationAndDispatchFailuresRetry)
{
    FrameRunner runner(dev);
    const Normals n = uniform_set(4099, 22);
    dev.oom_next_buffers = 2;
    Frames f = runner.compute(Method::branchless, n);
    expect_exact(n, f);
    EXPECT_EQ(runner.stats().allocation_retries, 2u);
    dev.oom_next_runs = 3;
    f = runner.compute(Method::branchless, n);
    expect_exact(n, f);
    EXPECT_EQ(runner.stats().allocation_retries, 3u);
    EXPECT_EQ(dev.injected, 5u);
}

TEST_F(Faults, AllocationThatNeverSucceedsThrowsOutOfMemory)
{
    dev.oom_above = 0;
    FrameRunner runner(dev);
    try {
        runner.compute(Method::branchless, uniform_set(100, 23));
        FAIL() << "no error";
    } catch (const gpu::Error& e) {
        EXPECT_TRUE(e.out_of_memory);
        EXPECT_NE(std::string(e.what()).find("injected: allocation of"), std::string::npos) << e.what();
    }
    // Halved from 2^22 down to a chunk of one element, then given up.
    EXPECT_EQ(runner.stats().allocation_retries, 22u);
}

TEST_F(Faults, OtherDeviceErrorsAreNotRetried)
{
    dev.fail_buffers_hard = true;
    FrameRunner runner(dev);
    EXPECT_THROW(runner.compute(Method::branchless, uniform_set(100, 24)), gpu::Error);
    EXPECT_EQ(runner.stats().allocation_retries, 0u);
    EXPECT_EQ(dev.injected, 1u);
}

// The device's own limits (not only the caller's) split the work: a storage
// buffer range of 1000 frames and 5 workgroups per dispatch. Counts of 0, 1,
// a prime, around the workgroup size and the buffer size, and many buffers.
TEST_F(Faults, DeviceLimitsSplitAnyCount)
{
    dev.limits().max_storage_buffer_range = frames_bytes(1000);
    dev.limits().max_group_count_x = 5;
    FrameRunner runner(dev); // local size 64
    for (std::size_t count : {0u, 1u, 2u, 7u, 63u, 64u, 65u, 997u, 999u, 1000u, 1001u, 2000u, 5003u}) {
        const Normals n = uniform_set(count, 25);
        const Frames f = runner.compute(Method::branchless, n);
        expect_exact(n, f);
        std::size_t dispatches = 0;
        for (std::size_t done = 0; done < count; done += 1000) {
            const std::size_t groups = (std::min<std::size_t>(1000, count - done) + 63) / 64;
            dispatches += (groups + 4) / 5;
        }
        EXPECT_EQ(runner.stats().chunks, (count + 999) / 1000) << count;
        EXPECT_EQ(runner.stats().dispatches, dispatches) << count;
    }
    // The output buffers filled the range exactly: 1000 frames and the guards.
    EXPECT_EQ(dev.largest_buffer, frames_bytes(1000));
}

// The substitute kernel without a fault is the real one: the faults below are
// what the checks catch, not a broken test kernel.
TEST_F(Faults, SubstituteKernelWithoutFaultIsExact)
{
    dev.substitute_kernel = true;
    FrameRunner runner(dev);
    const Normals n = uniform_set(3001, 26);
    expect_exact(n, runner.compute(Method::branchless, n));
}

struct KernelFault {
    std::uint32_t fault;
    const char* message;
};

std::string fault_name(std::uint32_t fault)
{
    const char* names[] = {"none", "skip", "past_end", "before_start", "partial"};
    return names[fault];
}

class FaultyKernel : public Faults, public ::testing::WithParamInterface<KernelFault> {};

// Each fault, in one chunk and in the second of several chunks (limits
// lowered), throws gpu::Error naming it; no frames come back.
TEST_P(FaultyKernel, FailsLoudly)
{
    dev.substitute_kernel = true;
    dev.fault = GetParam().fault;
    dev.fault_index = 517;
    for (std::size_t max_chunk : {std::size_t(0), std::size_t(600)}) {
        RunnerLimits limits;
        limits.max_chunk = max_chunk;
        FrameRunner runner(dev, limits);
        // FAULT_INDEX counts within a buffer, so with chunks of 600 every
        // chunk has the fault and the first one already fails.
        const Normals n = uniform_set(1500, 27);
        try {
            const Frames f = runner.compute(Method::branchless, n);
            ADD_FAILURE() << "fault " << GetParam().fault << " not detected, " << f.size() << " frames returned";
        } catch (const gpu::Error& e) {
            EXPECT_FALSE(e.out_of_memory);
            EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
        }
        dev.injected++;
    }
}

INSTANTIATE_TEST_SUITE_P(Kernel, FaultyKernel,
                         ::testing::Values(KernelFault{1, "left output element 517 of "},
                                           KernelFault{2, "wrote outside its output range (guard word 0 after it"},
                                           KernelFault{3, "wrote outside its output range (guard word 0 before it"},
                                           KernelFault{4, "left output element 517 of "}),
                         [](const auto& info) { return fault_name(info.param.fault); });

} // namespace
