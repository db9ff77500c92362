// `onb accuracy` at CI size (1e6 samples per method and generator): the
// device's figures against bounds measured on lavapipe, the CPU scoring path
// against the device one, and continuous against its targets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <map>

#include "study/accuracy.hpp"
#include "study/compare.hpp"
#include "gpu/device.hpp"
#include "test_support.hpp"
#include "vectors/random.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

using test::device;

struct Bound {
    double rms, max;
};

// Measured with `onb accuracy --samples 1e6 --method all --generator G` on
// lavapipe (seed 1; branchless-exact measured 2026-12-24, branchless's figures). The runs are deterministic, so on
// lavapipe both figures must come back within 1% on either side: a scoring bug that under-reports fails as surely as a
// method that got worse. Other drivers round differently and get the old one-sided margins (RMS +10%, largest +25%).
const std::map<Generator, std::map<Method, Bound>> measured = {
    {Generator::double_rounded,
     {{Method::branchless, {1.906e-08, 8.338e-08}},
      {Method::revised, {1.906e-08, 8.338e-08}},
      {Method::frisvad, {3.898e-06, 1.736e-03}},
      {Method::hughes_moller, {2.975e-08, 1.110e-07}},
      {Method::frisvad_max, {4.032e-06, 1.869e-03}},
      {Method::stark, {3.006e-08, 1.110e-07}},
      {Method::continuous, {2.056e-08, 1.152e-07}},
      {Method::branchless_exact, {1.906e-08, 8.338e-08}}}},
    {Generator::float_angles,
     {{Method::branchless, {2.363e-08, 1.348e-07}},
      {Method::revised, {2.363e-08, 1.348e-07}},
      {Method::frisvad, {6.235e-07, 8.357e-05}},
      {Method::hughes_moller, {3.175e-08, 1.123e-07}},
      {Method::frisvad_max, {4.104e-06, 1.953e-03}},
      {Method::stark, {3.212e-08, 1.141e-07}},
      {Method::continuous, {2.368e-08, 1.215e-07}},
      {Method::branchless_exact, {2.363e-08, 1.348e-07}}}},
    {Generator::gaussian,
     {{Method::branchless, {3.397e-08, 1.781e-07}},
      {Method::revised, {3.397e-08, 1.781e-07}},
      {Method::frisvad, {2.246e-05, 1.494e-02}},
      {Method::hughes_moller, {3.792e-08, 1.398e-07}},
      {Method::frisvad_max, {1.080e-05, 4.995e-03}},
      {Method::stark, {3.819e-08, 1.398e-07}},
      {Method::continuous, {3.358e-08, 1.781e-07}},
      {Method::branchless_exact, {3.397e-08, 1.781e-07}}}},
};

bool stable(Method m)
{
    return m != Method::frisvad && m != Method::frisvad_max;
}

class Accuracy : public ::testing::TestWithParam<Generator> {
protected:
    void TearDown() override { EXPECT_EQ(device().validation_messages(), 0u); }
};

TEST_P(Accuracy, EveryMethodWithinItsMeasuredBounds)
{
    AccuracyOptions o;
    o.samples = 1000000;
    o.generator = GetParam();
    o.methods = {all_methods.begin(), all_methods.end()};
    const AccuracyResult r = run_accuracy(device(), o); // throws if a recomputed sample disagrees
    ASSERT_EQ(r.methods.size(), all_methods.size());
    std::map<Method, MethodAccuracy> by;
    for (const auto& m : r.methods) {
        by[m.method] = m;
        const Bound b = measured.at(o.generator).at(m.method);
        // --- issue 15: two-sided where the run is deterministic.
        if (device().info().is_exact_cpu_driver()) {
            EXPECT_NEAR(m.rms, b.rms, 0.01 * b.rms) << name(m.method);
            EXPECT_NEAR(m.max_error, b.max, 0.01 * b.max) << name(m.method);
        } else {
            EXPECT_LE(m.rms, 1.10 * b.rms) << name(m.method);
            EXPECT_LE(m.max_error, 1.25 * b.max) << name(m.method);
        }
        // --- end issue 15
        EXPECT_GT(m.rms, 0.0);
        EXPECT_EQ(m.nonfinite, 0u) << name(m.method);
        if (stable(m.method)) {
            EXPECT_EQ(m.negative_det, 0u) << name(m.method);
        }
        // The fused kernel (float64) checks dozens of dumped samples; CPU
        // scoring, where the device has no float64 (SwiftShader), the first
        // frame of each 2^20 chunk.
        if (r.reduction == Reduction::device) {
            EXPECT_GT(m.verified, 10u);
        } else {
            EXPECT_EQ(m.verified, (o.samples + (1u << 20) - 1) >> 20);
        }
        // The worst input is the generator's vector at the worst index.
        EXPECT_EQ(m.worst_input, generate(o.generator, o.seed, m.worst_index)) << name(m.method);
    }
    // Frisvad's failure shows even at this size: far worse than branchless.
    EXPECT_GT(by[Method::frisvad].rms, 10 * by[Method::branchless].rms);
    EXPECT_GT(by[Method::frisvad].max_error, 100 * by[Method::branchless].max_error);
    // continuous: RMS at most 1.5x and largest at most 2x branchless's, on the same samples.
    EXPECT_LE(by[Method::continuous].rms, 1.5 * by[Method::branchless].rms);
    EXPECT_LE(by[Method::continuous].max_error, 2.0 * by[Method::branchless].max_error);
}

