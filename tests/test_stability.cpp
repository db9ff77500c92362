// Where the methods fail (src/study/{disc,seams,bad_inputs}.hpp), CI-sized, on lavapipe (or
// ONB_TEST_DEVICE): device against CPU on the Figure 1 disc and Figure 2,
// the branchless seam law and the absence of seams for the Frisvad family,
// the bad-input table identical on device and CPU, finite frames for every
// finite unit input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "study/compare.hpp"
#include "gpu/device.hpp"
#include "test_support.hpp"
#include "gpu/frames_kernel.hpp"
#include "io/npy.hpp"
#include "study/float_ops.hpp"
#include "study/bad_inputs.hpp"
#include "study/disc.hpp"
#include "study/seams.hpp"
#include "vectors/sets.hpp"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

using namespace onb;
using namespace onb::io;
using namespace onb::study;

namespace {

using test::device;

class Stability : public ::testing::Test {
protected:
    void TearDown() override { EXPECT_EQ(device().validation_messages(), 0u) << "validation layer messages"; }
};

const std::vector<Method> every_method{all_methods.begin(), all_methods.end()};

bool lavapipe()
{
    return device().info().is_exact_cpu_driver();
}

TEST_F(Stability, DiscDeviceEqualsCpu)
{
    gpu::FramesKernel runner(device());
    const std::size_t side = 128;
    const DiscReport disc = run_disc(runner, device().info(), every_method, side);
    ASSERT_EQ(disc.methods.size(), every_method.size());
    const std::size_t points = disc_grid(side).size();
    for (const auto& d : disc.methods) {
        EXPECT_TRUE(d.pass) << name(d.method);
        EXPECT_EQ(d.agreement.beyond_tolerance, 0u) << name(d.method);
        if (lavapipe()) {
            EXPECT_EQ(d.agreement.differing, 0u) << name(d.method) << " must be bit-exact on lavapipe";
        }
        // Every disc point landed in its own cell; the rest are NaN.
        std::size_t filled = 0;
        float largest = 0;
        for (float e : d.error)
            if (!std::isnan(e)) filled++, largest = std::max(largest, e);
        EXPECT_EQ(filled, points) << name(d.method);
        EXPECT_EQ(largest, float(d.stats.max_error)) << name(d.method);
        EXPECT_EQ(d.stats.nonfinite, 0u) << name(d.method);
    }
    // The picture Figure 1 draws: Frisvad loses precision towards the
    // centre (measured 5.1e-5 at this side, 1.2e-4 at 64 and 512: a 5x
    // margin), the revised method does not (measured 3.8e-8; bound 1.2e-7,
    // about 2 float ulps of 1, the largest seen on any set).
    auto stats = [&](Method m) {
        for (const auto& d : disc.methods)
            if (d.method == m) return d.stats;
        return ErrorStats{};
    };
    EXPECT_GT(stats(Method::frisvad).max_error, 1e-5);
    EXPECT_LT(stats(Method::revised).max_error, 1.2e-7);
    EXPECT_LT(stats(Method::branchless).max_error, 1.2e-7);
}

// 1 / (1 + z) in float: float(z) is within 2^-25 of z here (ulp 2^-24 on
// [-1, -0.5]), so the ratio double / float = (1 + float(z)) / (1 + z) is
// within 2^-25 / (1 + z) of 1, and at the left end it reaches nearly 2: the
// paper's "wrong by up to a factor of 2".
TEST_F(Stability, Figure2RatioFollowsTheRoundingOfZ)
{
    const Figure2 f = run_figure2(device(), 500);
    EXPECT_TRUE(f.device_matches_cpu) << f.max_ulp << " ulp";
    if (lavapipe()) {
        EXPECT_EQ(f.max_ulp, 0u) << "lavapipe divides as IEEE: bit for bit";
    }
    double largest = 0;
    for (std::size_t i = 0; i < f.z.size(); ++i) {
        const double slack = 0x1p-25 / (1.0 + f.z[i]);
        EXPECT_LE(std::abs(f.ratio[i] - 1.0), slack * (1 + 1e-9)) << "z = -1 + " << 1 + f.z[i];
        largest = std::max(largest, f.ratio[i]);
    }
    EXPECT_GT(largest, 1.9);
}

// Branchless at n = (cos phi, sin phi, +-0): the frames of the two
// hemispheres differ by a turn of 180 deg - 2 phi about n. The frames are
// orthonormal within 1.2e-7, which moves the angle by under 1e-6 rad; 1e-5
// is the margin.
TEST_F(Stability, BranchlessEquatorTurnIs180MinusTwoPhi)
{
    gpu::FramesKernel runner(device());
    Normals north, south;
    std::vector<double> phis;
    for (int k = 0; k <= 90; ++k) {
        const double phi = std::numbers::pi / 2 * k / 90.0;
        phis.push_back(phi);
        north.push_back({float(std::cos(phi)), float(std::sin(phi)), 0.0f});
        south.push_back({float(std::cos(phi)), float(std::sin(phi)), -0.0f});
    }
    const gpu::Frames fn = runner.compute(Method::branchless, north), fs = runner.compute(Method::branchless, south);
    for (std::size_t i = 0; i < phis.size(); ++i) {
        const double phi = std::atan2(double(north[i].y), double(north[i].x));
        const double turn = turn_angle(north[i], fn[i], south[i], fs[i]);
        EXPECT_NEAR(turn, std::numbers::pi - 2 * phi, 1e-5) << "phi = " << phi;
    }
}

// The seam tests' bounds, here rather than taken from the code under test
// (src/study/seams.cpp reports its own tolerances; these are tighter).
//
// Across the equator branchless and revised turn by the seam law 180 deg -
// 2 phi plus what the southern field turns over the step of delta south,
// along a meridian. That remainder is second order in delta: on this
// 120 x 61 grid measured 9.5e-6 rad at delta = 1e-3 and 9.5e-4 at 1e-2 (9.5
// delta^2 both times; the 720-column grid of docs/stability.md, with phi
// closer to +-x, gives 57 delta^2 at 1e-3 and 45 delta^2 at 1e-2), so the
// field does not turn along the meridian to first order. The bound is about
// twice the measured figure at each delta: a seam off the law by 0.01 deg
// (1.7e-4 rad) fails at 1e-3, where the code's own check allows sqrt(2) delta.
double equator_law_bound(double delta)
{
    return 20 * delta * delta;
}
// Off the seams each field turns at most smooth_rate(n) per radian (the
// minimal-rotation bound of docs/stability.md, attained by east-west steps
// of the Frisvad family: measured ratio 1 - 1e-7 at delta = 1e-3, 1 - 1.2e-5
// at 1e-2; branchless 0.952, hughes-moller 0.910, stark 0.916). The slack
// allows float noise in the turn angles a thousand times what was seen.
constexpr double smooth_slack = 1e-4;

SeamReport small_seams(double delta = 1e-3)
{
    static gpu::FramesKernel runner(device());
    SeamOptions o;
    o.delta = delta;
    o.width = 120;
    o.height = 61; // odd: the equator is a row
    return run_seams(runner, device().info(), every_method, o);
}

const SeamMethod& row(const SeamReport& r, Method m)
{
    for (const auto& s : r.methods)
        if (s.method == m) return s;
    throw std::runtime_error("no row");
}

TEST_F(Stability, SeamPresentForBranchlessAndRevised)
{
    for (double delta : {1e-3, 1e-2}) {
        const SeamReport r = small_seams(delta);
        for (Method m : {Method::branchless, Method::revised}) {
            const SeamMethod& s = row(r, m);
            EXPECT_TRUE(s.pass) << name(m);
            // The law across the equator, to second order in delta.
            EXPECT_LE(s.equator_law_error, equator_law_bound(delta)) << name(m) << ", delta " << delta;
            // Next to +-x the seam is nearly a half turn (grid's nearest phi: 1.5 deg).
            EXPECT_GT(s.equator_max_turn, std::numbers::pi - 2 * (3.1 * std::numbers::pi / 180)) << name(m);
            // And off the equator the field is smooth: at most sqrt 2 delta
            // (the rate there, docs/stability.md).
            EXPECT_LE(s.max_off_seams, std::numbers::sqrt2 * delta * (1 + smooth_slack)) << name(m);
        }
    }
}

TEST_F(Stability, NoSeamForTheFrisvadFamily)
{
    for (double delta : {1e-3, 1e-2}) {
        const SeamReport r = small_seams(delta);
        const double cap = r.options.cap_degrees * std::numbers::pi / 180;
        for (Method m : {Method::frisvad, Method::frisvad_max, Method::continuous}) {
            const SeamMethod& s = row(r, m);
            EXPECT_TRUE(s.pass) << name(m);
            // Outside the cap around -z, never more than the minimal-rotation
            // field's own rate allows (measured ratio 1 - 1e-7: the bound is
            // sharp for east-west steps).
            EXPECT_LE(s.smooth_law_ratio, 1 + smooth_slack) << name(m);
            EXPECT_LE(s.max_outside_cap, delta / std::sin((cap - delta) / 2) * (1 + smooth_slack)) << name(m);
            // Nothing seam-like: with a 5 deg cap that bound is 23 delta, a
            // seam on the equator would be a turn of order 1 rad.
            EXPECT_LT(s.max_outside_cap, 25 * delta) << name(m);
        }
    }
}

TEST_F(Stability, SeamsPresentForHughesMollerAndStark)
{
    const SeamReport r = small_seams();
    for (Method m : {Method::hughes_moller, Method::stark}) {
        const SeamMethod& s = row(r, m);
        EXPECT_TRUE(s.pass) << name(m);
        EXPECT_GT(s.max_turn, 1.0) << name(m) << ": its seams should show";
        EXPECT_LE(s.smooth_law_ratio, 1 + smooth_slack) << name(m);
    }
}

TEST_F(Stability, SeamFramesAgreeWithCpu)
{
    const SeamReport r = small_seams();
    for (const auto& s : r.methods) {
        EXPECT_EQ(s.agreement.beyond_tolerance, 0u) << name(s.method);
        if (lavapipe()) {
            EXPECT_EQ(s.agreement.differing, 0u) << name(s.method);
        }
    }
}

TEST_F(Stability, BadInputsIdenticalOnDeviceAndCpu)
{
    gpu::FramesKernel runner(device());
    const BadInputReport r = run_bad_inputs(runner, device(), every_method, std::size_t(1) << 16);
    EXPECT_TRUE(r.pass);
    EXPECT_TRUE(r.device_matches_cpu);
    for (const auto& row : r.rows) {
        EXPECT_TRUE(row.agrees) << row.input_class << ", " << name(row.method);
        if (!lavapipe()) continue;
        // Bit for bit, but a NaN's sign: x86 makes the default NaN negative,
        // and which operand's NaN propagates differs between the two compilers.
        EXPECT_EQ(row.differing_bits, row.nan_payload_only) << row.input_class << ", " << name(row.method);
        EXPECT_EQ(row.nan_payload_only, row.nan_sign_only) << row.input_class << ", " << name(row.method);
    }
    if (device().info().is_lavapipe()) {
        // What docs/bad-inputs.md states about lavapipe: denormals kept, as on the CPU.
        EXPECT_TRUE(r.denormals.matches_cpu) << r.denormals.summary();
        EXPECT_TRUE(r.denormals.inputs_preserved && r.denormals.results_preserved) << r.denormals.summary();
    }
    if (device().info().is_swiftshader()) {
        // Measured (docs/drivers.md): SwiftShader flushes denormal operands
        // and results, so the rows above were held to the CPU reference run
        // with FTZ and DAZ, bit for bit.
        EXPECT_FALSE(r.denormals.inputs_preserved || r.denormals.results_preserved) << r.denormals.summary();
        EXPECT_TRUE(r.cpu_flushed);
    }
}

TEST_F(Stability, FiniteUnitInputsGiveFiniteFrames)
{
    gpu::FramesKernel runner(device());
    const BadInputReport r = run_bad_inputs(runner, device(), every_method, std::size_t(1) << 18);
    EXPECT_EQ(r.unit_nonfinite_frames, 0u);
    EXPECT_EQ(r.unit_inputs_checked, every_method.size() << 18);
    std::size_t unit_rows = 0;
    for (const auto& row : r.rows) {
        if (!row.finite_unit) continue;
        unit_rows++;
        EXPECT_EQ(row.finite_frames, row.count) << row.input_class << ", " << name(row.method);
        EXPECT_EQ(row.right_handed, row.count) << row.input_class << ", " << name(row.method);
    }
    EXPECT_EQ(unit_rows, 3 * every_method.size()); // unit, +-0 components, denormal component
}

#if defined(__SSE2__)
// Drivers that flush denormals (most GPUs by default; lavapipe does not) must
// still give finite right-handed frames for finite unit input: simulated on
// the CPU with x86's flush-to-zero and denormals-are-zero modes.
TEST(FlushToZero, FiniteUnitInputsStayFiniteWhenDenormalsFlush)
{
    std::vector<InputClass> unit;
    for (auto& c : bad_input_classes())
        if (c.finite_unit) unit.push_back(c);
    unit.push_back({"random", "", uniform_set(1 << 16, 5), true});
    const unsigned saved = _mm_getcsr();
    _mm_setcsr(saved | 0x8040u); // FTZ (bit 15) | DAZ (bit 6)
    std::vector<std::pair<std::string, gpu::Frames>> frames;
    for (const auto& c : unit)
        for (Method m : all_methods)
            frames.emplace_back(c.name + ", " + std::string(name(m)), reference_frames(m, c.normals));
    volatile float one = 1.0f;                        // not folded: a real multiply under the FTZ/DAZ mode
    const float flushed = unit[2].normals[0].x * one; // a denormal operand, read as zero
    _mm_setcsr(saved);
    ASSERT_EQ(flushed, 0.0f) << "the FTZ/DAZ mode did not take effect";
    std::size_t k = 0;
    for (const auto& c : unit)
        for (std::size_t mi = 0; mi < all_methods.size(); ++mi, ++k) {
            const gpu::Frames& f = frames[k].second;
            for (std::size_t i = 0; i < f.size(); ++i) {
                ASSERT_TRUE(all_finite(f[i].b1) && all_finite(f[i].b2)) << frames[k].first << " #" << i;
                EXPECT_GT(determinant(c.normals[i], f[i].b1, f[i].b2), 0.5) << frames[k].first << " #" << i;
            }
        }
}
#endif

// The angle measure itself: exact for known rotations, at 0 and near pi.
TEST(TurnAngle, MeasuresKnownRotations)
{
    const glm::vec3 n(0, 0, 1);
    for (double a : {0.0, 1e-6, 1e-3, 1.0, 3.0, std::numbers::pi}) {
        const Basis<float> f{{1, 0, 0}, {0, 1, 0}};
        const Basis<float> g{{float(std::cos(a)), float(std::sin(a)), 0}, {float(-std::sin(a)), float(std::cos(a)), 0}};
        EXPECT_NEAR(turn_angle(n, f, n, g), a, 1e-7) << a;
    }
}

TEST(Npy, HeaderIsAlignedAndDescribesTheShape)
{
    const std::string npy = npy_float32({2, 3}, {1, 2, 3, 4, 5, 6});
    ASSERT_GT(npy.size(), 10u);
    EXPECT_EQ(npy.substr(0, 6), "\x93NUMPY");
    const std::size_t header = std::size_t(std::uint8_t(npy[8])) | std::size_t(std::uint8_t(npy[9])) << 8;
    EXPECT_EQ((10 + header) % 64, 0u);
    EXPECT_NE(npy.find("'shape': (2, 3)"), std::string::npos);
    EXPECT_EQ(npy.size(), 10 + header + 6 * 4);
}

} // namespace
