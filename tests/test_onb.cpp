// src/onb/onb.hpp, the CPU reference: frames, conventions and the paper's failures.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include "study/compare.hpp"
#include "test_support.hpp"
#include "onb/metrics.hpp"
#include "onb/method.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

class EveryMethod : public ::testing::TestWithParam<Method> {};

// What each method reaches on uniform_set(20000, 7), measured on this
// reference (deterministic: built with -ffp-contract=off, every operation
// correctly rounded), and the bound asserted, about 10% above it: the
// largest footnote-1 error in float, the largest |b1 x b2 - n| over all
// three components, the largest error of the same formulas in double.
struct UniformBound {
    double error, cross, error_double;
};
const std::map<Method, UniformBound> uniform_bounds = {
    // measured 6.49e-8, 1.55e-7 (z), 2.87e-16
    {Method::branchless, {7.2e-8, 1.7e-7, 3.2e-16}},
    {Method::revised, {7.2e-8, 1.7e-7, 3.2e-16}},
    // measured 8.41e-4, 2.01e-3 (z), 3.18e-12: the samples nearest -z
    // (1 + z ~ 1e-4) already lose digits to the cancellation.
    {Method::frisvad, {9.3e-4, 2.2e-3, 3.5e-12}},
    {Method::frisvad_max, {9.3e-4, 2.2e-3, 3.5e-12}},
    // measured 9.11e-8, 2.63e-7 (z), 2.33e-16
    {Method::hughes_moller, {1.0e-7, 2.9e-7, 2.6e-16}},
    {Method::stark, {1.0e-7, 2.9e-7, 2.6e-16}},
    // measured 9.38e-8, 3.23e-7 (z), 2.87e-16
    {Method::continuous, {1.03e-7, 3.6e-7, 3.2e-16}},
    // branchless's frames (its quotient is the correctly rounded one)
    {Method::branchless_exact, {7.2e-8, 1.7e-7, 3.2e-16}},
};

// Right-handed and orthonormal on random unit vectors, in float and in
// double, each method within its own measured figure.
TEST_P(EveryMethod, RightHandedOrthonormalOnUniformSet)
{
    const Method m = GetParam();
    const UniformBound b = uniform_bounds.at(m);
    double largest = 0;
    for (const auto& n : uniform_set(20000, 7)) {
        const auto f = compute(m, vec3<float>(n));
        const double err = frame_error(n, f.b1, f.b2);
        largest = std::max(largest, err);
        ASSERT_LT(err, b.error) << n.x << " " << n.y << " " << n.z;
        ASSERT_GT(determinant(n, f.b1, f.b2), 0.0);
        // b1 x b2 = n, every component.
        const vec3<double> c = glm::cross(vec3<double>(f.b1), vec3<double>(f.b2));
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(c[k], n[k], b.cross) << "component " << k << " of " << n.x << " " << n.y << " " << n.z;

        const vec3<double> nd = glm::normalize(vec3<double>(n));
        const auto g = compute(m, nd);
        ASSERT_LT(frame_error(nd, g.b1, g.b2), b.error_double) << n.x << " " << n.y << " " << n.z;
    }
    // The bound is the measured figure, not a loose cap far above it.
    EXPECT_GT(largest, b.error / 1.2);
}

// A unit axis gives exact zeros in that axis's component of b1 and b2, and
// exact +-1 or 0 elsewhere: the frame is a signed permutation.
TEST_P(EveryMethod, AxesGiveExactSignedPermutations)
{
    const Method m = GetParam();
    for (const auto& n : axes_set()) {
        const auto f = compute(m, vec3<float>(n));
        int axis = std::abs(n.x) == 1 ? 0 : std::abs(n.y) == 1 ? 1 : 2;
        EXPECT_EQ(f.b1[axis], 0.0f) << name(m) << " axis " << axis;
        EXPECT_EQ(f.b2[axis], 0.0f) << name(m) << " axis " << axis;
        for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(std::abs(f.b1[c]) == 0.0f || std::abs(f.b1[c]) == 1.0f);
            EXPECT_TRUE(std::abs(f.b2[c]) == 0.0f || std::abs(f.b2[c]) == 1.0f);
        }
        EXPECT_EQ(determinant(n, f.b1, f.b2), 1.0) << name(m);
    }
}

