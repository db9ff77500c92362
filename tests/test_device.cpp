// The device against the reference, on lavapipe (or ONB_TEST_DEVICE), with
// the validation layer on when ONB_TEST_VALIDATION is set.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "study/compare.hpp"
#include "gpu/device.hpp"
#include "test_support.hpp"
#include "gpu/frames_kernel.hpp"
#include "gpu/kernels.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

using test::device;

// Every test ends with the validation layer silent.
class Device : public ::testing::Test {
protected:
    void TearDown() override { EXPECT_EQ(device().validation_messages(), 0u) << "validation layer messages"; }
};

TEST_F(Device, IsTheExpectedDriver)
{
    const auto& info = device().info();
    const char* chosen = std::getenv("ONB_TEST_DEVICE");
    if (!chosen || std::strcmp(chosen, "lavapipe") == 0) {
        EXPECT_TRUE(info.is_lavapipe()) << info.name;
    } else if (std::strcmp(chosen, "swiftshader") == 0) {
        // Measured (docs/drivers.md): no float64, no int64, subgroups of 4.
        EXPECT_TRUE(info.is_swiftshader()) << info.name;
        EXPECT_FALSE(info.float64);
        std::printf("SwiftShader: shaderFloat64 %s, shaderInt64 %s: the double-precision scorer runs on the CPU\n",
                    info.float64 ? "yes" : "no", info.int64 ? "yes" : "no");
    }
    EXPECT_TRUE(info.is_exact_cpu_driver() || chosen) << info.name;
    EXPECT_GT(info.timestamp_period_ns, 0.0);
    EXPECT_GT(info.max_group_count_x, 0u);
    EXPECT_GE(info.max_local_size_x, 128u); // Vulkan's minimum for both limits
}

class DeviceMethod : public Device, public ::testing::WithParamInterface<Method> {};

