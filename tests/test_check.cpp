// onb check's failure path: compare() in 0-ULP mode counts every bit, the
// sign of zero included (NaN's sign and payload are the one documented
// exception); a device that disagrees gets its rows marked FAIL, the verdict
// line names how many, and the exit status is 1.
//
// The device side runs through the real pipeline (FramesKernel on lavapipe,
// run_check, print_check, print_verdict: the functions `onb check` calls)
// with tests/faulty_frames.comp planting the error, rather than through a
// fault-injection switch in the onb binary: the shipped program has no test
// hook, and what `onb check` adds to these functions is `return
// print_verdict(...)`.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <sstream>

#include "faulty_device.hpp"
#include "gpu/frames_kernel.hpp"
#include "study/check.hpp"
#include "study/tolerance.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

std::uint32_t bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

float with_bits(std::uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

// The first (frame, component) of `f` that is a zero, from frame `from` on.
std::pair<std::size_t, int> first_zero(const gpu::Frames& f, std::size_t from)
{
    for (std::size_t i = from; i < f.size(); ++i)
        for (int c = 0; c < 6; ++c)
            if ((&f[i].b1.x)[c] == 0.0f) return {i, c};
    return {f.size(), 0};
}

// A planted -0 for +0 (or +0 for -0): beyond tolerance in 0-ULP mode for
// every method, the inversesqrt ones too; within the bound in Vulkan-rules
// mode, where a difference of 0 is within any bound.
TEST(Compare, SignOfZeroIsAMismatchInZeroUlpMode)
{
    const Normals n = axes_set();
    for (Method m : all_methods) {
        gpu::Frames f = reference_frames(m, n);
        const auto [i, c] = first_zero(f, 3);
        ASSERT_LT(i, f.size()) << name(m);
        float& z = (&f[i].b1.x)[c];
        z = -z;
        const Agreement exact = compare(m, n, f, ToleranceMode::bit_exact);
        EXPECT_EQ(exact.differing, 1u) << name(m);
        EXPECT_EQ(exact.max_ulp, 1u) << name(m);
        EXPECT_EQ(exact.beyond_tolerance, 1u) << name(m) << ": a sign flip of zero passed as bit-exact";
        EXPECT_EQ(exact.first_beyond, i) << name(m);
        // An exact form owes its bits under the Vulkan rules too.
        EXPECT_EQ(compare(m, n, f, ToleranceMode::vulkan_rules).beyond_tolerance, info(m).exact_form ? 1u : 0u)
            << name(m);
    }
}

// NaN against NaN agrees whatever the sign and payload (x86 makes the
// default NaN negative; which operand's NaN propagates differs between
// compilers); NaN against a number does not.
// Off the exact drivers the table's header names the bounds the comparison
// uses (it once said "16u to 25u" after the bounds had moved).
TEST(CheckTable, NamesTheBoundsItApplies)
{
    gpu::DeviceInfo info;
    info.name = "a GPU";
    std::ostringstream out;
    print_check(out, info, ToleranceMode::vulkan_rules, {});
    // The smallest and the largest method's bound, whichever methods those
    // are, among the methods a bound applies to (an exact form owes its bits).
    double least = tolerance_factor(Method::continuous), most = 0;
    for (Method m : all_methods)
        if (!onb::info(m).exact_form)
            least = std::min(least, tolerance_factor(m)), most = std::max(most, tolerance_factor(m));
    EXPECT_LT(least, most);
    char bounds[64];
    std::snprintf(bounds, sizeof bounds, "%.4gu to %.4gu x component magnitude", least, most);
    EXPECT_NE(out.str().find(bounds), std::string::npos) << out.str();
    // And what the exact forms get there: the bits, with or without the declaration.
    EXPECT_NE(out.str().find("exact forms: 0 ULP on every device; the GLSL kernel cannot declare RoundingModeRTE"),
              std::string::npos)
        << out.str();
}

TEST(Compare, NanSignAndPayloadAreTheOneException)
{
    const Normals n{{std::nanf(""), 0.0f, 1.0f}, {0.0f, std::nanf(""), -1.0f}};
    for (Method m : all_methods) {
        gpu::Frames f = reference_frames(m, n);
        std::size_t nans = 0;
        for (auto& frame : f)
            for (int c = 0; c < 6; ++c) {
                float& v = (&frame.b1.x)[c];
                if (std::isnan(v)) v = with_bits(bits(v) ^ 0x80000001u), nans++; // sign and payload
            }
        if (nans == 0) continue; // the Frisvad pair's fixed frame at z = -1
        const Agreement a = compare(m, n, f, ToleranceMode::bit_exact);
        EXPECT_EQ(a.differing, nans) << name(m);
        EXPECT_EQ(a.beyond_tolerance, 0u) << name(m);
        gpu::Frames g = reference_frames(m, n);
        for (auto& frame : g)
            for (int c = 0; c < 6; ++c)
                if (float& v = (&frame.b1.x)[c]; std::isnan(v)) v = 0.0f;
        EXPECT_GT(compare(m, n, g, ToleranceMode::bit_exact).beyond_tolerance, 0u) << name(m);
    }
}

class CheckFails : public ::testing::Test {
protected:
    test::FaultyDevice dev{test::real_device()};
    void TearDown() override
    {
        EXPECT_EQ(test::real_device().validation_messages(), 0u) << "validation layer messages";
    }

    struct Run {
        std::vector<CheckRow> rows;
        std::string table, verdict;
        int status;
    };
    Run check(const std::vector<Method>& methods)
    {
        gpu::FramesKernel runner(dev);
        CheckOptions o;
        o.uniform_count = 1000;
        o.methods = methods;
        Run r;
        r.rows = run_check(runner, dev.info(), o);
        std::ostringstream table, verdict;
        print_check(table, dev.info(), tolerance_mode(dev.info()), r.rows);
        r.status = print_verdict(verdict, r.rows, 0);
        r.table = table.str();
        r.verdict = verdict.str();
        return r;
    }
};

// Frame 5 of every dispatch one ulp off in b1.y: every set with more than 5
// vectors fails for both methods (the paper's two vectors pass), the rows say
// FAIL, the verdict counts them, the status is 1.
TEST_F(CheckFails, OneUlpOffFailsTheRowAndExitsOne)
{
    if (!dev.info().is_exact_cpu_driver())
        GTEST_SKIP() << "one ulp is within the Vulkan bound off the exact CPU drivers";
    dev.substitute_kernel = true;
    dev.fault = test::bit_flip;
    dev.fault_index = 5;
    const Run r = check({Method::branchless, Method::continuous});
    std::size_t failing = 0;
    for (const auto& row : r.rows) {
        const bool small = row.set == "paper";
        EXPECT_EQ(row.pass, small) << name(row.method) << " on " << row.set;
        if (small) continue;
        failing++;
        EXPECT_EQ(row.agreement.differing, 1u) << name(row.method) << " on " << row.set;
        EXPECT_EQ(row.agreement.beyond_tolerance, 1u) << name(row.method) << " on " << row.set;
        EXPECT_EQ(row.agreement.first_beyond, 5u) << name(row.method) << " on " << row.set;
        // The row is printed as failing.
        const std::string start =
            std::string(name(row.method)) + std::string(17 - name(row.method).size(), ' ') + row.set;
        const auto at = r.table.find(start);
        ASSERT_NE(at, std::string::npos) << start << " not in\n" << r.table;
        const std::string line = r.table.substr(at, r.table.find('\n', at) - at);
        EXPECT_EQ(line.substr(line.size() - 12), "beyond bound") << line;
    }
    EXPECT_EQ(failing, 10u);
    EXPECT_EQ(r.verdict, "10 of 12 language/method/set rows disagree with the reference beyond tolerance\n");
    EXPECT_EQ(r.status, 1);
}

// A -0 where the reference has +0, on the device: frame 5's zero components
// of b1 negated. The axes set (zeros everywhere) fails, the uniform set (no
// zeros) passes.
TEST_F(CheckFails, SignOfZeroFromTheDeviceFailsInZeroUlpMode)
{
    if (!dev.info().is_exact_cpu_driver()) GTEST_SKIP() << "0-ULP mode is the exact CPU drivers'";
    dev.substitute_kernel = true;
    dev.fault = test::zero_sign;
    dev.fault_index = 5;
    const Run r = check({Method::branchless});
    for (const auto& row : r.rows) {
        if (row.set == "uniform" || row.set == "paper") {
            EXPECT_TRUE(row.pass) << row.set;
        } else if (row.set == "axes") {
            EXPECT_FALSE(row.pass);
            EXPECT_EQ(row.agreement.beyond_tolerance, 1u);
            EXPECT_EQ(row.agreement.first_beyond, 5u);
            EXPECT_EQ(row.agreement.max_ulp, 1u); // +0 and -0 are one apart
        }
    }
    EXPECT_EQ(r.status, 1);
}

// Without a fault the same path passes and says so.
TEST_F(CheckFails, NoFaultPassesAndExitsZero)
{
    dev.substitute_kernel = true;
    const Run r = check({Method::branchless, Method::hughes_moller});
    for (const auto& row : r.rows) EXPECT_TRUE(row.pass) << name(row.method) << " on " << row.set;
    EXPECT_EQ(r.verdict, "all 12 language/method/set rows agree with the reference within tolerance\n");
    EXPECT_EQ(r.status, 0);
}

} // namespace