INSTANTIATE_TEST_SUITE_P(Reference, EveryMethod, ::testing::ValuesIn(all_methods), test::NameParam());

std::uint32_t bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

// The six components bit for bit (glm's == takes -0 for +0).
void expect_bits(const vec3<float>& b1, const vec3<float>& b2, const std::array<float, 6>& want, const char* what)
{
    const float got[6] = {b1.x, b1.y, b1.z, b2.x, b2.y, b2.z};
    for (int c = 0; c < 6; ++c)
        EXPECT_EQ(bits(got[c]), bits(want[c]))
            << what << ", component " << c << ": " << got[c] << ", expected " << want[c];
}

// The documented signed-zero rule (README, Conventions): branchless takes the
// hemisphere from the sign bit (copysign), so z = -0 gives the southern
// frame; revised compares z < 0, so -0 goes north, to the frame of +0. Every
// component of README's table, sign of zero included.
TEST(SignedZero, BranchlessUsesTheSignBitRevisedTheComparison)
{
    vec3<float> b1, b2;
    // North: s = 1, a = -1, b = 1 * 0 * -1 = -0.
    branchless(vec3<float>(1, 0, 0.0f), b1, b2);
    expect_bits(b1, b2, {0.0f, -0.0f, -1.0f, -0.0f, 1.0f, -0.0f}, "branchless (1, 0, +0)");
    // South: s = -1, a = -1/(-1 - 0) = 1, b = +0.
    branchless(vec3<float>(1, 0, -0.0f), b1, b2);
    expect_bits(b1, b2, {0.0f, -0.0f, 1.0f, 0.0f, -1.0f, -0.0f}, "branchless (1, 0, -0)");
    // onb_frame is mat3(b1, b2, n) from branchless.
    const mat3<float> f = frame(vec3<float>(1, 0, -0.0f));
    expect_bits(f[0], f[1], {0.0f, -0.0f, 1.0f, 0.0f, -1.0f, -0.0f}, "frame (1, 0, -0)");
    EXPECT_EQ(bits(f[2].z), bits(-0.0f));
    revised(vec3<float>(1, 0, -0.0f), b1, b2);
    expect_bits(b1, b2, {0.0f, -0.0f, -1.0f, -0.0f, 1.0f, -0.0f}, "revised (1, 0, -0), north like +0");
    revised(vec3<float>(1, 0, 0.0f), b1, b2);
    expect_bits(b1, b2, {0.0f, -0.0f, -1.0f, -0.0f, 1.0f, -0.0f}, "revised (1, 0, +0)");
    EXPECT_EQ(bits(copysign_one(-0.0f)), bits(-1.0f));
    EXPECT_EQ(bits(copysign_one(0.0f)), bits(1.0f));
}

// Duff et al. 2017, Section 2, on the CPU.
TEST(Paper, FrisvadFailsWhereThePaperSays)
{
    const auto p = paper_set();
    vec3<float> b1, b2;
    frisvad(vec3<float>(p[0]), b1, b2);
    EXPECT_NEAR(frame_error(p[0], b1, b2), 0.29, 0.01);
    frisvad(vec3<float>(p[1]), b1, b2);
    EXPECT_LT(determinant(p[1], b1, b2), 0.0);
    EXPECT_NEAR(frame_error(p[1], b1, b2), 0.16, 0.01);
    for (const auto& n : p) {
        branchless(vec3<float>(n), b1, b2);
        EXPECT_LT(frame_error(n, b1, b2), 1.5e-7);
        EXPECT_GT(determinant(n, b1, b2), 0.0);
    }
}

