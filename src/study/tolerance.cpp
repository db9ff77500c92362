#include "study/tolerance.hpp"

#include <algorithm>
#include <cmath>

namespace onb::study {

namespace {
// Frisvad-shaped frames: b1 = (1 -+ x^2 a, -+xya, -+x), b2 = (-+xya, +-1 -+ y^2 a, -y).
std::array<double, 6> frisvad_shape(double x, double y, double a)
{
    const double A = std::abs(a);
    return {1 + x * x * A, std::abs(x * y) * A, 0, std::abs(x * y) * A, 1 + y * y * A, 0};
}

// The magnitude of cross(p, q) per component.
vec3<double> cross_magnitude(const vec3<double>& p, const vec3<double>& q)
{
    const vec3<double> P = glm::abs(p), Q = glm::abs(q);
    return {P.y * Q.z + P.z * Q.y, P.z * Q.x + P.x * Q.z, P.x * Q.y + P.y * Q.x};
}
} // namespace

std::array<double, 6> component_magnitude(Method m, const vec3<float>& nf, const Basis<float>& ref)
{
    const vec3<double> n(nf);
    const double x = n.x, y = n.y, z = n.z;
    switch (m) {
    case Method::branchless:
    case Method::branchless_exact:
    case Method::revised: // both divide by 1 + |z|, each hemisphere its own way
        return frisvad_shape(x, y, 1.0 / (1.0 + std::abs(z)));
    case Method::frisvad:
    case Method::frisvad_max: {
        const double t = m == Method::frisvad ? double(-0.9999999f) : double(-0.99998796f);
        if (z < t) return {0, 0, 0, 0, 0, 0}; // constants
        return frisvad_shape(x, y, 1.0 / (1.0 + z));
    }
    case Method::continuous: {
        const double rho2 = x * x + y * y;
        if (z < 0 && float(rho2) < 7.88860905e-31f) return {0, 0, 0, 0, 0, 0}; // a = 0: exact
        const double A = z < 0 ? (1 - z) / rho2 : 1.0 / (1.0 + z);
        // The smaller square's component is 1 + t a; the other 1 + t' a in
        // the north, z - t a in the south; which is which as the method
        // decides, in float.
        const bool xbig = nf.x * nf.x > nf.y * nf.y;
        const double v = std::min(x * x, y * y) * A, r = 1 + v;
        const double o = z < 0 ? std::abs(z) + v : 1 + std::max(x * x, y * y) * A;
        const double b = std::abs(x * y) * A;
        return {xbig ? o : r, b, 0, b, xbig ? r : o, 0};
    }
    case Method::hughes_moller: {
        // b2 = v * r (normalised: magnitude |b2|), b1 = cross(b2, n).
        const vec3<double> b2(ref.b2);
        const vec3<double> c = cross_magnitude(b2, n);
        return {c.x, c.y, c.z, std::abs(b2.x), std::abs(b2.y), std::abs(b2.z)};
    }
    case Method::stark: {
        const vec3<double> b1(ref.b1);
        const vec3<double> c = cross_magnitude(n, b1);
        return {std::abs(b1.x), std::abs(b1.y), std::abs(b1.z), c.x, c.y, c.z};
    }
    }
    return {};
}

Basis<double> exact_frame(Method m, const vec3<float>& nf)
{
    const vec3<double> n(nf);
    if (m != Method::continuous) return compute(m, n);
    // continuous, with the float formula's decisions (onb.hpp's continuous).
    const bool south = nf.z < 0;
    const float dfloat = south ? nf.x * nf.x + nf.y * nf.y : 1.0f + nf.z;
    const double xx = n.x * n.x, yy = n.y * n.y;
    const double d = south ? xx + yy : 1 + n.z;
    const double a = dfloat < 7.88860905e-31f ? 0 : (south ? n.z - 1 : -1) / d;
    const double b = n.x * n.y * a;
    const bool xbig = nf.x * nf.x > nf.y * nf.y;
    const double r = 1 + (xbig ? yy : xx) * a;
    const double o = south ? n.z - (xbig ? yy : xx) * a : 1 + (xbig ? xx : yy) * a;
    return {{xbig ? o : r, b, -n.x}, {b, xbig ? r : o, -n.y}};
}

double derived_count(Method m)
{
    return info(m).tolerance_count;
}

double tolerance_factor(Method m)
{
    return derived_count(m) + 0.01;
}

std::array<double, 6> vulkan_tolerance(Method m, const vec3<float>& n, const Basis<float>& ref)
{
    auto t = component_magnitude(m, n, ref);
    const Basis<double> exact = exact_frame(m, n);
    for (int k = 0; k < 6; ++k) {
        const double r = k < 3 ? ref.b1[k] : ref.b2[k - 3], e = k < 3 ? exact.b1[k] : exact.b2[k - 3];
        t[k] = t[k] * tolerance_factor(m) * float_u + std::abs(r - e);
    }
    return t;
}

} // namespace onb::study
