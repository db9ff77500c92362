// Faults injected between FramesKernel and the device: allocations that fail,
// device limits smaller than lavapipe's, and a kernel that skips an element or
// writes outside its range. The runner must retry what can be retried, split
// what does not fit, and throw (never return a frame) when the device output
// is wrong. Runs on lavapipe with the validation layer (ONB_TEST_VALIDATION),
// and again with LVP_POISON_MEMORY=1 (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <string>

#include "faulty_device.hpp"
#include "gpu/frames_kernel.hpp"
#include "study/accuracy.hpp"
#include "study/compare.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

using test::FaultyDevice;
using test::real_device;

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
    static void expect_exact(const Normals& n, const gpu::Frames& f)
    {
        ASSERT_EQ(f.size(), n.size());
        const ToleranceMode mode = tolerance_mode(real_device().info());
        const Agreement a = compare(Method::branchless, n, f, mode);
        EXPECT_EQ(a.beyond_tolerance, 0u);
        if (mode == ToleranceMode::bit_exact) {
            EXPECT_EQ(a.differing, 0u);
        }
    }
};

std::size_t frames_bytes(std::size_t count)
{
    return (6 * count + 2 * gpu::guard_words) * sizeof(float);
}

// The canary of the poison: reruns (LVP_POISON_MEMORY=1): memory the device
// never wrote reads back as the driver's poison, a non-zero byte repeated,
// not as the zeros of fresh pages. A driver that ignored the variable would
// make every poison: run repeat its plain run; this fails instead.
TEST(PoisonCanary, UnwrittenDeviceMemoryIsPoisonedWhenAsked)
{
    const char* asked = std::getenv("LVP_POISON_MEMORY");
    if (!asked || std::string(asked) != "1") GTEST_SKIP() << "not a poison: run (LVP_POISON_MEMORY is not 1)";
    std::vector<std::uint8_t> bytes(std::size_t(1) << 16, 0);
    for (int k = 0; k < 3; ++k) { // fresh allocations each time
        const auto buffer = real_device().make_buffer(bytes.size());
        buffer->read(bytes.data(), bytes.size());
        const std::size_t zeros = std::size_t(std::count(bytes.begin(), bytes.end(), std::uint8_t(0)));
        const std::size_t like_first = std::size_t(std::count(bytes.begin(), bytes.end(), bytes[0]));
        EXPECT_EQ(zeros, 0u) << "of " << bytes.size() << " unwritten bytes: the driver did not poison";
        EXPECT_EQ(like_first, bytes.size()) << "no single poison byte";
        std::printf("poison byte 0x%02x\n", bytes[0]);
    }
}

TEST_F(Faults, AllocationsAboveASizeRetryInHalvedChunks)
{
    // Buffers for more than 1000 frames fail. The runner starts at its 2^22
    // chunk and halves: 10007 elements fail until the chunk is 512 (1024 still
    // needs 1152 frames of output), 13 halvings, then 20 chunks of <= 512.
    dev.oom_above = frames_bytes(1000);
    gpu::FramesKernel runner(dev);
    const Normals n = uniform_set(10007, 21);
    const gpu::Frames f = runner.compute(Method::branchless, n);
    expect_exact(n, f);
    EXPECT_EQ(runner.stats().allocation_retries, 13u);
    EXPECT_EQ(runner.stats().chunks, 20u);
    EXPECT_EQ(dev.injected, 13u);
}