// continuous at and next to its singular point: fixed components where
// x^2 + y^2 < 2^-100 (south), the formula above it, and a finite,
// right-handed, orthonormal frame for every vector closer to -z than any
// unit float with z > -1 can be (denormals included).
TEST(Continuous, NearTheSouthPole)
{
    vec3<float> b1, b2;
    continuous(vec3<float>(0, 0, -1), b1, b2);
    EXPECT_EQ(b1, vec3<float>(1, 0, -0.0f));
    EXPECT_EQ(b2, vec3<float>(0, -1, -0.0f));
    for (float t : {0x1p-20f, 0x1p-40f, 0x1p-49f, 0x1p-50f, 0x1p-51f, 0x1p-52f, 0x1p-63f, 0x1p-70f, 1e-40f, 1e-45f})
        for (const vec3<float> n : {vec3<float>(t, 0, -1), vec3<float>(0, t, -1), vec3<float>(t, t, -1),
                                    vec3<float>(-t, t, -1), vec3<float>(t, -0.5f * t, -1)}) {
            continuous(n, b1, b2);
            EXPECT_TRUE(all_finite(b1) && all_finite(b2)) << n.x << " " << n.y;
            EXPECT_LT(frame_error(n, b1, b2), 1e-7) << n.x << " " << n.y;
            EXPECT_GT(determinant(n, b1, b2), 0.0) << n.x << " " << n.y;
        }
}

TEST(Frame, ToWorldAndToLocalAreInverse)
{
    for (const auto& n : uniform_set(1000, 3)) {
        const auto f = frame(vec3<float>(n));
        EXPECT_EQ(to_world(f, vec3<float>(0, 0, 1)), vec3<float>(n));
        const vec3<float> v(0.3f, -0.4f, 0.866f);
        const vec3<float> back = to_local(f, to_world(f, v));
        EXPECT_NEAR(back.x, v.x, 1e-6);
        EXPECT_NEAR(back.y, v.y, 1e-6);
        EXPECT_NEAR(back.z, v.z, 1e-6);
    }
}

TEST(Metrics, UlpDistance)
{
    EXPECT_EQ(ulp_distance(1.0f, 1.0f), 0u);
    EXPECT_EQ(ulp_distance(1.0f, std::nextafter(1.0f, 2.0f)), 1u);
    EXPECT_EQ(ulp_distance(0.0f, -0.0f), 1u);
    EXPECT_EQ(ulp_distance(-1e-45f, 1e-45f), 3u);
    EXPECT_EQ(ulp_distance(std::nanf(""), 1.0f), UINT64_MAX);
}

// |v| - 1 is computed from |v|^2 - 1 without cancelling its digits:
// against long double from the same |v|^2, to 1e-15 relative
// (sqrt(|v|^2) - 1 in double is off by ~1e-9 for these vectors).
TEST(Metrics, LengthMinusOneDoesNotCancel)
{
    for (const auto& n : uniform_set(1000, 5)) {
        const vec3<double> v{vec3<float>(n)};
        const long double d = glm::dot(v, v);
        const long double exact = (d - 1) / (std::sqrt(d) + 1);
        if (exact == 0) continue;
        EXPECT_NEAR(double(length_minus_one(v) / exact), 1.0, 1e-15) << n.x << " " << n.y << " " << n.z;
    }
}

TEST(Metrics, FootnoteOneOnAnExactFrame)
{
    EXPECT_EQ(squared_error<float>({0, 0, 1}, {1, 0, 0}, {0, 1, 0}), 0.0);
    // |b1| = 2: one of six deviations is 1.
    EXPECT_DOUBLE_EQ(squared_error<float>({0, 0, 1}, {2, 0, 0}, {0, 1, 0}), 1.0 / 6.0);
}

} // namespace
