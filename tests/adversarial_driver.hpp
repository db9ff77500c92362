// adversarial_driver.hpp — each onb method as the worst conforming Vulkan
// driver may run it (test_tolerance.cpp; docs/tolerance.md derives the bound
// these models are held to).
//
// Vulkan's precision rules (spec appendix "Precision and Operation of SPIR-V
// Instructions"), for 32-bit floats without RoundingModeRTE/RTZ:
//   + - *   correctly rounded with an implementation-defined rounding mode:
//           either neighbour of the exact result, per operation;
//   /       within 2.5 ULP of the exact quotient;
//   inversesqrt  within 2 ULP;
//   a*b + c may be contracted into one fma (one rounding of the exact value).
// A model evaluates a method's formula in onb.glsl's order on a tape, then
// again with every operation's result moved to the end of its allowed range
// that pushes one chosen component of the frame up (or down): the direction
// of each operation is the sign of that component's derivative with respect
// to it (reverse mode over the first evaluation). With `fuse`, every
// multiply-add of the formula is contracted instead.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "onb/method.hpp"

namespace onb::adversarial {

enum class Op { value, add, sub, mul, div, fma, rsqrt, copy };

struct Node {
    Op op;
    int a = -1, b = -1, c = -1;
    float v = 0;
};

// The float next to the exact value hi + lo (a double-double) in direction
// `dir` (+1 up, -1 down); the value itself when it is a float.
inline float round_directed(double hi, double lo, int dir)
{
    float f = float(hi);
    // Below float's normal range the error is absolute, not relative: not
    // modelled (docs/tolerance.md: denormals are not covered).
    if (std::abs(hi) < 0x1p-126) return f;
    const double above = (double(f) - hi) - lo; // sign of f - exact (f - hi is exact)
    if (dir > 0 && above < 0) f = std::nextafter(f, INFINITY);
    if (dir < 0 && above > 0) f = std::nextafter(f, -INFINITY);
    return f;
}

// The spec's ulp(x) for float: the smallest spacing around x (the lower
// binade's at a power of two).
inline double spec_ulp(double x)
{
    return std::ldexp(1.0, std::ilogb(std::abs(x) * (1 - 0x1p-40)) - 23);
}

// The float farthest from x in direction `dir` within `ulps` ULP of x (x
// known to about 2^-52 relative, far inside the margin).
inline float widest(double x, double ulps, int dir)
{
    if (!std::isfinite(x) || x == 0 || std::abs(x) < 0x1p-125) return float(x);
    const double t = x + dir * ulps * spec_ulp(x) * (1 - 0x1p-30);
    float f = float(t);
    if (dir > 0 && double(f) > t) f = std::nextafter(f, -INFINITY);
    if (dir < 0 && double(f) < t) f = std::nextafter(f, INFINITY);
    return f;
}

inline void two_sum(double a, double b, double& s, double& e)
{
    s = a + b;
    const double bb = s - a;
    e = (a - (s - bb)) + (b - bb);
}

class Tape {
public:
    struct F {
        int id;
        float v;
    };
    // Evaluation 1: round to nearest (dirs empty). Evaluation 2: node i
    // rounds towards dirs[i].
    void start(const std::vector<int>* dirs, bool fuse)
    {
        nodes_.clear();
        dirs_store_ = dirs ? *dirs : std::vector<int>();
        dirs = dirs ? &dirs_store_ : nullptr;
        dirs_ = dirs;
        fuse_ = fuse;
    }
    bool fuse() const { return fuse_; }
    const std::vector<Node>& nodes() const { return nodes_; }

    F value(float v) { return push({Op::value, -1, -1, -1, v}); }
    F add(F a, F b) { return sum(Op::add, a, b, double(b.v)); }
    F sub(F a, F b) { return sum(Op::sub, a, b, -double(b.v)); }
    F mul(F a, F b)
    {
        const int d = dir();
        return push({Op::mul, a.id, b.id, -1, round_directed(double(a.v) * b.v, 0, d)});
    }
    F div(F a, F b)
    {
        const int d = dir();
        const double q = double(a.v) / b.v;
        return push({Op::div, a.id, b.id, -1, d ? widest(q, 2.5, d) : a.v / b.v});
    }
    F rsqrt(F a)
    {
        const int d = dir();
        const double r = 1.0 / std::sqrt(double(a.v));
        return push({Op::rsqrt, a.id, -1, -1, d ? widest(r, 2.0, d) : 1.0f / std::sqrt(a.v)});
    }
    // a*b + c: contracted into one rounding when fusing, else two.
    F madd(F a, F b, F c)
    {
        if (!fuse_) return add(mul(a, b), c);
        const int d = dir();
        double s, e;
        two_sum(double(a.v) * b.v, c.v, s, e);
        return push({Op::fma, a.id, b.id, c.id, d ? round_directed(s, e, d) : std::fma(a.v, b.v, c.v)});
    }
    // a*b - c*d (a cross product's component): the second product fused.
    F msub(F a, F b, F c, F d) { return fuse_ ? madd(a, b, neg(mul(c, d))) : sub(mul(a, b), mul(c, d)); }
    // dot(v, v) in onb.glsl's order, x first.
    F dot(const F (&v)[3]) { return madd(v[2], v[2], madd(v[1], v[1], mul(v[0], v[0]))); }
    F neg(F a) { return push({Op::mul, a.id, value(-1).id, -1, -a.v}); }
    F select(bool first, F a, F b) { return push({Op::copy, first ? a.id : b.id, -1, -1, first ? a.v : b.v}); }

