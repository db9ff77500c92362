// The tolerance for drivers other than lavapipe, for all seven methods: a
// frame computed the way a conforming Vulkan driver may compute it (division
// off by 3 ULP where 2.5 are allowed, inversesqrt off by 2, every
// multiply-add fused) stays within the bound; the same driver with the
// division or inversesqrt off by 64 ULP, or a component moved by 1e-5, does
// not.
#include <gtest/gtest.h>

#include <cmath>

#include "study/check.hpp"
#include "study/tolerance.hpp"
#include "vectors/sets.hpp"

using namespace onb;

namespace {

using V = vec3<float>;

// x moved by `ulps` units in the last place (2.5 ULP: two whole steps plus
// half a step, rounded outwards to the third).
float nudge(float x, int ulps)
{
    for (int i = 0; i < std::abs(ulps); ++i) x = std::nextafter(x, ulps > 0 ? INFINITY : -INFINITY);
    return x;
}

// Each method as a contracting driver may run it: the multiply-adds of the
// formula fused (one rounding instead of two), the division (or
// inversesqrt) off by `ulps`. onb.glsl's operations, in its order.

// Listing 3.
Basis<float> sloppy_branchless(const V& n, int ulps)
{
    const float sign = std::copysign(1.0f, n.z);
    const float a = nudge(-1.0f / (sign + n.z), ulps);
    const float b = n.x * n.y * a;
    return {{std::fma(sign * n.x * n.x, a, 1.0f), sign * b, -sign * n.x}, {b, std::fma(n.y * n.y, a, sign), -n.y}};
}

// Listing 2: a branch on n.z < 0.
Basis<float> sloppy_revised(const V& n, int ulps)
{
    if (n.z < 0.0f) {
        const float a = nudge(1.0f / (1.0f - n.z), ulps);
        const float b = n.x * n.y * a;
        return {{std::fma(-n.x * n.x, a, 1.0f), -b, n.x}, {b, std::fma(n.y * n.y, a, -1.0f), -n.y}};
    }
    const float a = nudge(1.0f / (1.0f + n.z), ulps);
    const float b = -n.x * n.y * a;
    return {{std::fma(-n.x * n.x, a, 1.0f), b, -n.x}, {b, std::fma(-n.y * n.y, a, 1.0f), -n.y}};
}

// Listing 1 with either threshold.
Basis<float> sloppy_frisvad_below(const V& n, int ulps, float threshold)
{
    if (n.z < threshold) return {{0.0f, -1.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}};
    const float a = nudge(1.0f / (1.0f + n.z), ulps);
    const float b = -n.x * n.y * a;
    return {{std::fma(-n.x * n.x, a, 1.0f), b, -n.x}, {b, std::fma(-n.y * n.y, a, 1.0f), -n.y}};
}
Basis<float> sloppy_frisvad(const V& n, int ulps) { return sloppy_frisvad_below(n, ulps, -0.9999999f); }
Basis<float> sloppy_frisvad_max(const V& n, int ulps) { return sloppy_frisvad_below(n, ulps, -0.99998796f); }

// continuous: rho2 and the sums fused.
Basis<float> sloppy_continuous(const V& n, int ulps)
{
    const bool south = n.z < 0.0f;
    const float xx = n.x * n.x, yy = n.y * n.y;
    const float d = south ? std::fma(n.x, n.x, yy) : 1.0f + n.z;
    const float m = south ? n.z - 1.0f : -1.0f;
    const float a = d < 0x1p-100f ? 0.0f : nudge(m / d, ulps);
    const float b = n.x * n.y * a;
    const bool xbig = xx > yy;
    const float lo = xbig ? yy : xx, hi = xbig ? xx : yy;
    const float r = std::fma(lo, a, 1.0f);
    const float o = south ? std::fma(-lo, a, n.z) : std::fma(hi, a, 1.0f);
    return {{xbig ? o : r, b, -n.x}, {b, xbig ? r : o, -n.y}};
}

// cross(p, q) with each component's difference of products fused.
V fused_cross(const V& p, const V& q)
{
    return {std::fma(p.y, q.z, -(p.z * q.y)), std::fma(p.z, q.x, -(p.x * q.z)), std::fma(p.x, q.y, -(p.y * q.x))};
}

// v / |v| with the dot product fused and inversesqrt off by `ulps`.
V sloppy_normalize(const V& v, int ulps)
{
    const float d = std::fma(v.x, v.x, std::fma(v.y, v.y, v.z * v.z));
    return v * nudge(1.0f / std::sqrt(d), ulps);
}

Basis<float> sloppy_hughes_moller(const V& n, int ulps)
{
    const V b2 = sloppy_normalize(std::abs(n.x) > std::abs(n.z) ? V(-n.y, n.x, 0) : V(0, -n.z, n.y), ulps);
    return {fused_cross(b2, n), b2};
}

Basis<float> sloppy_stark(const V& n, int ulps)
{
    const V m = glm::abs(n);
    const bool x_smallest = m.x < m.y && m.x < m.z;
    const bool y_smallest = !x_smallest && m.y < m.z;
    const V e(x_smallest ? 1.0f : 0.0f, y_smallest ? 1.0f : 0.0f, (x_smallest || y_smallest) ? 0.0f : 1.0f);
    const V b1 = sloppy_normalize(glm::cross(n, e), ulps);
    return {b1, fused_cross(n, b1)};
}

struct Driver {
    Method method;
    Basis<float> (*frame)(const V&, int);
    int conforming_ulps; // 3 for a division (2.5 allowed), 2 for inversesqrt
};

const Driver drivers[] = {
    {Method::branchless, sloppy_branchless, 3},       {Method::revised, sloppy_revised, 3},
    {Method::frisvad, sloppy_frisvad, 3},             {Method::hughes_moller, sloppy_hughes_moller, 2},
    {Method::frisvad_max, sloppy_frisvad_max, 3},     {Method::stark, sloppy_stark, 2},
    {Method::continuous, sloppy_continuous, 3},
};

Frames run(const Normals& normals, const Driver& d, int ulps)
{
    Frames out;
    for (const auto& n : normals) out.push_back(d.frame(n, ulps));
    return out;
}

Normals stress()
{
    Normals all = uniform_set(20000, 9);
    for (const auto& s : {south_pole_sweep(), disc_grid(128), equator_band(), axes_set(), paper_set()})
        all.insert(all.end(), s.begin(), s.end());
    return all;
}

TEST(Tolerance, EveryMethodModelledAsAConformingDriver)
{
    ASSERT_EQ(std::size(drivers), all_methods.size());
    const Normals n = stress();
    for (const Driver& d : drivers) {
        for (int ulps : {-d.conforming_ulps, d.conforming_ulps}) {
            const Frames f = run(n, d, ulps);
            const Agreement a = compare(d.method, n, f, ToleranceMode::vulkan_rules);
            EXPECT_EQ(a.beyond_tolerance, 0u) << name(d.method) << " off by " << ulps << ", first at " << a.first_beyond;
            // The model is not the reference: the bound is doing work.
            EXPECT_GT(a.differing, n.size() / 10) << name(d.method) << " off by " << ulps;
        }
        // The same driver, with the division or inversesqrt 64 ULP off, is
        // far outside the rules, and caught.
        const Agreement far = compare(d.method, n, run(n, d, 64), ToleranceMode::vulkan_rules);
        EXPECT_GT(far.beyond_tolerance, n.size() / 10) << name(d.method);
    }
}

TEST(Tolerance, RejectsAComponentMovedBy1e5)
{
    const Normals n = stress();
    for (Method m : all_methods) {
        Frames f = reference_frames(m, n);
        f[123].b2.y += 1e-5f;
        EXPECT_EQ(compare(m, n, f, ToleranceMode::vulkan_rules).beyond_tolerance, 1u) << name(m);
    }
}

TEST(Tolerance, ExactComponentsHaveNoSlack)
{
    // -x and -y are copies with the sign flipped: magnitude 0, tolerance 0.
    const V n(0.6f, 0.0f, 0.8f);
    const auto t = vulkan_tolerance(Method::branchless, n, compute(Method::branchless, n));
    EXPECT_EQ(t[2], 0.0);
    EXPECT_EQ(t[5], 0.0);
    EXPECT_GT(t[0], 0.0);
}

} // namespace
