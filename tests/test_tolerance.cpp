// The tolerance for drivers other than lavapipe, for all seven methods: a
// frame computed the way a conforming Vulkan driver may compute it (division
// off by 3 ULP where 2.5 are allowed, inversesqrt off by 2, every
// multiply-add fused) stays within the bound; the same driver with the
// division or inversesqrt off by 64 ULP, or a component moved by 1e-5, does
// not.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <cstdio>

#include "adversarial_driver.hpp"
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

gpu::Frames run(const Normals& normals, const Driver& d, int ulps)
{
    gpu::Frames out;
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
            const gpu::Frames f = run(n, d, ulps);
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

// The adversarial models of adversarial_driver.hpp: every rounding of the
// formula pushed towards one component's error (each of the six components,
// up and down, with and without contraction: 24 conforming drivers per
// method). Every frame of every one passes onb check's bound; the largest
// error they reach, in u times the component's magnitude, is printed and
// must be over half the derived count (docs/tolerance.md): the models do
// push the error outward.
struct Reach {
    double ratio = 0;
    std::size_t frame = 0;
    int component = 0;
};

Reach adversarial_reach(Method m, const Normals& n, std::uint64_t& beyond)
{
    const gpu::Frames ref = reference_frames(m, n);
    Reach worst;
    for (int k = 0; k < 6; ++k)
        for (int dir : {-1, 1})
            for (bool fuse : {false, true}) {
                gpu::Frames f(n.size());
                for (std::size_t i = 0; i < n.size(); ++i) {
                    f[i] = adversarial::worst_frame(m, n[i], k, dir, fuse);
                    const double mag = component_magnitude(m, n[i], ref[i])[k];
                    const float dev = k < 3 ? f[i].b1[k] : f[i].b2[k - 3];
                    const float r = k < 3 ? ref[i].b1[k] : ref[i].b2[k - 3];
                    const double ratio = mag > 0 ? std::abs(double(dev) - r) / (float_u * mag) : 0;
                    if (ratio > worst.ratio) worst = {ratio, i, k};
                }
                beyond += compare(m, n, f, ToleranceMode::vulkan_rules).beyond_tolerance;
            }
    return worst;
}

// Where the counts peak: continuous's south just below the equator with
// x^2 ~ y^2, the cross products' same-sign components.
Normals adversarial_set()
{
    Normals all = uniform_set(2000, 17);
    for (const auto& s : {south_pole_sweep(256, 8), equator_band(), axes_set(), paper_set()})
        all.insert(all.end(), s.begin(), s.end());
    for (int i = 1; i <= 1000; ++i) {
        const float z = -float(i) * 2e-4f, phi = 0.785398f + float(i % 40 - 20) * 1e-3f;
        const double r = std::sqrt(1.0 - double(z) * z);
        all.push_back(V(float(r * std::cos(phi)), float(r * std::sin(phi)), z));
    }
    // Found by a random search of 1.8e7 inputs just south of the equator
    // (|y| < 0.4, z in [-1e-2, -1e-6]): continuous's b1x reaches 16.2 u*M
    // there, beyond the 16 u*M it was allowed before.
    for (const V& v : {V(0x1.fdc7b2p-1f, -0x1.7d032ap-4f, -0x1.46f6fcp-18f),
                       V(-0x1.fdc9d8p-1f, 0x1.7c4ac4p-4f, -0x1.9d8842p-16f),
                       V(-0x1.fee498p-1f, 0x1.0d3566p-4f, -0x1.9738c8p-18f)})
        all.push_back(v);
    return all;
}

TEST(Tolerance, AdversarialDriversStayWithinTheBound)
{
    const Normals n = adversarial_set();
    for (Method m : all_methods) {
        std::uint64_t beyond = 0;
        const Reach r = adversarial_reach(m, n, beyond);
        std::printf("%-14s adversarial drivers reach %5.2f u*M (bound %g u*M, derived count %g), component %d of "
                    "(%a, %a, %a)\n",
                    std::string(name(m)).c_str(), r.ratio, tolerance_factor(m), derived_count(m), r.component,
                    n[r.frame].x, n[r.frame].y, n[r.frame].z);
        EXPECT_EQ(beyond, 0u) << name(m) << ": an adversarial conforming driver fails the bound";
        EXPECT_LE(r.ratio, derived_count(m)) << name(m) << ": beyond the derivation's count";
        EXPECT_GT(r.ratio, derived_count(m) / 2) << name(m) << ": the model does not push the error outward";
        if (m == Method::continuous) {
            // The southern case decided: a conforming driver exceeds 16 u*M.
            EXPECT_GT(r.ratio, 16.0);
        }
    }
}

// The models are conforming drivers: every operation of every model's
// second evaluation gives what Vulkan allows for its operands (a float
// neighbour of the exact sum, product or fma; within 2.5 ULP of the exact
// quotient, 2 ULP of the exact inverse square root), checked from the tape
// with long double arithmetic. Planted: the division 3.5 ULP off; failed.
TEST(Tolerance, AdversarialModelsAreConforming)
{
    using adversarial::Op;
    const Normals n = adversarial_set();
    std::uint64_t ops = 0, bad = 0;
    for (Method m : all_methods)
        for (std::size_t i = 0; i < n.size(); i += 5)
            for (int k = 0; k < 6; ++k)
                for (bool fuse : {false, true}) {
                    const auto w = adversarial::worst_case(m, n[i], k, (i & 1) ? 1 : -1, fuse);
                    const auto& t = w.tape.nodes();
                    for (const auto& node : t) {
                        auto v = [&](int j) { return (long double)t[j].v; };
                        long double exact;
                        double ulps = 0;
                        switch (node.op) {
                        case Op::add: exact = v(node.a) + v(node.b); break;
                        case Op::sub: exact = v(node.a) - v(node.b); break;
                        case Op::mul: exact = v(node.a) * v(node.b); break;
                        case Op::fma: exact = v(node.a) * v(node.b) + v(node.c); break;
                        case Op::div: exact = v(node.a) / v(node.b), ulps = 2.5; break;
                        case Op::rsqrt: exact = 1 / std::sqrt(v(node.a)), ulps = 2; break;
                        default: continue;
                        }
                        if (!std::isfinite(exact) || std::abs(exact) < 0x1p-126L) continue;
                        ++ops;
                        const long double got = node.v;
                        if (ulps == 0) {
                            // A neighbour: no float strictly between got and exact.
                            const float towards = std::nextafter(node.v, exact > got ? INFINITY : -INFINITY);
                            bad += got != exact && (exact > got ? towards < exact : towards > exact);
                        } else {
                            bad += std::abs(got - exact) > ulps * adversarial::spec_ulp(double(exact));
                        }
                    }
                }
    std::printf("adversarial models: %llu operations checked against Vulkan's rules\n", (unsigned long long)ops);
    EXPECT_GT(ops, 100000u);
    EXPECT_EQ(bad, 0u);
}

// Twice the bound fails for every component with a non-zero bound, and the
// bound itself (rounded inwards to float) passes: compare() applies exactly
// the bound of tolerance.hpp.
TEST(Tolerance, TwiceTheBoundFails)
{
    const Normals n = stress();
    for (Method m : all_methods) {
        const gpu::Frames ref = reference_frames(m, n);
        for (double scale : {2.0, 0.999}) {
            gpu::Frames f = ref;
            std::uint64_t moved = 0;
            for (std::size_t i = 0; i < n.size(); i += 7) {
                const auto tol = vulkan_tolerance(m, n[i], ref[i]);
                const int k = int(i / 7 % 6);
                float& c = k < 3 ? f[i].b1[k] : f[i].b2[k - 3];
                if (!(tol[k] > 0x1p-100) || !std::isfinite(tol[k]) || tol[k] < std::abs(c) * 0x1p-22) continue;
                const double to = double(c) + scale * tol[k];
                float moved_c = float(to);
                if (std::abs(double(moved_c) - c) > scale * tol[k]) moved_c = std::nextafter(moved_c, c);
                c = moved_c;
                ++moved;
            }
            const auto beyond = compare(m, n, f, ToleranceMode::vulkan_rules).beyond_tolerance;
            if (scale > 1) {
                EXPECT_EQ(beyond, moved) << name(m);
                EXPECT_GT(moved, n.size() / 20) << name(m);
            } else {
                EXPECT_EQ(beyond, 0u) << name(m);
            }
        }
    }
}

TEST(Tolerance, RejectsAComponentMovedBy1e5)
{
    const Normals n = stress();
    for (Method m : all_methods) {
        gpu::Frames f = reference_frames(m, n);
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