    // d(target)/d(node) for every node, from this evaluation's values.
    std::vector<double> adjoints(int target) const
    {
        std::vector<double> g(nodes_.size(), 0.0);
        g[target] = 1;
        for (int i = target; i >= 0; --i) {
            const Node& n = nodes_[i];
            const double gi = g[i];
            if (gi == 0) continue;
            auto v = [&](int k) { return double(nodes_[k].v); };
            switch (n.op) {
            case Op::value: break;
            case Op::add: g[n.a] += gi, g[n.b] += gi; break;
            case Op::sub: g[n.a] += gi, g[n.b] -= gi; break;
            case Op::mul: g[n.a] += gi * v(n.b), g[n.b] += gi * v(n.a); break;
            case Op::div: g[n.a] += gi / v(n.b), g[n.b] -= gi * v(n.a) / (v(n.b) * v(n.b)); break;
            case Op::fma: g[n.a] += gi * v(n.b), g[n.b] += gi * v(n.a), g[n.c] += gi; break;
            case Op::rsqrt: g[n.a] += -0.5 * gi * std::pow(v(n.a), -1.5); break;
            case Op::copy: g[n.a] += gi; break;
            }
        }
        return g;
    }

private:
    int dir() const
    {
        if (!dirs_) return 0;
        const std::size_t i = nodes_.size();
        return i < dirs_->size() ? (*dirs_)[i] : 1;
    }
    F sum(Op op, F a, F b, double bv)
    {
        const int d = dir();
        double s, e;
        two_sum(a.v, bv, s, e);
        const float rne = op == Op::add ? a.v + b.v : a.v - b.v;
        return push({op, a.id, b.id, -1, d ? round_directed(s, e, d) : rne});
    }
    F push(Node n)
    {
        nodes_.push_back(n);
        return {int(nodes_.size()) - 1, n.v};
    }
    std::vector<Node> nodes_;
    std::vector<int> dirs_store_;
    const std::vector<int>* dirs_ = nullptr;
    bool fuse_ = false;
};

using F = Tape::F;

// The frame's six components (b1x b1y b1z b2x b2y b2z) as tape nodes.
struct Out {
    F c[6];
};

// onb.glsl's formulas, operation for operation.
inline Out branchless(Tape& t, const vec3<float>& n)
{
    const F x = t.value(n.x), y = t.value(n.y), z = t.value(n.z);
    const F s = t.value(std::copysign(1.0f, n.z));
    const F a = t.div(t.value(-1), t.add(s, z));
    const F b = t.mul(t.mul(x, y), a);
    return {{t.madd(t.mul(t.mul(s, x), x), a, t.value(1)), t.mul(s, b), t.neg(t.mul(s, x)), b,
             t.madd(t.mul(y, y), a, s), t.neg(y)}};
}

inline Out revised(Tape& t, const vec3<float>& n)
{
    const F x = t.value(n.x), y = t.value(n.y), z = t.value(n.z), one = t.value(1);
    if (n.z < 0) {
        const F a = t.div(one, t.sub(one, z));
        const F b = t.mul(t.mul(x, y), a);
        return {{t.madd(t.neg(t.mul(x, x)), a, one), t.neg(b), x, b, t.madd(t.mul(y, y), a, t.value(-1)), t.neg(y)}};
    }
    const F a = t.div(one, t.add(one, z));
    const F b = t.mul(t.mul(t.neg(x), y), a);
    return {{t.madd(t.neg(t.mul(x, x)), a, one), b, t.neg(x), b, t.madd(t.neg(t.mul(y, y)), a, one), t.neg(y)}};
}

inline Out frisvad_below(Tape& t, const vec3<float>& n, float threshold)
{
    const F x = t.value(n.x), y = t.value(n.y), z = t.value(n.z), one = t.value(1);
    if (n.z < threshold) {
        const F zero = t.value(0), m1 = t.value(-1);
        return {{zero, m1, zero, m1, zero, zero}};
    }
    const F a = t.div(one, t.add(one, z));
    const F b = t.mul(t.mul(t.neg(x), y), a);
    return {{t.madd(t.neg(t.mul(x, x)), a, one), b, t.neg(x), b, t.madd(t.neg(t.mul(y, y)), a, one), t.neg(y)}};
}
inline Out frisvad(Tape& t, const vec3<float>& n)
{
    return frisvad_below(t, n, -0.9999999f);
}
inline Out frisvad_max(Tape& t, const vec3<float>& n)
{
    return frisvad_below(t, n, -0.99998796f);
}

inline Out continuous(Tape& t, const vec3<float>& n)
{
    const F x = t.value(n.x), y = t.value(n.y), z = t.value(n.z), one = t.value(1);
    const bool south = n.z < 0;
    const F xx = t.mul(x, x), yy = t.mul(y, y);
    const F d = t.select(south, t.add(xx, yy), t.add(one, z));
    const F m = t.select(south, t.sub(z, one), t.value(-1));
    const F a = t.select(d.v < 7.88860905e-31f, t.value(0), t.div(m, d));
    const F b = t.mul(t.mul(x, y), a);
    const bool xbig = xx.v > yy.v;
    const F lo = t.select(xbig, yy, xx), hi = t.select(xbig, xx, yy);
    // r = 1 + v and o = z - v share v = lo * a unless both are contracted.
    const F v = t.mul(lo, a);
    const F r = t.fuse() ? t.madd(lo, a, one) : t.add(one, v);
    const F o = t.select(south, t.fuse() ? t.madd(t.neg(lo), a, z) : t.sub(z, v), t.madd(hi, a, one));
    return {{t.select(xbig, o, r), b, t.neg(x), b, t.select(xbig, r, o), t.neg(y)}};
}

// v * inversesqrt(dot(v, v)). These three and the two methods below are
// templates: every_device.hpp runs the same formulas over every conforming
// rounding.
template <class T>
void normalize(T& t, F (&v)[3])
{
    const F d = t.dot(v);
    const F r = t.rsqrt(d);
    for (F& c : v) c = t.mul(c, r);
}

template <class T>
void cross(T& t, const F (&p)[3], const F (&q)[3], F (&out)[3])
{
    out[0] = t.msub(p[1], q[2], p[2], q[1]);
    out[1] = t.msub(p[2], q[0], p[0], q[2]);
    out[2] = t.msub(p[0], q[1], p[1], q[0]);
}

template <class T>
Out hughes_moller(T& t, const vec3<float>& n)
{
    const F nn[3] = {t.value(n.x), t.value(n.y), t.value(n.z)};
    const F zero = t.value(0);
    F b2[3] = {zero, t.neg(nn[2]), nn[1]};
    if (std::abs(n.x) > std::abs(n.z)) b2[0] = t.neg(nn[1]), b2[1] = nn[0], b2[2] = zero;
    normalize(t, b2);
    F b1[3];
    cross(t, b2, nn, b1);
    return {{b1[0], b1[1], b1[2], b2[0], b2[1], b2[2]}};
}

template <class T>
Out stark(T& t, const vec3<float>& n)
{
    const vec3<float> m = glm::abs(n);
    const bool xs = m.x < m.y && m.x < m.z;
    const bool ys = !xs && m.y < m.z;
    const F nn[3] = {t.value(n.x), t.value(n.y), t.value(n.z)};
    const F e[3] = {t.value(xs ? 1.0f : 0.0f), t.value(ys ? 1.0f : 0.0f), t.value(xs || ys ? 0.0f : 1.0f)};
    F b1[3], b2[3];
    cross(t, nn, e, b1);
    normalize(t, b1);
    cross(t, nn, b1, b2);
    return {{b1[0], b1[1], b1[2], b2[0], b2[1], b2[2]}};
}

inline Out model(Method m, Tape& t, const vec3<float>& n)
{
    switch (m) {
    case Method::branchless: return branchless(t, n);
    case Method::revised: return revised(t, n);
    case Method::frisvad: return frisvad(t, n);
    case Method::hughes_moller: return hughes_moller(t, n);
    case Method::frisvad_max: return frisvad_max(t, n);
    case Method::stark: return stark(t, n);
    case Method::continuous: return continuous(t, n);
    // Its models are branchless's: an exact form is proven, not modelled
    // (tests/exact_proof.cpp, docs/tolerance.md).
    case Method::branchless_exact: return branchless(t, n);
    }
    return {};
}

// The second evaluation's tape and frame of `n`, every rounding pushing
// component `k` in direction `dir` (+1 or -1).
struct Worst {
    Tape tape;
    Basis<float> frame;
};

inline Worst worst_case(Method m, const vec3<float>& n, int k, int dir, bool fuse)
{
    Worst w;
    w.tape.start(nullptr, fuse);
    const Out first = model(m, w.tape, n);
    const std::vector<double> g = w.tape.adjoints(first.c[k].id);
    std::vector<int> dirs(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) dirs[i] = g[i] < 0 ? -dir : dir;
    w.tape.start(&dirs, fuse);
    const Out o = model(m, w.tape, n);
    w.frame = {{o.c[0].v, o.c[1].v, o.c[2].v}, {o.c[3].v, o.c[4].v, o.c[5].v}};
    return w;
}

inline Basis<float> worst_frame(Method m, const vec3<float>& n, int k, int dir, bool fuse)
{
    return worst_case(m, n, k, dir, fuse).frame;
}

// The first-order bound at one input: for each component, the sum over the
// formula's operations (onb.glsl's order, no contraction: contraction only
// removes roundings) of |d component / d operation| times the most the
// device and the reference may err there together. Each allowance is taken
// from the binade of that operation's exact result, not from 2u times its
// value (docs/tolerance.md):
//   + - *  device: one spacing of the result's binade (either neighbour);
//          reference: half a spacing (nearest);
//   /      device 2.5 ULP (spec_ulp); reference half a spacing;
//   inversesqrt  device 2 ULP; reference 1/sqrt(d) rounded twice: half a
//          spacing of sqrt(d), carried to r relatively, plus half of r's.
// The reference rounds exactly these operands, so it errs only where their
// result is not a float. The device's operands may differ from them: a
// forward pass carries each node's range over every conforming device
// (interval arithmetic on the exact results, widened by the allowance), and
// the device's allowance is the spacing (ULP) at the largest exact result
// that range allows; it is 0 only where exactness does not depend on the
// operands (a product with a constant power of two or 0, a sum with an exact
// zero, an exact operation on inputs and constants). Absolute: divide by u
// times the component's magnitude for a count.
inline double spacing(double v)
{
    return std::ldexp(1.0, std::max(std::ilogb(v), -126) - 23);
}

struct Allowance {
    std::vector<double> device, reference;
};

struct Range {
    double lo, hi;
    double mag() const { return std::max(std::abs(lo), std::abs(hi)); }
};

// The exact result's range from the operands' ranges (outward by 2^-50).
inline Range exact_range(Op op, const Range& a, const Range& b)
{
    double c[4];
    switch (op) {
    case Op::add: c[0] = a.lo + b.lo, c[1] = a.hi + b.hi, c[2] = c[0], c[3] = c[1]; break;
    case Op::sub: c[0] = a.lo - b.hi, c[1] = a.hi - b.lo, c[2] = c[0], c[3] = c[1]; break;
    case Op::mul: c[0] = a.lo * b.lo, c[1] = a.lo * b.hi, c[2] = a.hi * b.lo, c[3] = a.hi * b.hi; break;
    case Op::div:
        if (b.lo <= 0 && b.hi >= 0) return {-INFINITY, INFINITY};
        c[0] = a.lo / b.lo, c[1] = a.lo / b.hi, c[2] = a.hi / b.lo, c[3] = a.hi / b.hi;
        break;
    default: // rsqrt
        if (a.lo <= 0) return {0, INFINITY};
        c[0] = 1 / std::sqrt(a.hi), c[1] = 1 / std::sqrt(a.lo), c[2] = c[0], c[3] = c[1];
    }
    Range r{*std::min_element(c, c + 4), *std::max_element(c, c + 4)};
    r.lo -= std::abs(r.lo) * 0x1p-50, r.hi += std::abs(r.hi) * 0x1p-50;
    return r;
}

// The float next to x in direction dir, or x when it is a float.
inline double outward(double x, int dir)
{
    float f = float(x);
    if (dir < 0 && double(f) > x) f = std::nextafter(f, -INFINITY);
    if (dir > 0 && double(f) < x) f = std::nextafter(f, INFINITY);
    return f;
}

inline Allowance allowances(const std::vector<Node>& t)
{
    const std::size_t n = t.size();
    Allowance e{std::vector<double>(n), std::vector<double>(n)};
    // same: the node has the same value in every evaluation; zero: it is 0 in every one.
    std::vector<char> same(n), zero(n);
    std::vector<Range> range(n);
    auto v = [&](int k) { return double(t[k].v); };
    auto pow2_const = [&](int k) {
        int ex = 0;
        return t[k].op == Op::value && (t[k].v == 0 || std::abs(std::frexp(t[k].v, &ex)) == 0.5f);
    };
    for (std::size_t i = 0; i < n; ++i) {
        const Node& d = t[i];
        double hi = 0, lo = 0;
        bool exact_dev = false;
        switch (d.op) {
        case Op::value: same[i] = 1, zero[i] = d.v == 0, range[i] = {v(int(i)), v(int(i))}; continue;
        case Op::copy: same[i] = same[d.a], zero[i] = zero[d.a], range[i] = range[d.a]; continue;
        case Op::add:
        case Op::sub:
            two_sum(v(d.a), d.op == Op::add ? v(d.b) : -v(d.b), hi, lo);
            exact_dev = zero[d.a] || zero[d.b];
            zero[i] = zero[d.a] && zero[d.b];
            break;
        case Op::mul:
            hi = v(d.a) * v(d.b); // exact in double
            exact_dev = pow2_const(d.a) || pow2_const(d.b) || zero[d.a] || zero[d.b];
            zero[i] = zero[d.a] || zero[d.b];
            break;
        case Op::div: {
            const double q = v(d.a) / v(d.b);
            range[i] = exact_range(d.op, range[d.a], range[d.b]);
            if (q == 0 || !std::isfinite(q)) continue;
            e.device[i] = 2.5 * spec_ulp(range[i].mag());
            e.reference[i] = double(float(q)) == q ? 0 : 0.5 * spacing(q);
            range[i].lo -= e.device[i], range[i].hi += e.device[i];
            continue;
        }
        case Op::rsqrt: {
            const double s = std::sqrt(v(d.a)), r = 1 / s;
            range[i] = exact_range(d.op, range[d.a], range[d.a]);
            if (!std::isfinite(r) || r == 0) continue;
            e.device[i] = 2 * spec_ulp(range[i].mag());
            e.reference[i] = (double(float(s)) == s ? 0 : 0.5 * spacing(s) / s * r) + 0.5 * spacing(r);
            range[i].lo -= e.device[i], range[i].hi += e.device[i];
            continue;
        }
        default: continue; // fma: the bound is taken without contraction
        }
        const bool exact = lo == 0 && double(float(hi)) == hi;
        const bool operands_same = same[d.a] && same[d.b];
        same[i] = operands_same && exact;
        zero[i] = zero[i] || (same[i] && hi == 0);
        if (!exact) e.reference[i] = 0.5 * spacing(hi);
        if (same[i]) {
            range[i] = {hi, hi};
        } else if (operands_same) {
            // Inputs and constants only: the device picks one of the two
            // floats around this exact result (1 + z next to a pole is a
            // float or a midpoint: half a spacing at most).
            double dn = outward(hi, -1), up = outward(hi, 1);
            if (dn == hi && lo < 0) dn = std::nextafter(float(hi), -INFINITY);
            if (up == hi && lo > 0) up = std::nextafter(float(hi), INFINITY);
            e.device[i] = std::max((hi - dn) + lo, (up - hi) - lo);
            range[i] = {dn, up};
        } else if (zero[d.a] || zero[d.b]) {
            range[i] = zero[i]           ? Range{0, 0}
                       : zero[d.b]       ? range[d.a]
                       : d.op == Op::sub ? Range{-range[d.b].hi, -range[d.b].lo}
                                         : range[d.b];
        } else {
            range[i] = exact_range(d.op, range[d.a], range[d.b]);
            if (!exact_dev) e.device[i] = spacing(range[i].mag());
            // Either float neighbour of the exact result.
            range[i] = {outward(range[i].lo, -1), outward(range[i].hi, 1)};
        }
    }
    return e;
}

// With `reference` false, the device's part only: the bound on
// |device - exact| that docs/tolerance.md takes the supremum of.
inline std::array<double, 6> first_order_bound(Method m, const vec3<float>& n, bool reference = true)
{
    Tape t;
    t.start(nullptr, false);
    const Out o = model(m, t, n);
    const Allowance e = allowances(t.nodes());
    std::array<double, 6> out{};
    for (int k = 0; k < 6; ++k) {
        const std::vector<double> g = t.adjoints(o.c[k].id);
        for (std::size_t i = 0; i < g.size(); ++i)
            out[k] += std::abs(g[i]) * (e.device[i] + (reference ? e.reference[i] : 0));
    }
    return out;
}

} // namespace onb::adversarial
