// The tolerance for drivers other than lavapipe: a frame computed the way a
// conforming Vulkan driver may compute it (division off by 2.5 ULP, inversesqrt
// off by 2 ULP, multiply-adds fused) stays within the bound; a frame off by
// more than the rules allow does not.
#include <gtest/gtest.h>

#include <cmath>

#include "study/check.hpp"
#include "study/tolerance.hpp"
#include "vectors/sets.hpp"

using namespace onb;

namespace {

// x moved by `ulps` units in the last place (2.5 ULP: two whole steps plus
// half a step, rounded outwards to the third).
float nudge(float x, int ulps)
{
    for (int i = 0; i < std::abs(ulps); ++i) x = std::nextafter(x, ulps > 0 ? INFINITY : -INFINITY);
    return x;
}

// Listing 3 as a driver may run it: every multiply-add fused, the division
// off by `div_ulps`.
Basis<float> sloppy_branchless(const vec3<float>& n, int div_ulps)
{
    const float sign = std::copysign(1.0f, n.z);
    const float a = nudge(-1.0f / (sign + n.z), div_ulps);
    const float b = n.x * n.y * a;
    return {{std::fma(sign * n.x * n.x, a, 1.0f), sign * b, -sign * n.x}, {b, std::fma(n.y * n.y, a, sign), -n.y}};
}

// continuous as a driver may run it: rho2 and the sums fused.
Basis<float> sloppy_continuous(const vec3<float>& n, int div_ulps)
{
    const bool south = n.z < 0.0f;
    const float xx = n.x * n.x, yy = n.y * n.y;
    const float d = south ? std::fma(n.x, n.x, yy) : 1.0f + n.z;
    const float m = south ? n.z - 1.0f : -1.0f;
    const float a = d < 0x1p-100f ? 0.0f : nudge(m / d, div_ulps);
    const float b = n.x * n.y * a;
    const bool xbig = xx > yy;
    const float lo = xbig ? yy : xx, hi = xbig ? xx : yy;
    const float r = std::fma(lo, a, 1.0f);
    const float o = south ? std::fma(-lo, a, n.z) : std::fma(hi, a, 1.0f);
    return {{xbig ? o : r, b, -n.x}, {b, xbig ? r : o, -n.y}};
}

// Hughes-Moller with inversesqrt off by `ulps` and fused cross products.
Basis<float> sloppy_hughes_moller(const vec3<float>& n, int ulps)
{
    vec3<float> b2 = std::abs(n.x) > std::abs(n.z) ? vec3<float>(-n.y, n.x, 0) : vec3<float>(0, -n.z, n.y);
    const float d = std::fma(b2.x, b2.x, std::fma(b2.y, b2.y, b2.z * b2.z));
    b2 *= nudge(1.0f / std::sqrt(d), ulps);
    const vec3<float> b1(std::fma(b2.y, n.z, -(n.y * b2.z)), std::fma(b2.z, n.x, -(n.z * b2.x)),
                         std::fma(b2.x, n.y, -(n.x * b2.y)));
    return {b1, b2};
}

Frames run(const Normals& normals, Basis<float> (*f)(const vec3<float>&, int), int ulps)
{
    Frames out;
    for (const auto& n : normals) out.push_back(f(n, ulps));
    return out;
}

Normals stress()
{
    Normals all = uniform_set(20000, 9);
    for (const auto& s : {south_pole_sweep(), disc_grid(128), equator_band(), axes_set(), paper_set()})
        all.insert(all.end(), s.begin(), s.end());
    return all;
}

TEST(Tolerance, ConformingDriverRoundingStaysWithinTheBound)
{
    const Normals n = stress();
    for (int ulps : {-3, 3}) {
        EXPECT_EQ(compare(Method::branchless, n, run(n, sloppy_branchless, ulps), ToleranceMode::vulkan_rules)
                      .beyond_tolerance,
                  0u);
        EXPECT_EQ(compare(Method::continuous, n, run(n, sloppy_continuous, ulps), ToleranceMode::vulkan_rules)
                      .beyond_tolerance,
                  0u);
        EXPECT_EQ(compare(Method::hughes_moller, n, run(n, sloppy_hughes_moller, ulps / 3 * 2),
                          ToleranceMode::vulkan_rules)
                      .beyond_tolerance,
                  0u);
    }
    // The same frames are not bit-exact: the bound is doing work.
    EXPECT_GT(compare(Method::branchless, n, run(n, sloppy_branchless, 3), ToleranceMode::bit_exact_where_possible)
                  .beyond_tolerance,
              0u);
}

TEST(Tolerance, RejectsMoreThanTheRulesAllow)
{
    const Normals n = stress();
    // A division off by 64 ULP is far outside Vulkan's 2.5.
    const Agreement a = compare(Method::branchless, n, run(n, sloppy_branchless, 64), ToleranceMode::vulkan_rules);
    EXPECT_GT(a.beyond_tolerance, n.size() / 10);
    // A component off by 1e-5 anywhere is caught.
    Frames f = reference_frames(Method::continuous, n);
    f[123].b2.y += 1e-5f;
    EXPECT_EQ(compare(Method::continuous, n, f, ToleranceMode::vulkan_rules).beyond_tolerance, 1u);
}

TEST(Tolerance, ExactComponentsHaveNoSlack)
{
    // -x and -y are copies with the sign flipped: magnitude 0, tolerance 0.
    const vec3<float> n(0.6f, 0.0f, 0.8f);
    const auto t = vulkan_tolerance(Method::branchless, n, compute(Method::branchless, n));
    EXPECT_EQ(t[2], 0.0);
    EXPECT_EQ(t[5], 0.0);
    EXPECT_GT(t[0], 0.0);
}

} // namespace
