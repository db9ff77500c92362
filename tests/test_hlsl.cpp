// onb.hlsl against onb.glsl and the reference, on lavapipe (or
// ONB_TEST_DEVICE): the HLSL frames kernel (shaders/kernels/onb_frames.comp.hlsl,
// compiled by glslang's HLSL front end) is held to the same checks as the
// GLSL one, and on lavapipe to the GLSL kernel's own bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <fstream>
#include <iterator>

#include "gpu/device.hpp"
#include "gpu/frames_kernel.hpp"
#include "gpu/spirv.hpp"
#include "onb/tangent.hpp"
#include "study/bad_inputs.hpp"
#include "study/compare.hpp"
#include "tangent_golden.hpp"
#include "test_support.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

using test::device;

class Hlsl : public ::testing::Test {
protected:
    void TearDown() override { EXPECT_EQ(device().validation_messages(), 0u) << "validation layer messages"; }
};

class HlslMethod : public Hlsl, public ::testing::WithParamInterface<Method> {};

std::uint32_t bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

// Components of `a` and `b` whose bits differ; with `ignore_nan_sign`, a NaN
// against a NaN that differs only in its sign bit counts as equal.
std::size_t differing_components(const gpu::Frames& a, const gpu::Frames& b, bool ignore_nan_sign)
{
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const float* x = &a[i].b1.x;
        const float* y = &b[i].b1.x;
        for (int k = 0; k < 6; ++k) {
            std::uint32_t u = bits(x[k]), v = bits(y[k]);
            if (ignore_nan_sign && x[k] != x[k] && y[k] != y[k]) {
                u &= 0x7fffffffu;
                v &= 0x7fffffffu;
            }
            n += u != v;
        }
    }
    return n;
}