INSTANTIATE_TEST_SUITE_P(Generators, Accuracy,
                         ::testing::Values(Generator::double_rounded, Generator::float_angles, Generator::gaussian),
                         test::NameParam());

// The fused kernel's double-precision scoring and reduction against scoring
// on the CPU of the same vectors and the device's frames.
TEST(AccuracyReduction, DeviceAgreesWithCpuScoring)
{
    if (!device().info().float64) {
        // Said, and what can be checked: device scoring is refused with one
        // clear error, and `auto` falls back to the CPU.
        std::printf("%s has no shaderFloat64: device scoring refused, CPU scoring checked\n",
                    device().info().name.c_str());
        AccuracyOptions o;
        o.samples = 1000;
        o.methods = {Method::frisvad};
        o.reduction = Reduction::device;
        EXPECT_THROW(run_accuracy(device(), o), gpu::Error);
        o.reduction = Reduction::automatic;
        EXPECT_EQ(run_accuracy(device(), o).reduction, Reduction::cpu);
        return;
    }
    for (Method m : {Method::frisvad, Method::continuous}) {
        AccuracyOptions o;
        o.samples = (1 << 18) + 77; // not a multiple of any batch size
        o.methods = {m};
        o.reduction = Reduction::device;
        const auto dev = run_accuracy(device(), o).methods.at(0);
        o.reduction = Reduction::cpu;
        const auto cpu = run_accuracy(device(), o).methods.at(0);
        EXPECT_NEAR(dev.rms, cpu.rms, 1e-12 * cpu.rms) << name(m);
        // The device's |v| - 1 uses a series near 1 (error below e^4): the
        // largest error agrees to far better than a float ulp.
        EXPECT_NEAR(dev.max_error, cpu.max_error, 1e-9 * cpu.max_error) << name(m);
        EXPECT_EQ(dev.worst_index, cpu.worst_index) << name(m);
        EXPECT_EQ(dev.negative_det, cpu.negative_det) << name(m);
        EXPECT_EQ(dev.samples, o.samples);
    }
    EXPECT_EQ(device().validation_messages(), 0u);
}

// The fused kernel scores branchless in revised's place on exact drivers
// (shares() in onb_accuracy.comp): their frames are the same bits for every
// finite n but n.z = -0, and there their scores are equal. This is that
// claim, on the reference (lavapipe matches it bit for bit: test_device).
TEST(AccuracyKernel, RevisedIsBranchlessButAtMinusZero)
{
    const auto same = [](const glm::vec3& n) {
        const auto a = compute(Method::revised, n), b = compute(Method::branchless, n);
        return std::memcmp(&a, &b, sizeof a) == 0;
    };
    std::uint64_t differ = 0, checked = 0;
    for (Generator g : {Generator::double_rounded, Generator::float_angles, Generator::gaussian})
        for (std::uint64_t i = 0; i < 100000; ++i, ++checked) differ += !same(generate(g, 7, i));
    // Any finite bits as input: unit or not, the identity is the operations'.
    std::uint32_t x = 12345;
    for (int i = 0; i < 300000; ++i, ++checked) {
        float c[3];
        for (float& v : c) {
            x = x * 1664525u + 1013904223u;
            std::uint32_t bits = x;
            std::memcpy(&v, &bits, 4);
            if (!std::isfinite(v)) v = 0.5f;
        }
        differ += !same({c[0], c[1], c[2]});
    }
    for (float z : {0.0f, 1.0f, -1.0f, 1e-30f, -1e-30f, 0x1p-149f, -0x1p-149f}) differ += !same({0.6f, 0.8f, z});
    EXPECT_EQ(differ, 0u) << "of " << checked;
    EXPECT_FALSE(same({0.6f, 0.8f, -0.0f})); // -0: revised goes north, branchless south
    // At -0 the frames differ but mirror each other: every deviation is
    // plus or minus the other's, so the kernel may still take branchless's
    // score for revised's. Unit and non-unit x, y, and the equator's worst.
    std::uint64_t score_differs = 0;
    for (int i = 0; i < 20000; ++i) {
        const float t = float(i) * 0x1p-12f, r = i % 2 ? 1.0f : 1.0f + float(i % 7) * 1e-4f;
        const glm::vec3 n(r * std::cos(t), r * std::sin(t), -0.0f);
        const auto a = compute(Method::revised, n), b = compute(Method::branchless, n);
        score_differs += squared_error(n, a.b1, a.b2) != squared_error(n, b.b1, b.b2) ||
                         (determinant(n, a.b1, a.b2) < 0) != (determinant(n, b.b1, b.b2) < 0);
    }
    EXPECT_EQ(score_differs, 0u);
}

