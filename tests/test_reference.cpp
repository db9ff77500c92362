// The CPU reference: frames, conventions and the paper's failures.
#include <gtest/gtest.h>

#include <cmath>

#include "study/check.hpp"
#include "test_support.hpp"
#include "onb/metrics.hpp"
#include "onb/method.hpp"
#include "vectors/sets.hpp"

using namespace onb;

namespace {

class EveryMethod : public ::testing::TestWithParam<Method> {};

// Right-handed and orthonormal to float precision on random unit vectors, in
// float and in double. The bound is 4e-7 (about 7 float ulps of 1) for every
// method except Frisvad's, whose pole failure the uniform set does not reach
// at this size; the double bound is the same idea at double precision.
TEST_P(EveryMethod, RightHandedOrthonormalOnUniformSet)
{
    const Method m = GetParam();
    for (const auto& n : uniform_set(20000, 7)) {
        const auto f = compute(m, vec3<float>(n));
        const double err = frame_error(n, f.b1, f.b2);
        if (m == Method::frisvad || m == Method::frisvad_max) {
            ASSERT_LT(err, 0.3) << n.x << " " << n.y << " " << n.z; // loose: fails near -z by design
        } else {
            ASSERT_LT(err, 4e-7) << n.x << " " << n.y << " " << n.z;
        }
        ASSERT_GT(determinant(n, f.b1, f.b2), 0.0);
        // b1 x b2 = n
        const vec3<double> c = glm::cross(vec3<double>(f.b1), vec3<double>(f.b2));
        ASSERT_NEAR(c.x, n.x, m == Method::frisvad || m == Method::frisvad_max ? 0.5 : 1e-6);
        ASSERT_NEAR(c.z, n.z, m == Method::frisvad || m == Method::frisvad_max ? 0.5 : 1e-6);

        const vec3<double> nd = glm::normalize(vec3<double>(n));
        const auto g = compute(m, nd);
        // Frisvad's cancellation reaches double too, only later.
        const bool frisvad_like = m == Method::frisvad || m == Method::frisvad_max;
        ASSERT_LT(frame_error(nd, g.b1, g.b2), frisvad_like ? 1e-9 : 1e-15);
    }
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

// The documented signed-zero rule: branchless takes the hemisphere from the
// sign bit (copysign), so z = -0 gives the southern frame; revised compares
// z < 0, so -0 goes north. Both are valid right-handed frames.
TEST(SignedZero, BranchlessUsesTheSignBitRevisedTheComparison)
{
    vec3<float> b1, b2;
    branchless(vec3<float>(1, 0, -0.0f), b1, b2);
    // South: s = -1, a = -1/(-1 - 0) = 1, b1 = (1 - 1, -0, 1) = (0, -0, 1).
    EXPECT_EQ(b1, vec3<float>(0, 0, 1));
    EXPECT_TRUE(std::signbit(b1.y));
    EXPECT_EQ(b2, vec3<float>(0, -1, 0));
    branchless(vec3<float>(1, 0, 0.0f), b1, b2);
    EXPECT_EQ(b1, vec3<float>(0, 0, -1));
    EXPECT_EQ(b2, vec3<float>(0, 1, 0));
    revised(vec3<float>(1, 0, -0.0f), b1, b2);
    EXPECT_EQ(b1, vec3<float>(0, 0, -1)); // north, like +0
    EXPECT_EQ(copysign_one(-0.0f), -1.0f);
    EXPECT_EQ(copysign_one(0.0f), 1.0f);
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