// The same bound as onb_frames.comp's check (test_device.cpp), and on
// lavapipe 0 ULP for every method: the two kernels make the same SPIR-V
// arithmetic (GLSL.std.450 InverseSqrt for both rsqrt and inversesqrt), so
// even the inversesqrt methods give the GLSL kernel's bits.
TEST_P(HlslMethod, AgreesWithReferenceAndGlslOnEveryBuiltinSet)
{
    const Method m = GetParam();
    gpu::FramesKernel glsl(device(), {}, gpu::Language::glsl);
    gpu::FramesKernel hlsl(device(), {}, gpu::Language::hlsl);
    const ToleranceMode mode = tolerance_mode(device().info());
    for (const auto& set : builtin_sets(1 << 16, 11)) {
        const gpu::Frames h = hlsl.compute(m, set.normals);
        const Agreement a = compare(m, set.normals, h, mode);
        EXPECT_EQ(a.beyond_tolerance, 0u) << name(m) << " on " << set.name << ", first at " << a.first_beyond;
        if (bit_exact_required(mode)) {
            EXPECT_EQ(a.differing, 0u) << name(m) << " on " << set.name << ": max ulp " << a.max_ulp;
        }
        if (device().info().is_exact_cpu_driver()) {
            EXPECT_EQ(differing_components(h, glsl.compute(m, set.normals), false), 0u)
                << name(m) << " on " << set.name << ": HLSL and GLSL kernels differ";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Methods, HlslMethod, ::testing::ValuesIn(all_methods), test::NameParam());

// +-0 through the HLSL kernel: onb_branchless reads the sign bit of n.z
// (asuint), so z = -0 is south; onb_revised's `n.z < 0` sends it north.
// Expected frames from the README's table.
TEST_F(Hlsl, SignedZeroPicksTheHemisphereLikeGlsl)
{
    gpu::FramesKernel hlsl(device(), {}, gpu::Language::hlsl);
    const Normals n = {{1, 0, 0.0f}, {1, 0, -0.0f}};
    const gpu::Frames b = hlsl.compute(Method::branchless, n);
    const gpu::Frames r = hlsl.compute(Method::revised, n);
    EXPECT_EQ(b[0].b1, glm::vec3(0, 0, -1));
    EXPECT_EQ(b[0].b2, glm::vec3(0, 1, 0));
    EXPECT_EQ(b[1].b1, glm::vec3(0, 0, 1)); // -0: the southern frame
    EXPECT_EQ(b[1].b2, glm::vec3(0, -1, 0));
    EXPECT_EQ(r[1].b1, glm::vec3(0, 0, -1)); // -0: north, as +0
    EXPECT_EQ(r[1].b2, glm::vec3(0, 1, 0));
    // The signs of the zero components too (== above does not see them).
    EXPECT_EQ(bits(b[0].b1.y), 0x80000000u);
    EXPECT_EQ(bits(b[1].b1.y), 0x80000000u);
    EXPECT_EQ(differing_components(b, reference_frames(Method::branchless, n), false), 0u);
    EXPECT_EQ(differing_components(r, reference_frames(Method::revised, n), false), 0u);
}

// The bad-input table (docs/bad-inputs.md) is the same whichever language
// computed it: every count, error and first frame, NaN sign bits aside.
TEST_F(Hlsl, BadInputTableIsTheSameForBothLanguages)
{
    const std::vector<Method> every_method(all_methods.begin(), all_methods.end());
    gpu::FramesKernel glsl_runner(device(), {}, gpu::Language::glsl);
    gpu::FramesKernel hlsl_runner(device(), {}, gpu::Language::hlsl);
    const BadInputReport g = run_bad_inputs(glsl_runner, device(), every_method, std::size_t(1) << 14);
    const BadInputReport h = run_bad_inputs(hlsl_runner, device(), every_method, std::size_t(1) << 14);
    ASSERT_EQ(g.rows.size(), h.rows.size());
    ASSERT_GT(g.rows.size(), 0u);
    for (std::size_t i = 0; i < g.rows.size(); ++i) {
        const BadInputRow& a = g.rows[i];
        const BadInputRow& b = h.rows[i];
        const std::string where = a.input_class + " / " + std::string(name(a.method));
        EXPECT_EQ(a.input_class, b.input_class);
        EXPECT_EQ(a.method, b.method);
        EXPECT_EQ(a.finite_frames, b.finite_frames) << where;
        EXPECT_EQ(a.right_handed, b.right_handed) << where;
        EXPECT_EQ(a.left_handed, b.left_handed) << where;
        EXPECT_EQ(a.degenerate, b.degenerate) << where;
        EXPECT_EQ(a.undefined_handedness, b.undefined_handedness) << where;
        EXPECT_EQ(a.differing_bits, b.differing_bits) << where;
        EXPECT_EQ(a.nan_payload_only, b.nan_payload_only) << where;
        EXPECT_EQ(a.beyond_tolerance, b.beyond_tolerance) << where;
        EXPECT_EQ(a.agrees, b.agrees) << where;
        EXPECT_TRUE(bits(float(a.max_error)) == bits(float(b.max_error)) ||
                    (a.max_error != a.max_error && b.max_error != b.max_error))
            << where << ": " << a.max_error << " against " << b.max_error;
        EXPECT_EQ(differing_components({a.first_frame}, {b.first_frame}, true), 0u) << where;
    }
    EXPECT_EQ(g.unit_nonfinite_frames, h.unit_nonfinite_frames);
    EXPECT_EQ(g.pass, h.pass);
    EXPECT_TRUE(h.pass);
    // The table as docs/bad-inputs.md prints it, with NaN's sign dropped.
    auto unsigned_nan = [](std::string s) {
        for (std::size_t p; (p = s.find("-nan")) != std::string::npos;) s.erase(p, 1);
        return s;
    };
    EXPECT_EQ(unsigned_nan(bad_inputs_markdown(device().info(), g)),
              unsigned_nan(bad_inputs_markdown(device().info(), h)));
}

// Every bad input, frame by frame: the HLSL kernel gives the GLSL kernel's
// bits on lavapipe, NaN sign bits aside.
TEST_F(Hlsl, BadInputFramesMatchGlslBitForBit)
{
    if (!device().info().is_exact_cpu_driver())
        GTEST_SKIP() << "kernel twins are bit-exact on lavapipe and SwiftShader";
    gpu::FramesKernel glsl(device(), {}, gpu::Language::glsl);
    gpu::FramesKernel hlsl(device(), {}, gpu::Language::hlsl);
    for (const auto& cls : study::bad_input_classes())
        for (Method m : all_methods)
            EXPECT_EQ(differing_components(hlsl.compute(m, cls.normals), glsl.compute(m, cls.normals), true), 0u)
                << cls.name << " / " << name(m);
}

// HLSL cannot specialize [numthreads]: the runner reads the HLSL kernel's
// workgroup size from the module and ignores FramesLimits::local_size, and
// still covers any count over several buffers and dispatches.
TEST_F(Hlsl, WorkgroupSizeComesFromTheModule)
{
    EXPECT_EQ(gpu::spirv_local_size_x(gpu::spirv::onb_frames_comp_hlsl), 64u); // [numthreads(64, 1, 1)]
    const std::uint32_t not_spirv[] = {1, 2, 3, 4, 5, 6};
    EXPECT_EQ(gpu::spirv_local_size_x(not_spirv), 0u);
    EXPECT_EQ(gpu::spirv_local_size_x({}), 0u);
    gpu::FramesLimits limits;
    limits.local_size = 32;
    limits.max_chunk = 1000;
    limits.max_groups = 3;
    gpu::FramesKernel glsl(device(), limits, gpu::Language::glsl);
    gpu::FramesKernel hlsl(device(), limits, gpu::Language::hlsl);
    EXPECT_EQ(glsl.local_size(), 32u);
    EXPECT_EQ(hlsl.local_size(), 64u);
    EXPECT_EQ(hlsl.language(), gpu::Language::hlsl);
    for (std::size_t count : {0u, 1u, 63u, 65u, 997u, 1000u, 4099u}) {
        const Normals n = uniform_set(count, 5);
        const gpu::Frames f = hlsl.compute(Method::continuous, n); // poison and guard checked inside
        ASSERT_EQ(f.size(), count);
        EXPECT_EQ(compare(Method::continuous, n, f, ToleranceMode::bit_exact).differing, 0u);
        // 1000 elements = 16 groups of 64 = 6 dispatches of at most 3 groups.
        if (count == 4099) {
            EXPECT_EQ(hlsl.stats().dispatches, 4u * 6u + 1u);
        }
    }
}

std::vector<std::uint32_t> read_spirv(const char* path)
{
    std::ifstream f(path, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(f)), {});
    if (bytes.empty() || bytes.size() % 4) throw std::runtime_error(std::string(path) + ": missing or not SPIR-V");
    std::vector<std::uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    return words;
}

// One element of tests/tangent_twin.comp(.hlsl): a 32-bit word p, a 64-bit
// word q and a frame f to pack.
struct TwinInput {
    std::uint32_t p = 0;
    std::uint64_t q = 0;
    TangentFrame f{};
};
constexpr std::size_t twin_in_words = 10, twin_out_words = 35;

// The kernel at `spirv_path` with reference `m` over `in`: 35 words each (the
// kernel's header lists them), poison where it wrote nothing.
std::vector<std::uint32_t> run_tangent_twin(const char* spirv_path, Method m, const std::vector<TwinInput>& in)
{
    std::vector<std::uint32_t> words;
    words.reserve(in.size() * twin_in_words);
    for (const TwinInput& e : in) {
        words.insert(words.end(), {e.p, std::uint32_t(e.q), std::uint32_t(e.q >> 32)});
        for (const float* f = &e.f.n.x; f != &e.f.n.x + 7; ++f) words.push_back(bits(*f));
    }
    const gpu::SpecConstant reference{1, std::uint32_t(int(m))};
    auto kernel = device().make_kernel(read_spirv(spirv_path), 2, sizeof(std::uint32_t), {&reference, 1});
    auto input = device().make_buffer(words.size() * 4);
    auto out = device().make_buffer(in.size() * twin_out_words * 4);
    input->write(words.data(), words.size() * 4);
    std::vector<std::uint32_t> host(in.size() * twin_out_words, gpu::poison_word);
    out->write(host.data(), host.size() * 4);
    gpu::Dispatch d{
        kernel.get(), {input.get(), out.get()}, {std::uint32_t(in.size())}, std::uint32_t((in.size() + 63) / 64)};
    device().run({&d, 1});
    out->read(host.data(), host.size() * 4);
    return host;
}

// What the C++ twin (onb/tangent.hpp) says the kernel writes for `e`.
std::array<std::uint32_t, twin_out_words> twin_expected(Method m, const TwinInput& e)
{
    std::array<std::uint32_t, twin_out_words> o{};
    const auto put = [&](std::size_t at, const float* v, int count) {
        for (int k = 0; k < count; ++k) o[at + k] = bits(v[k]);
    };
    const TangentFrame u = unpack_tangent_frame(m, tangent_bits32, e.p);
    const TangentFrame u64 = unpack_tangent_frame(m, tangent_bits64, e.q);
    put(0, &u.n.x, 7);
    o[7] = std::uint32_t(pack_tangent_frame(m, tangent_bits32, e.f.n, e.f.t, e.f.w));
    const std::uint64_t p64 = pack_tangent_frame(m, tangent_bits64, e.f.n, e.f.t, e.f.w);
    o[8] = std::uint32_t(p64);
    o[9] = std::uint32_t(p64 >> 32);
    put(10, &u64.n.x, 7);
    const glm::mat3 t32 = tbn(u), t64 = tbn(u64);
    put(17, &t32[0][0], 9);
    put(26, &t64[0][0], 9);
    return o;
}

// onb_tangent.hlsl, the twin of onb_tangent.glsl: on lavapipe the same bits
// as the GLSL include and as the C++ twin for every entry point (pack, unpack,
// their 64-bit forms, unpack_tbn and unpack_tbn64, all 9 entries) and every
// reference, over 2^14 scattered words each, the edge words, and frames
// perturbed from the unpacked ones (non-unit, not perpendicular, w flipped).
TEST_F(Hlsl, TangentTwinGivesTheGlslAndCppBitsForEveryReference)
{
    if (!device().info().is_exact_cpu_driver()) GTEST_SKIP() << "bit for bit on lavapipe and SwiftShader";
    for (const Method m : all_methods) {
        std::vector<TwinInput> in;
        std::uint32_t x = 12345 + std::uint32_t(m);
        for (const std::uint32_t edge : {0u, 0xffffffffu, 0x3ffu, 0x80000000u, 0x7fffffffu, 0x000ffc00u})
            in.push_back({edge, 0, {}});
        while (in.size() < (1u << 14)) {
            x ^= x << 13, x ^= x >> 17, x ^= x << 5;
            in.push_back({x, 0, {}});
        }
        for (TwinInput& e : in) {
            const TangentFrame u = unpack_tangent_frame(m, tangent_bits32, e.p);
            e.q = (std::uint64_t(e.p) << 32) | std::uint32_t(e.p * 2654435761u);
            e.f = {u.n * 1.5f + glm::vec3(1e-3f, 0.0f, -2e-3f), u.t + u.n * 0.25f, -u.w};
        }
        const auto g = run_tangent_twin(ONB_TANGENT_TWIN_GLSL, m, in);
        const auto h = run_tangent_twin(ONB_TANGENT_TWIN_HLSL, m, in);
        std::size_t differ = 0, unwritten = 0, cpu_differ[twin_out_words] = {};
        for (std::size_t i = 0; i < g.size(); ++i) {
            differ += g[i] != h[i];
            unwritten += h[i] == gpu::poison_word;
        }
        for (std::size_t i = 0; i < in.size(); ++i) {
            const auto want = twin_expected(m, in[i]);
            for (std::size_t k = 0; k < twin_out_words; ++k) cpu_differ[k] += want[k] != h[twin_out_words * i + k];
        }
        SCOPED_TRACE(std::string(name(m)));
        EXPECT_EQ(unwritten, 0u);
        EXPECT_EQ(differ, 0u) << "of " << g.size() << " words, HLSL against GLSL";
        for (std::size_t k = 0; k < twin_out_words; ++k)
            EXPECT_EQ(cpu_differ[k], 0u) << "output word " << k << ", HLSL against C++";
    }
}

// Both shader twins give the golden words and decoded bits of
// tests/data/tangent_golden.txt for every layout and reference: bit for bit
// where the device tests ask for it (on lavapipe and SwiftShader), else within
// their tolerance.
TEST_F(Hlsl, TangentTwinsGiveTheGoldenBits)
{
    const test::GoldenTable table = test::read_golden();
    const bool exact = tolerance_mode(device().info()) == ToleranceMode::bit_exact;
    std::size_t checked = 0;
    for (const Method m : all_methods) {
        std::vector<const test::GoldenLine*> lines;
        std::vector<TwinInput> in;
        for (const auto& g : table.lines) {
            if (g.reference != m) continue;
            lines.push_back(&g);
            TwinInput e;
            if (g.pack)
                e.f = g.frame;
            else if (g.layout == 32)
                e.p = std::uint32_t(g.word);
            else
                e.q = g.word;
            in.push_back(e);
        }
        // The golden words freeze the references they were made with; a
        // method added later (branchless-exact) has none yet.
        if (in.empty()) continue;
        for (const char* spirv : {ONB_TANGENT_TWIN_GLSL, ONB_TANGENT_TWIN_HLSL}) {
            const auto out = run_tangent_twin(spirv, m, in);
            for (std::size_t i = 0; i < lines.size(); ++i, ++checked) {
                const test::GoldenLine& g = *lines[i];
                SCOPED_TRACE(std::string(spirv) + ", tangent_golden.txt:" + std::to_string(g.line));
                const std::uint32_t* o = &out[twin_out_words * i];
                const TangentBits l = g.layout == 64 ? tangent_bits64 : tangent_bits32;
                if (g.pack) {
                    const std::uint64_t word = g.layout == 64 ? o[8] | (std::uint64_t(o[9]) << 32) : o[7];
                    EXPECT_TRUE(exact ? word == g.word : test::within_one_angle_code(word, g.word, l));
                } else {
                    TangentFrame f;
                    std::memcpy(&f.n.x, o + (g.layout == 64 ? 10 : 0), 7 * 4);
                    EXPECT_TRUE(exact ? test::same_bits(f, g.frame) : test::within_unpack_tolerance(f, g.frame))
                        << "decoded " << test::golden_spelling(f);
                }
            }
        }
    }
    EXPECT_GE(checked, 600u);
}

TEST(Language, NamesRoundTrip)
{
    for (gpu::Language l : gpu::all_languages) EXPECT_EQ(gpu::parse_language(name(l)), l);
    EXPECT_EQ(gpu::parse_language("HLSL"), std::nullopt);
    EXPECT_EQ(gpu::parse_language("all"), std::nullopt);
}

} // namespace
