// tolerance_search.cpp — where the adversarial models of adversarial_driver.hpp
// come closest to each method's derived count, and where the first-order
// bound peaks: the vectors of adversarial_set() in test_tolerance.cpp.
// Deterministic (fixed seeds). Built with the tests (so it keeps compiling)
// but not run by them; docs/tolerance.md has the command:
//   build/tests/onb_tolerance_search            (about three minutes)
//   build/tests/onb_tolerance_search continuous (one method's searches)
// For hughes-moller and stark the models' score is the exact maximum over
// every conforming driver (every_device.hpp) and the bound its first-order
// bound.
// A random search in the region where docs/tolerance.md puts the supremum,
// then a local one: the best input's coordinates moved by relative steps of
// 2^-10 to 2^-24, renormalised in double and rounded, so every vector is a
// float rounding of a unit vector.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "adversarial_driver.hpp"
#include "every_device.hpp"
#include "study/tolerance.hpp"

using namespace onb;
using namespace onb::study;
using V = vec3<float>;

namespace {

double component(const Basis<double>& b, int k)
{
    return k < 3 ? b.b1[k] : b.b2[k - 3];
}
double component(const Basis<float>& b, int k)
{
    return k < 3 ? b.b1[k] : b.b2[k - 3];
}

// The models' largest |device - exact| / (u M) for component k of n (every
// component for k < 0); with `bound`, the first-order bound there instead.
double score(Method m, const V& n, int k, bool bound)
{
    if (k < 0) {
        double best = 0;
        for (int c = 0; c < 6; ++c) best = std::max(best, score(m, n, c, bound));
        return best;
    }
    const Basis<float> ref = compute(m, n);
    const double um = float_u * component_magnitude(m, n, ref)[k];
    if (!(um > 0x1p-124)) return 0;
    const Basis<double> exact = exact_frame(m, n);
    if (m == Method::hughes_moller || m == Method::stark) {
        const auto all = adversarial::every_device(m, n, k, component(exact, k), um);
        return bound ? all.bound : all.worst;
    }
    if (bound) return adversarial::first_order_bound(m, n, false)[k] / um;
    double best = 0;
    for (int dir : {-1, 1})
        for (bool fuse : {false, true})
            best = std::max(
                best, std::abs(component(adversarial::worst_frame(m, n, k, dir, fuse), k) - component(exact, k)) / um);
    return best;
}

struct Search {
    Method method;
    int component;
    double z0, z_sign; // z = z0 + z_sign * t, t log-uniform in [2^-t_lo, 2^-t_hi]; z uniform for z_sign 0
    double t_lo, t_hi;
    long samples;
    bool bound;
    const char* what;
};

V sample(const Search& s, std::mt19937_64& g)
{
    std::uniform_real_distribution<double> U(0, 1);
    const double phi = 2 * M_PI * U(g);
    const double u = U(g), t = std::exp2(-(s.t_hi + (s.t_lo - s.t_hi) * u));
    const double z = s.z_sign == 0 ? 2 * u - 1 : s.z0 + s.z_sign * t;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    return V(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
}

void run(const Search& s, std::uint64_t seed)
{
    std::mt19937_64 g(seed);
    V best(0, 0, 1);
    double value = 0;
    for (long i = 0; i < s.samples; ++i) {
        const V n = sample(s, g);
        const double v = score(s.method, n, s.component, s.bound);
        if (v > value) value = v, best = n;
    }
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> U(0, 1);
    for (long i = 0; i < s.samples / 2; ++i) {
        const double step = std::exp2(-10 - 14 * U(g));
        const double x = best.x * (1 + step * normal(g)), y = best.y * (1 + step * normal(g)),
                     z = best.z * (1 + step * normal(g));
        const double l = std::sqrt(x * x + y * y + z * z);
        const V n(float(x / l), float(y / l), float(z / l));
        const double v = score(s.method, n, s.component, s.bound);
        if (v > value) value = v, best = n;
    }
    std::printf("V(%af, %af, %af), // %s %s %.2f\n", best.x, best.y, best.z, std::string(name(s.method)).c_str(),
                s.what, value);
}

} // namespace

int main(int argc, char** argv)
{
    // One method's searches only, by name: /tmp/ts continuous.
    const std::string only = argc > 1 ? argv[1] : "";
    // z next to 1, -1 or just below 0: the poles for the Frisvad family's
    // b = x y a, 1 + z just below 1 for frisvad's, z - t a for continuous.
    const Search searches[] = {
        {Method::branchless, 1, 1, -1, 24, 8, 1500000, false, "b, north: models"},
        {Method::branchless, 1, -1, 1, 24, 8, 1500000, false, "b, south: models"},
        {Method::frisvad, 1, 0, -1, 30, 18, 1000000, false, "b: models"},
        {Method::hughes_moller, 1, 0, 0, 0, 0, 30000, false, "b1y: every driver"},
        {Method::stark, 5, 0, 0, 0, 0, 30000, false, "b2z: every driver"},
        {Method::continuous, 0, 0, -1, 26, 18, 3000000, false, "b1x: models"},
        {Method::continuous, 4, 0, -1, 26, 18, 3000000, false, "b2y: models"},
        {Method::continuous, 0, 0, -1, 26, 18, 3000000, false, "b1x: models"},
        {Method::continuous, 4, 0, -1, 26, 18, 3000000, false, "b2y: models"},
        {Method::branchless, 1, -1, 1, 24, 4, 300000, true, "b: bound"},
        {Method::frisvad, 1, 0, -1, 24, 10, 300000, true, "b: bound"},
        {Method::hughes_moller, -1, 1, -1, 24, 8, 10000, true, "every driver's bound"},
        {Method::stark, -1, 1, -1, 24, 8, 10000, true, "every driver's bound"},
        {Method::continuous, 0, 0, -1, 26, 18, 300000, true, "b1x: bound"},
    };
    std::uint64_t seed = 1;
    for (const Search& s : searches) {
        const std::uint64_t this_seed = seed++;
        if (only.empty() || only == name(s.method)) run(s, this_seed);
    }
}
