// The tolerance for drivers other than lavapipe, for all seven methods: a
// frame computed the way a conforming Vulkan driver may compute it (division
// off by 3 ULP where 2.5 are allowed, inversesqrt off by 2, every
// multiply-add fused) stays within the bound; the same driver with the
// division or inversesqrt off by 64 ULP, or a component moved by 1e-5, does
// not.
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "adversarial_driver.hpp"
#include "every_device.hpp"
#include "study/compare.hpp"
#include "study/tolerance.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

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
Basis<float> sloppy_frisvad(const V& n, int ulps)
{
    return sloppy_frisvad_below(n, ulps, -0.9999999f);
}
Basis<float> sloppy_frisvad_max(const V& n, int ulps)
{
    return sloppy_frisvad_below(n, ulps, -0.99998796f);
}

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
    {Method::branchless, sloppy_branchless, 3},   {Method::revised, sloppy_revised, 3},
    {Method::frisvad, sloppy_frisvad, 3},         {Method::hughes_moller, sloppy_hughes_moller, 2},
    {Method::frisvad_max, sloppy_frisvad_max, 3}, {Method::stark, sloppy_stark, 2},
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
    // Every method a bound applies to: the exact forms owe their bits instead.
    ASSERT_EQ(std::size(drivers), std::size_t(std::count_if(all_methods.begin(), all_methods.end(),
                                                            [](Method m) { return !info(m).exact_form; })));
    const Normals n = stress();
    for (const Driver& d : drivers) {
        for (int ulps : {-d.conforming_ulps, d.conforming_ulps}) {
            const gpu::Frames f = run(n, d, ulps);
            const Agreement a = compare(d.method, n, f, ToleranceMode::vulkan_rules);
            EXPECT_EQ(a.beyond_tolerance, 0u)
                << name(d.method) << " off by " << ulps << ", first at " << a.first_beyond;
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
// method). Every frame of every one passes onb check's bound. Their largest
// distance from the exact frame, in u times the component's magnitude, must
// stay within the method's derived count and reach 90 % of it
// (docs/tolerance.md), and at every input it stays within the first-order
// bound that adversarial::first_order_bound adds up there, whose largest
// value over the set must come within 5 % of the count.
// Hughes-moller and stark: at a subset of the inputs every conforming driver
// runs as well (every_device.hpp); the worst of them is the exact maximum
// there, so it counts as a model. The greedy models may not exceed it (they
// are among those drivers), nor it its own first-order bound, nor that bound
// first_order_bound's. Both per-input bounds let each operation err by its
// own maximum, which next to an axis one driver's roundings cannot all do
// at once (docs/tolerance.md): there they pass the count (11.5 and 9.43), so
// for these two the count is held to the exact maximum instead.
struct Reach {
    double ratio = 0;       // the models' largest |device - exact| / (u M)
    double bound = 0;       // the largest first-order bound / (u M)
    double over_bound = -1; // the models' largest excess over that bound
    std::size_t frame = 0, bound_frame = 0;
    int component = 0;
    // every_device.hpp (hughes-moller and stark)
    std::size_t searched = 0;    // inputs searched
    long drivers = 0;            // drivers run, all components
    double every_bound = 0;      // the largest of its first-order bounds
    double greedy_over_all = -1; // a greedy model's largest excess over the exact maximum
    double over_binade = -1;     // its bound's largest excess over first_order_bound's
};

double component(const Basis<double>& b, int k)
{
    return k < 3 ? b.b1[k] : b.b2[k - 3];
}
double component(const Basis<float>& b, int k)
{
    return k < 3 ? b.b1[k] : b.b2[k - 3];
}

// Which inputs every_device.hpp searches (a few thousand drivers each): every
// 16th of the set and the searched vectors at its end; every 128th under
// AddressSanitizer, whose job here is memory, not coverage.
bool searched_by_every_device(std::size_t i, std::size_t size)
{
#ifdef __SANITIZE_ADDRESS__
    const std::size_t stride = 128;
#else
    const std::size_t stride = 16;
#endif
    return i % stride == 0 || i + 24 >= size;
}

// Per input of the set and component: the magnitude, first_order_bound's
// bound, the greedy models' largest distance from the exact frame.
struct AtInputs {
    std::vector<std::array<double, 6>> mag, bound, greedy;
    std::vector<Basis<double>> exact;
};

void every_device_reach(Method m, const Normals& n, const AtInputs& at, Reach& worst, std::uint64_t& beyond)
{
    Normals inputs;
    gpu::Frames frames;
    for (std::size_t i = 0; i < n.size(); ++i) {
        if (!searched_by_every_device(i, n.size())) continue;
        ++worst.searched;
        for (int k = 0; k < 6; ++k) {
            if (!(at.mag[i][k] > 0x1p-100)) continue;
            const double um = float_u * at.mag[i][k];
            const auto r = adversarial::every_device(m, n[i], k, component(at.exact[i], k), um);
            if (r.worst > worst.ratio) worst.ratio = r.worst, worst.frame = i, worst.component = k;
            worst.drivers += r.drivers;
            worst.every_bound = std::max(worst.every_bound, r.bound);
            worst.over_bound = std::max(worst.over_bound, r.worst - r.bound * (1 + 1e-4) - 1e-3);
            worst.over_binade = std::max(worst.over_binade, r.bound - at.bound[i][k] / um * (1 + 1e-6) - 1e-6);
            worst.greedy_over_all = std::max(worst.greedy_over_all, at.greedy[i][k] - r.worst);
            inputs.push_back(n[i]);
            frames.push_back({{r.frame[0], r.frame[1], r.frame[2]}, {r.frame[3], r.frame[4], r.frame[5]}});
        }
    }
    beyond += compare(m, inputs, frames, ToleranceMode::vulkan_rules).beyond_tolerance;
}

Reach adversarial_reach(Method m, const Normals& n, std::uint64_t& beyond)
{
    const gpu::Frames ref = reference_frames(m, n);
    Reach worst;
    AtInputs at{std::vector<std::array<double, 6>>(n.size()), std::vector<std::array<double, 6>>(n.size()),
                std::vector<std::array<double, 6>>(n.size()), std::vector<Basis<double>>(n.size())};
    for (std::size_t i = 0; i < n.size(); ++i) {
        at.mag[i] = component_magnitude(m, n[i], ref[i]);
        at.bound[i] = adversarial::first_order_bound(m, n[i], false);
        at.exact[i] = exact_frame(m, n[i]);
        for (int k = 0; k < 6; ++k)
            if (at.mag[i][k] > 0x1p-100 && at.bound[i][k] / (float_u * at.mag[i][k]) > worst.bound)
                worst.bound = at.bound[i][k] / (float_u * at.mag[i][k]), worst.bound_frame = i;
    }
    for (int k = 0; k < 6; ++k)
        for (int dir : {-1, 1})
            for (bool fuse : {false, true}) {
                gpu::Frames f(n.size());
                for (std::size_t i = 0; i < n.size(); ++i) {
                    f[i] = adversarial::worst_frame(m, n[i], k, dir, fuse);
                    // Results next to the denormal range err absolutely, not
                    // relatively: not covered (docs/tolerance.md).
                    if (!(at.mag[i][k] > 0x1p-100)) continue;
                    const double um = float_u * at.mag[i][k];
                    const double ratio = std::abs(component(f[i], k) - component(at.exact[i], k)) / um;
                    if (ratio > worst.ratio) worst.ratio = ratio, worst.frame = i, worst.component = k;
                    at.greedy[i][k] = std::max(at.greedy[i][k], ratio);
                    // Second-order terms: far below 1e-3 u M.
                    worst.over_bound = std::max(worst.over_bound, ratio - at.bound[i][k] / um * (1 + 1e-4) - 1e-3);
                }
                beyond += compare(m, n, f, ToleranceMode::vulkan_rules).beyond_tolerance;
            }
    if (m == Method::hughes_moller || m == Method::stark) every_device_reach(m, n, at, worst, beyond);
    return worst;
}

// Where the counts peak: the poles and just south of the equator for the
// Frisvad family and continuous, the same-sign cross-product components
// next to an axis for hughes-moller and stark.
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
    // The vectors tests/tolerance_search.cpp prints (a random search, then a
    // local one; docs/tolerance.md): where the models come closest to each
    // count, and where the first-order bound peaks. Each is a float rounding
    // of a unit vector.
    for (const V& v : {
             V(-0x1.e4fae8p-13f, -0x1.0e4388p-10f, 0x1.ffffeep-1f), // branchless b, north: models 9.50
             V(0x1.c0239ep-11f, -0x1.247c36p-10f, -0x1.ffffdep-1f), // branchless b, south: models 9.50
             V(-0x1.090878p-2f, 0x1.ee8dcp-1f, -0x1.4d259p-30f),    // frisvad b: models 9.98
             V(-0x1.fa787p-3f, -0x1.fb1ebcp-2f, -0x1.aa671ap-1f),   // hughes-moller b1y: models 8.79
             V(0x1.06266ep-4f, -0x1.fde0ep-1f, 0x1.08a1cp-4f),      // stark b2z: models 8.68
             V(-0x1.fefe28p-1f, -0x1.00cbacp-4f, -0x1.b7fffep-26f), // continuous b1x: models 14.35
             V(0x1.08706ap-4f, -0x1.feee8ep-1f, -0x1.f40002p-22f),  // continuous b2y: models 14.36
             V(0x1.fdfd0ep-1f, 0x1.6ab916p-4f, -0x1.3ffffep-26f),   // continuous b1x: models 14.54
             V(-0x1.6ab916p-4f, 0x1.fdfd0ep-1f, -0x1.0ffffep-26f),  // continuous b2y: models 14.59
             V(0x1.15c26ap-13f, 0x1.d7ea3ep-10f, -0x1.ffffcap-1f),  // branchless b: bound 9.50
             V(-0x1.ee864ep-1f, -0x1.093fcap-2f, -0x1.3c37fep-11f), // frisvad b: bound 9.99
             V(-0x1.e3af34p-13f, 0x1.deef88p-12f, 0x1.fffffcp-1f),  // hughes-moller bound 11.50
             V(0x1.28482ep-12f, 0x1.deef88p-12f, 0x1.fffffcp-1f),   // stark bound 11.50
             V(-0x1.9cf284p-13f, 0x1.fffffap-12f, 0x1.fffffcp-1f),  // hughes-moller every driver's bound 9.50
             V(-0x1.8f0e38p-18f, 0x1.fef5fap-12f, 0x1.fffffcp-1f),  // stark every driver's bound 9.49
             V(-0x1.f7dd0cp-1f, 0x1.6ba962p-3f, -0x1.3ffffep-21f),  // continuous b1x: bound 15.88
         })
        all.push_back(v);
    return all;
}

TEST(Tolerance, AdversarialDriversStayWithinTheBound)
{
    const Normals n = adversarial_set();
    for (Method m : all_methods) {
        if (info(m).exact_form) continue; // held to the reference's bits, no bound
        std::uint64_t beyond = 0;
        const Reach r = adversarial_reach(m, n, beyond);
        std::printf("%-14s models reach %5.2f u*M off the exact frame (%5.1f %% of the count %g), component %d of "
                    "(%a, %a, %a); first-order bound up to %5.2f\n",
                    std::string(name(m)).c_str(), r.ratio, 100 * r.ratio / derived_count(m), derived_count(m),
                    r.component, n[r.frame].x, n[r.frame].y, n[r.frame].z, r.bound);
        EXPECT_EQ(beyond, 0u) << name(m) << ": an adversarial conforming driver fails the bound";
        EXPECT_LE(r.ratio, derived_count(m)) << name(m) << ": beyond the derivation's count";
        EXPECT_GE(r.ratio, 0.9 * derived_count(m)) << name(m) << ": the models fall short of the count";
        EXPECT_LE(r.over_bound, 0) << name(m) << ": a model beyond the first-order bound at its input";
        if (r.searched > 0) {
            std::printf("%-14s every driver at %zu inputs (%ld drivers): its first-order bound up to %5.2f\n",
                        std::string(name(m)).c_str(), r.searched, r.drivers, r.every_bound);
            EXPECT_LE(r.greedy_over_all, 1e-9) << name(m) << ": a greedy model beyond every driver's worst";
            EXPECT_LE(r.over_binade, 0) << name(m) << ": every_device's first-order bound beyond first_order_bound's";
            continue;
        }
        // The count is attained at a power of two; the bound's own outward
        // widening (2^-50) and M's evaluation in double may exceed it by 1e-9.
        EXPECT_LE(r.bound, derived_count(m) * (1 + 1e-6))
            << name(m) << ": the first-order bound beyond the count at (" << n[r.bound_frame].x << ", "
            << n[r.bound_frame].y << ", " << n[r.bound_frame].z << ")";
        EXPECT_GE(r.bound, 0.95 * derived_count(m)) << name(m) << ": the count is not where the bound peaks";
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
        if (info(m).exact_form) continue; // held to the reference's bits, no bound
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

// The web page's Vulkan-rule bound (web/onb_ref.js) uses the same counts:
// its COUNTS line holds derived_count's doubles in all_methods' order.
TEST(Tolerance, WebPageHasTheSameCounts)
{
    std::ifstream js(ONB_SOURCE_DIR "/web/onb_ref.js");
    ASSERT_TRUE(js) << ONB_SOURCE_DIR "/web/onb_ref.js";
    std::string line;
    while (std::getline(js, line) && line.rfind("const COUNTS = [", 0) != 0) {
    }
    ASSERT_EQ(line.rfind("const COUNTS = [", 0), 0u) << "no COUNTS line";
    const char* p = line.c_str() + line.find('[') + 1;
    for (Method m : all_methods) {
        char* end = nullptr;
        const double count = std::strtod(p, &end);
        ASSERT_NE(end, p) << name(m) << ": " << line;
        EXPECT_EQ(count, derived_count(m)) << name(m);
        p = end + 1; // past the comma or the closing bracket
    }
    EXPECT_EQ(*(p - 1), ']') << "more counts than methods: " << line;
}

// The numeric step of docs/tolerance.md's hughes-moller and stark count: away
// from the two places the derivation treats by hand (S within 256u of 1, a2
// below 256u), the first-order sum for the same-sign component c and for the
// one-product components, with every power of two taken at the top of what
// a driver may reach (128u above the value), over a grid of (a2, S).
struct CrossSums {
    double c = 0, one_product = 0;
};

CrossSums cross_product_sums(Method m, int steps)
{
    const double u = float_u, margin = 128 * u;
    const auto p = [&](double v) { return std::exp2(std::floor(std::log2(v * (1 + margin)))); };
    CrossSums worst;
    for (int i = 0; i <= steps; ++i)
        for (int j = 0; j <= steps; ++j) {
            const double a2 = 256 * u + (0.5 - 256 * u) * i / steps, a1 = 1 - a2;
            const double S = 0.5 + (0.5 - 256 * u) * j / steps;
            // The zeroed component is at most the compared one (hughes-moller:
            // |z| <= |x|, x either kept one) or the smallest (stark).
            if (S < (m == Method::stark ? 1 / (1 + a2) : 1 / (2 - a2))) continue;
            const double t1 = std::sqrt(a1), t2 = std::sqrt(a2), rs = std::sqrt(S);
            const double dot = (p(a1 * S) + p(a2 * S) + p(S)) / S, rsqrt = 4 * p(1 / rs) * rs;
            const double c =
                (2 * p(rs) + 2 * std::max(p(a1 * rs), p(a2 * rs))) / rs + 2 * (t1 * p(t1) + t2 * p(t2)) + rsqrt + dot;
            const double one = 2 + 2 * std::max(p(t1) / t1, p(t2) / t2) + rsqrt + dot;
            worst.c = std::max(worst.c, c), worst.one_product = std::max(worst.one_product, one);
        }
    return worst;
}

TEST(Tolerance, CrossProductSumsAwayFromOneStayBelowTheCounts)
{
    for (Method m : {Method::hughes_moller, Method::stark}) {
        const CrossSums s = cross_product_sums(m, 1000);
        std::printf("%-14s away from 1: c %.3f, one-product components %.3f (count %.3f)\n",
                    std::string(name(m)).c_str(), s.c, s.one_product, derived_count(m));
        // docs/tolerance.md: 8.83 and 9.25.
        EXPECT_LT(s.c, 8.84) << name(m);
        EXPECT_LT(s.one_product, 9.26) << name(m);
        EXPECT_GT(s.one_product, 9.2) << name(m) << ": the grid misses the peak at a2 -> 1/4, S -> 1";
        EXPECT_LT(std::max(s.c, s.one_product), derived_count(m)) << name(m);
    }
}