// The fused kernel's fast path skips the determinant of the methods its
// right_handed() names (onb_accuracy.comp says why): wherever a frame is
// orthonormal enough for the fast path (six times footnote 1's squared error
// below 1e-7), those methods' frames are right-handed, det > 0.99. Unit
// vectors of every generator, the same scaled to lengths the fast path
// admits (|n| - 1 up to 3.2e-4), and any finite bits.
TEST(AccuracyKernel, FastPathFramesOfRightHandedMethodsAreRightHanded)
{
    constexpr double fast_limit = 1e-7; // FAST_LIMIT in onb_accuracy.comp
    std::uint64_t fast = 0, wrong = 0;
    double lowest = 2;
    const auto check = [&](const glm::vec3& n) {
        for (Method m : {Method::branchless, Method::revised, Method::hughes_moller, Method::stark}) {
            const auto f = compute(m, n);
            if (!(6 * squared_error(n, f.b1, f.b2) < fast_limit)) continue;
            const double det = determinant(n, f.b1, f.b2);
            ++fast;
            wrong += !(det > 0.99);
            lowest = std::min(lowest, det);
        }
    };
    std::uint32_t x = 2024;
    const auto next = [&x] { return x = x * 1664525u + 1013904223u; };
    for (Generator g : {Generator::double_rounded, Generator::float_angles, Generator::gaussian})
        for (std::uint64_t i = 0; i < 40000; ++i) {
            const glm::vec3 n = generate(g, 11, i);
            check(n);
            check(n * (1.0f + (float(next() >> 8) * 0x1p-24f - 0.5f) * 6.4e-4f));
        }
    for (int i = 0; i < 100000; ++i) {
        float c[3];
        for (float& v : c) {
            const std::uint32_t bits = next();
            std::memcpy(&v, &bits, 4);
            if (!std::isfinite(v)) v = 0.5f;
        }
        check({c[0], c[1], c[2]});
    }
    for (float z : {0.0f, -0.0f, 1.0f, -1.0f, 0x1p-149f, -0x1p-149f}) check({0.0f, 0.0f, z});
    EXPECT_EQ(wrong, 0u) << "of " << fast << " fast-path frames; lowest det " << lowest;
    EXPECT_GT(fast, 400000u); // the unit and scaled vectors, four methods each
}

// Each (sample, method) takes the kernel's fast or exact path by its own
// frame, so a method's figures are the same bits whichever methods run with
// it (revised alone is scored as branchless too, where it is shared).
TEST(AccuracyKernel, AMethodsFiguresDoNotDependOnTheOthers)
{
    if (!device().info().float64) GTEST_SKIP() << "no shaderFloat64: the fused kernel does not run";
    for (Generator g : {Generator::double_rounded, Generator::gaussian}) {
        AccuracyOptions o;
        o.samples = 200000;
        o.generator = g;
        o.methods = {all_methods.begin(), all_methods.end()};
        const AccuracyResult all = run_accuracy(device(), o);
        for (Method m : {Method::revised, Method::branchless, Method::frisvad}) {
            o.methods = {m};
            const MethodAccuracy alone = run_accuracy(device(), o).methods.at(0);
            const auto& with = *std::find_if(all.methods.begin(), all.methods.end(),
                                             [m](const MethodAccuracy& a) { return a.method == m; });
            EXPECT_EQ(alone.rms, with.rms) << name(m) << ", " << name(g);
            EXPECT_EQ(alone.max_error, with.max_error) << name(m) << ", " << name(g);
            EXPECT_EQ(alone.worst_index, with.worst_index) << name(m) << ", " << name(g);
            EXPECT_EQ(alone.negative_det, with.negative_det) << name(m) << ", " << name(g);
        }
    }
    EXPECT_EQ(device().validation_messages(), 0u);
}