// Bit for bit on lavapipe for the division-only methods, within the Vulkan
// bound for the inversesqrt ones, on every built-in set.
TEST_P(DeviceMethod, AgreesWithReferenceOnEveryBuiltinSet)
{
    const Method m = GetParam();
    gpu::FramesKernel runner(device());
    const ToleranceMode mode = tolerance_mode(device().info());
    for (const auto& set : builtin_sets(1 << 16, 11)) {
        const gpu::Frames frames = runner.compute(m, set.normals);
        const Agreement a = compare(m, set.normals, frames, mode);
        EXPECT_EQ(a.beyond_tolerance, 0u) << name(m) << " on " << set.name << ", first at " << a.first_beyond;
        if (bit_exact_required(mode)) {
            EXPECT_EQ(a.differing, 0u) << name(m) << " on " << set.name << ": max ulp " << a.max_ulp;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Methods, DeviceMethod, ::testing::ValuesIn(all_methods), test::NameParam());

// Duff et al. 2017, Section 2, on the device.
TEST_F(Device, PaperFailuresReproduce)
{
    gpu::FramesKernel runner(device());
    const Normals p = paper_set();
    const gpu::Frames f = runner.compute(Method::frisvad, p);
    EXPECT_NEAR(frame_error(p[0], f[0].b1, f[0].b2), 0.29, 0.01);
    EXPECT_LT(determinant(p[1], f[1].b1, f[1].b2), 0.0);
    const gpu::Frames g = runner.compute(Method::branchless, p);
    for (int i = 0; i < 2; ++i) {
        EXPECT_LT(frame_error(p[i], g[i].b1, g[i].b2), 1.5e-7);
        EXPECT_GT(determinant(p[i], g[i].b1, g[i].b2), 0.0);
    }
}

// Counts of 0, 1, a prime, not a multiple of the workgroup, and more than one
// buffer and one dispatch hold (limits lowered so the split happens at small
// sizes): all correct, all written.
TEST_F(Device, AnyCountSplitsIntoBuffersAndDispatches)
{
    gpu::FramesLimits limits;
    limits.local_size = 32;
    limits.max_chunk = 1000;
    limits.max_groups = 7;
    gpu::FramesKernel runner(device(), limits);
    for (std::size_t count : {0u, 1u, 31u, 997u, 1000u, 1001u, 4099u}) {
        const Normals n = uniform_set(count, 3);
        const gpu::Frames f = runner.compute(Method::branchless, n);
        ASSERT_EQ(f.size(), count);
        EXPECT_EQ(compare(Method::branchless, n, f, ToleranceMode::bit_exact).differing, 0u);
        EXPECT_EQ(runner.stats().chunks, (count + 999) / 1000);
        // 1000 elements = 32 groups of 32 = 5 dispatches of at most 7 groups.
        if (count == 4099) {
            EXPECT_EQ(runner.stats().dispatches, 4u * 5u + 1u);
        }
    }
}

// bufferDeviceAddress (lavapipe has it): every buffer then has its own
// non-zero address, aligned for the vec4 buffer references of
// onb_bench_bda.comp; without it, asking is an error, not a zero.
TEST_F(Device, BuffersHaveDeviceAddressesWhereSupported)
{
    const bool lavapipe = !std::getenv("ONB_TEST_DEVICE");
    if (lavapipe) {
        EXPECT_TRUE(device().info().buffer_device_address);
    }
    auto a = device().make_buffer(4096), b = device().make_buffer(4096);
    if (!device().info().buffer_device_address) {
        EXPECT_THROW(a->device_address(), gpu::Error);
        return;
    }
    EXPECT_NE(a->device_address(), 0u);
    EXPECT_NE(a->device_address(), b->device_address());
    EXPECT_EQ(a->device_address() % 16, 0u);
}

// Features beyond compute are the caller's to ask for (DeviceOptions, as
// vk-bootstrap's selectors): a device opened without Offscreen::needs cannot
// draw, one opened with them can. (Planted: enabling them always, as
// device.cpp once did for graphics.cpp, fails the first expectation.)
TEST_F(Device, GraphicsFeaturesAreEnabledOnlyWhenAsked)
{
    const char* sel = std::getenv("ONB_TEST_DEVICE");
    const auto plain = gpu::Device::open(gpu::DeviceOptions{sel ? sel : ""});
    try {
        gpu::Offscreen::create(*plain, 4, 4, 1);
        ADD_FAILURE() << "a device opened without Offscreen::needs can draw";
    } catch (const gpu::Error& e) {
        EXPECT_NE(std::string(e.what()).find("require Offscreen::needs"), std::string::npos) << e.what();
    }
    const auto drawing = gpu::Device::open(gpu::DeviceOptions{sel ? sel : "", false, gpu::Offscreen::needs});
    EXPECT_NO_THROW(gpu::Offscreen::create(*drawing, 4, 4, 1));
}

// onb_bench_bda.comp's copy kernel through addresses in push constants
// (under the validation layer when ONB_TEST_VALIDATION=1): every frame is its
// normal twice, bit for bit, and the poisoned word past the end is untouched.
TEST_F(Device, AddressedCopyKernelStoresItsInput)
{
    if (!device().info().buffer_device_address) GTEST_SKIP() << "no bufferDeviceAddress";
    const std::size_t n = 1024; // 256 invocations of 4 elements
    const Normals normals = uniform_set(n, 5);
    std::vector<float> in(3 * n);
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) in[3 * i + c] = normals[i][c];
    auto src = device().make_buffer(in.size() * 4), dst = device().make_buffer(6 * n * 4 + 16);
    src->write(in.data(), in.size() * 4);
    const std::vector<std::uint32_t> poison(6 * n + 4, gpu::poison_word);
    dst->write(poison.data(), poison.size() * 4);
    const gpu::SpecConstant c[] = {{0, 64}, {1, 0}, {3, 1}};
    const gpu::BenchBdaKernel k(device(), c);
    const std::uint64_t s = src->device_address(), d = dst->device_address();
    const gpu::Dispatch dispatch = k.dispatch(
        {}, {0, std::uint32_t(n), std::uint32_t(s), std::uint32_t(s >> 32), std::uint32_t(d), std::uint32_t(d >> 32)},
        4);
    device().run({&dispatch, 1});
    std::vector<float> out(6 * n + 4);
    dst->read(out.data(), out.size() * 4);
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (int j = 0; j < 6; ++j) bad += std::memcmp(&out[6 * i + j], &in[3 * i + j % 3], 4) != 0;
    EXPECT_EQ(bad, 0u);
    std::uint32_t past;
    std::memcpy(&past, &out[6 * n], 4);
    EXPECT_EQ(past, gpu::poison_word);
}

} // namespace

namespace {
// gpu/kernels.hpp: a kernel takes exactly its number of buffers; more or
// fewer does not compile (planted: without Buffers' requires-clause, the
// first assertion fails).
static_assert(!std::is_constructible_v<gpu::Buffers<2>, gpu::Buffer*>);
static_assert(!std::is_constructible_v<gpu::Buffers<2>, gpu::Buffer*, gpu::Buffer*, gpu::Buffer*>);
static_assert(std::is_constructible_v<gpu::Buffers<2>, gpu::Buffer*, gpu::Buffer*>);
static_assert(std::is_default_constructible_v<gpu::Buffers<0>>);
// Push blocks are the shaders' sizes (onb_accuracy.comp's Job: 6 words, onb_render_view.glsl's View: 17).
static_assert(sizeof(gpu::AccuracyPush) == 24 && sizeof(gpu::RenderPush) == 68 && sizeof(gpu::BenchBdaPush) == 24);
} // namespace