TEST_F(Faults, TransientAllocationAndDispatchFailuresRetry)
{
    gpu::FramesKernel runner(dev);
    const Normals n = uniform_set(4099, 22);
    dev.oom_next_buffers = 2;
    gpu::Frames f = runner.compute(Method::branchless, n);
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
    gpu::FramesKernel runner(dev);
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
    gpu::FramesKernel runner(dev);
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
    gpu::FramesKernel runner(dev); // local size 64
    for (std::size_t count : {0u, 1u, 2u, 7u, 63u, 64u, 65u, 997u, 999u, 1000u, 1001u, 2000u, 5003u}) {
        const Normals n = uniform_set(count, 25);
        const gpu::Frames f = runner.compute(Method::branchless, n);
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
    gpu::FramesKernel runner(dev);
    const Normals n = uniform_set(3001, 26);
    expect_exact(n, runner.compute(Method::branchless, n));
}

struct KernelFault {
    std::uint32_t fault;
    const char* message;
    bool names_the_count; // the message ends "of <elements in the buffer> unwritten"
};

std::string fault_name(std::uint32_t fault)
{
    const char* names[] = {"none", "skip", "past_end", "before_start", "partial"};
    return names[fault];
}

class FaultyKernel : public Faults, public ::testing::WithParamInterface<KernelFault> {};

// Each fault, in a single buffer, and in the second of three buffers of 600
// elements (limits lowered) after the first was computed with the real
// kernel and passed: gpu::Error naming the fault, from the run of the buffer
// that has it; no frames come back.
TEST_P(FaultyKernel, FailsLoudly)
{
    dev.substitute_kernel = true;
    dev.fault = GetParam().fault;
    dev.fault_index = 517; // within a buffer: element 600 + 517 of the input when chunked
    for (std::size_t max_chunk : {std::size_t(0), std::size_t(600)}) {
        gpu::FramesLimits limits;
        limits.max_chunk = max_chunk;
        gpu::FramesKernel runner(dev, limits);
        dev.runs = 0;
        dev.fault_from_run = max_chunk ? 1 : 0; // each buffer is one run() call
        const Normals n = uniform_set(1500, 27);
        try {
            const gpu::Frames f = runner.compute(Method::branchless, n);
            ADD_FAILURE() << "fault " << GetParam().fault << " not detected with chunks of " << max_chunk << ", "
                          << f.size() << " frames returned";
        } catch (const gpu::Error& e) {
            EXPECT_FALSE(e.out_of_memory);
            std::string expected = GetParam().message;
            if (GetParam().names_the_count) expected += max_chunk ? "of 600 unwritten" : "of 1500 unwritten";
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
            EXPECT_EQ(dev.runs, max_chunk ? 2u : 1u) << "thrown after run " << dev.runs;
        }
        dev.injected++;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Kernel, FaultyKernel,
    ::testing::Values(KernelFault{1, "left output element 517 ", true},
                      KernelFault{2, "wrote outside its output range (guard word 0 after it", false},
                      KernelFault{3, "wrote outside its output range (guard word 0 before it", false},
                      KernelFault{4, "left output element 517 ", true}),
    [](const auto& info) { return fault_name(info.param.fault); });

// The accuracy run's recheck (every 65536th sample recomputed on the CPU):
// one bit flipped in what the host reads back of a rechecked sample fails the
// whole run, on the device-scoring path (the dump of sample 65536: its frame;
// the dump of sample 0: its generated vector) and on the CPU-scoring path (frame 0 of the first
// chunk). The buffers are counted in the order run_accuracy makes them; if
// that order changes, the flip lands elsewhere and these fail, not pass.
TEST_F(Faults, AccuracyRecheckFailsTheRunOnAWrongSample)
{
    AccuracyOptions o;
    o.samples = 200000;
    o.methods = {Method::continuous};
    struct Plant {
        Reduction reduction;
        std::size_t buffer, word; // device: 0 partials, 1 dumps (n[4], b1[4], b2[4]); cpu: 0 in, 1 frames
        const char* message;
    };
    const Plant plants[] = {
        // Dump 1 holds sample 65536; word 4 is its b1.x.
        {Reduction::device, 1, 12 + 4,
         "accuracy: device frame of sample 65536 (continuous) disagrees with the CPU reference"},
        {Reduction::device, 1, 0, "accuracy: the device generated ("},
        {Reduction::cpu, 1, gpu::guard_words, "accuracy: device frame disagrees with the CPU reference"},
    };
    for (const Plant& p : plants) {
        if (p.reduction == Reduction::device && !real_device().info().float64) continue;
        o.reduction = p.reduction;
        FaultyDevice d(real_device());
        // Unplanted, the run passes and rechecks samples.
        EXPECT_GT(run_accuracy(d, o).methods.at(0).verified, 0u);
        FaultyDevice planted(real_device());
        planted.flip_buffer = p.buffer;
        planted.flip_word = p.word;
        planted.flip_bit = 0;
        try {
            const AccuracyResult r = run_accuracy(planted, o);
            ADD_FAILURE() << "a wrong sample passed: rms " << r.methods.at(0).rms;
        } catch (const gpu::Error& e) {
            EXPECT_NE(std::string(e.what()).find(p.message), std::string::npos) << e.what();
        }
        dev.injected++;
    }
}

} // namespace