// On exact drivers the fused kernel takes two shortcuts: revised's figures are
// branchless's, and the host makes the worst samples' inputs. Neither may
// change a figure: the run without them (revised scored on its own frames,
// each worst input made on the device) gives the same bits.
TEST(AccuracyKernel, ExactDriverShortcutsChangeNoFigure)
{
    if (!device().info().float64) GTEST_SKIP() << "no shaderFloat64: the fused kernel does not run";
    if (!device().info().is_exact_cpu_driver()) GTEST_SKIP() << "the shortcuts are the exact drivers'";
    for (Generator g : {Generator::double_rounded, Generator::float_angles}) {
        AccuracyOptions o;
        o.samples = 300000;
        o.generator = g;
        const AccuracyResult with = run_accuracy(device(), o);
        o.exact_driver_shortcuts = false;
        const AccuracyResult without = run_accuracy(device(), o);
        ASSERT_EQ(with.methods.size(), without.methods.size());
        for (std::size_t i = 0; i < with.methods.size(); ++i) {
            const MethodAccuracy &a = with.methods[i], &b = without.methods[i];
            const std::string what = std::string(name(a.method)) + ", " + std::string(name(g));
            EXPECT_EQ(a.rms, b.rms) << what;
            EXPECT_EQ(a.max_error, b.max_error) << what;
            EXPECT_EQ(a.worst_index, b.worst_index) << what;
            EXPECT_EQ(std::memcmp(&a.worst_input, &b.worst_input, sizeof a.worst_input), 0) << what;
            EXPECT_EQ(a.negative_det, b.negative_det) << what;
            EXPECT_EQ(a.nonfinite, b.nonfinite) << what;
        }
    }
    EXPECT_EQ(device().validation_messages(), 0u);
}

// continuous on the stress sets made from exact coordinates: largest error
// at most 1.5e-7, on the device (bit-exact with the CPU there, see
// test_device.cpp).
TEST(Continuous, StressSetsWithinTarget)
{
    gpu::FramesKernel runner(device());
    for (const auto& set : builtin_sets(1, 1)) {
        if (set.name == "uniform" || set.name == "paper") continue;
        const gpu::Frames f = runner.compute(Method::continuous, set.normals);
        const ErrorStats s = error_stats(set.normals, f);
        EXPECT_LE(s.max_error, 1.5e-7) << set.name;
        EXPECT_EQ(s.negative_det, 0u) << set.name;
        EXPECT_EQ(s.nonfinite, 0u) << set.name;
    }
}

TEST(Generators, AreUnitAndDistinct)
{
    for (Generator g : {Generator::double_rounded, Generator::float_angles, Generator::gaussian}) {
        double mean_z = 0;
        for (std::uint64_t i = 0; i < 10000; ++i) {
            const glm::vec3 n = generate(g, 1, i);
            ASSERT_NEAR(glm::length(glm::dvec3(n)), 1.0, 4e-7) << name(g);
            mean_z += n.z;
        }
        EXPECT_NEAR(mean_z / 10000, 0.0, 0.03) << name(g); // 5 sigma
        EXPECT_NE(generate(g, 1, 5), generate(g, 2, 5));
        EXPECT_NE(generate(g, 1, 5), generate(g, 1, std::uint64_t(5) + (std::uint64_t(1) << 32)));
    }
    // The Taylor-polynomial trigonometry and log are what the generators claim.
    for (float t = 0; t < 1; t += 1.0f / 1024) {
        const glm::vec2 cs = cos_sin_turns(t);
        EXPECT_NEAR(cs.x, std::cos(2 * M_PI * t), 2e-7);
        EXPECT_NEAR(cs.y, std::sin(2 * M_PI * t), 2e-7);
    }
    for (float x = 1e-7f; x <= 1; x *= 1.37f)
        EXPECT_NEAR(log_unit(x), std::log(double(x)), 4e-7 * (1 + std::abs(std::log(x))));
}

} // namespace
