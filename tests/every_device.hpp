// every_device.hpp — hughes-moller and stark as every conforming Vulkan driver
// may run them at one input (test_tolerance.cpp; docs/tolerance.md has the
// derivation these are checked against).
//
// The greedy models of adversarial_driver.hpp push each rounding the way the
// derivative says; but where an exact result sits on its float grid depends
// on the roundings before it, so the worst driver at an input may round some
// operations the other way. Here a depth-first walk goes over every choice
// Vulkan allows: each + - * either float neighbour of its exact result, each
// inversesqrt any float within 2 ULP, each a*b - c*d of a cross product and
// the dot product's two squares unfused or with either product fused ("any
// order, any contraction"; the dot product's third term is an exact zero in
// both methods, so its order adds nothing). Two results per component:
//   worst  the largest |device - exact| over all those drivers: the strongest
//          model there is at that input;
//   bound  a first-order bound for every one of them: per operation, the
//          farthest any driver's result lies above and below that driver's
//          own exact result, times the derivative, summed in each direction.
//          Unlike first_order_bound it sees where results land on their
//          grid (a sum of floats next to 1, a product of two floats next to
//          1: docs/tolerance.md), so it is far tighter there.
// Only for these two methods: their formulas have 30-40 operations with two
// to nine choices each, a few thousand drivers per component.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "adversarial_driver.hpp"

namespace onb::adversarial {

class EveryDevice {
public:
    // The tape interface that normalize, cross, hughes_moller and stark use.
    F value(float v) { return node(Kind::fixed, {v}, {}); }
    F neg(F a) { return node(Kind::neg, {-a.v}, {a.id}); }
    F mul(F a, F b) { return rounded(Kind::mul, double(a.v) * b.v, 0, {a.id, b.id}); }
    F rsqrt(F a);
    F msub(F a, F b, F c, F d) { return two_products(a, b, c, d, -1); }
    F dot(const F (&v)[3]);

    struct Result {
        double worst = 0, bound = 0;  // in u times the component's magnitude
        std::array<float, 6> frame{}; // the worst driver's frame
        long drivers = 0;
    };
    // Every driver of `formula` (a callable taking EveryDevice& and returning
    // Out) for component k, whose exact value and u * magnitude are given.
    template <class Formula>
    Result search(const Formula& formula, int k, double exact, double um);

private:
    enum class Kind { fixed, neg, choice, sum, mul, fma, rsqrt };
    struct Slot {
        Kind kind;
        std::array<int, 3> parents;
        int parent_count, option_count, sign;
        std::array<float, 12> options;
        double hi, lo; // the exact result, a double-double
    };
    F node(Kind kind, std::initializer_list<float> options, std::initializer_list<int> parents);
    F rounded(Kind kind, double hi, double lo, std::initializer_list<int> parents, int sign = 1);
    F take(Slot& s);
    F two_products(F a, F b, F c, F d, int sign);
    void start() { pos_ = 0; }
    std::vector<double> adjoints(int target) const;
    void walk_extremes(std::vector<double>& up, std::vector<double>& down) const;

    std::vector<Slot> slots_;
    std::vector<int> choice_;  // per slot: the option this run takes
    std::vector<char> free_;   // per slot: in the component's cone
    std::vector<float> value_; // per slot: this run's result
    std::size_t pos_ = 0;
};

inline F EveryDevice::take(Slot& s)
{
    const std::size_t i = pos_++;
    if (i < slots_.size()) {
        slots_[i] = s;
    } else {
        slots_.push_back(s);
        choice_.push_back(0);
        free_.push_back(0);
        value_.push_back(0);
    }
    const int c = free_[i] ? std::min(choice_[i], s.option_count - 1) : 0;
    value_[i] = s.options[std::size_t(c)];
    return {int(i), value_[i]};
}

inline F EveryDevice::node(Kind kind, std::initializer_list<float> options, std::initializer_list<int> parents)
{
    Slot s{kind, {-1, -1, -1}, int(parents.size()), 0, 1, {}, 0, 0};
    std::copy(parents.begin(), parents.end(), s.parents.begin());
    for (float o : options)
        if (std::find(s.options.begin(), s.options.begin() + s.option_count, o) == s.options.begin() + s.option_count)
            s.options[std::size_t(s.option_count++)] = o;
    return take(s);
}

// Either float neighbour of hi + lo.
inline F EveryDevice::rounded(Kind kind, double hi, double lo, std::initializer_list<int> parents, int sign)
{
    Slot s{kind, {-1, -1, -1}, int(parents.size()), 0, sign, {}, hi, lo};
    std::copy(parents.begin(), parents.end(), s.parents.begin());
    for (int dir : {-1, 1}) {
        const float f = round_directed(hi, lo, dir);
        if (s.option_count == 0 || s.options[0] != f) s.options[std::size_t(s.option_count++)] = f;
    }
    return take(s);
}

// Every float within 2 ULP of 1/sqrt(a) (the greedy models' widest()).
inline F EveryDevice::rsqrt(F a)
{
    const double r = 1.0 / std::sqrt(double(a.v));
    Slot s{Kind::rsqrt, {a.id, -1, -1}, 1, 0, 1, {}, r, 0};
    if (!std::isfinite(r)) {
        s.options[0] = float(r), s.option_count = 1;
        return take(s);
    }
    for (float f = widest(r, 2.0, -1); f <= widest(r, 2.0, 1) && s.option_count < 12; f = std::nextafter(f, INFINITY))
        s.options[std::size_t(s.option_count++)] = f;
    return take(s);
}

// a*b + sign*c*d: unfused, or with a*b or c*d fused. Four slots whatever
// the choice (a placeholder for the product a fused variant leaves out), so
// a slot means the same operation in every driver.
inline F EveryDevice::two_products(F a, F b, F c, F d, int sign)
{
    const double ab = double(a.v) * b.v, cd = sign * (double(c.v) * d.v); // exact in double
    // Fusing a product that is a float already changes nothing.
    const bool fuse_ab = double(float(ab)) != ab, fuse_cd = double(float(cd)) != cd;
    const F how = node(Kind::choice, {0.f, fuse_ab ? 1.f : 0.f, fuse_cd ? 2.f : 0.f}, {});
    double hi, lo;
    if (how.v == 0.f) {
        const F p = mul(a, b), q = mul(c, d);
        two_sum(p.v, sign * double(q.v), hi, lo);
        return rounded(Kind::sum, hi, lo, {p.id, q.id, how.id}, sign);
    }
    if (how.v == 1.f) {
        node(Kind::fixed, {0.f}, {});
        const F q = mul(c, d);
        two_sum(ab, sign * double(q.v), hi, lo);
        return rounded(Kind::fma, hi, lo, {q.id, how.id}, sign);
    }
    const F p = mul(a, b);
    node(Kind::fixed, {0.f}, {});
    two_sum(cd, p.v, hi, lo);
    return rounded(Kind::fma, hi, lo, {p.id, how.id}, sign);
}

// v.v for a v with one exact-zero component (the case in both methods).
inline F EveryDevice::dot(const F (&v)[3])
{
    const int z = v[0].v == 0 ? 0 : v[1].v == 0 ? 1 : v[2].v == 0 ? 2 : -1;
    if (z < 0) throw std::logic_error("EveryDevice::dot: no zero component");
    const int i = z == 0 ? 1 : 0, j = z == 2 ? 1 : 2;
    return two_products(v[i], v[i], v[j], v[j], 1);
}

// d(slot target)/d(slot) over the last run (the first: every slot at its
// first option, products unfused).
inline std::vector<double> EveryDevice::adjoints(int target) const
{
    std::vector<double> g(pos_, 0.0);
    g[std::size_t(target)] = 1;
    for (int i = target; i >= 0; --i) {
        const Slot& s = slots_[std::size_t(i)];
        const double gi = g[std::size_t(i)];
        const auto p = [&](int j) { return std::size_t(s.parents[std::size_t(j)]); };
        if (gi == 0) continue;
        switch (s.kind) {
        case Kind::neg: g[p(0)] -= gi; break;
        case Kind::sum: g[p(0)] += gi, g[p(1)] += s.sign * gi; break;
        case Kind::mul: g[p(0)] += gi * value_[p(1)], g[p(1)] += gi * value_[p(0)]; break;
        case Kind::rsqrt: g[p(0)] += -0.5 * gi * std::pow(double(value_[p(0)]), -1.5); break;
        default: break; // fixed, choice; fma does not occur unfused
        }
    }
    return g;
}

// Per slot of the cone, the farthest option above and below this run's
// exact result.
inline void EveryDevice::walk_extremes(std::vector<double>& up, std::vector<double>& down) const
{
    for (std::size_t i = 0; i < pos_; ++i) {
        const Slot& s = slots_[i];
        if (!free_[i] || s.kind == Kind::fixed || s.kind == Kind::neg || s.kind == Kind::choice) continue;
        const auto [lo, hi] = std::minmax_element(s.options.begin(), s.options.begin() + s.option_count);
        up[i] = std::max(up[i], (double(*hi) - s.hi) - s.lo);
        down[i] = std::max(down[i], (s.hi - double(*lo)) + s.lo);
    }
}

template <class Formula>
EveryDevice::Result EveryDevice::search(const Formula& formula, int k, double exact, double um)
{
    std::fill(free_.begin(), free_.end(), 0);
    start();
    const int target = formula(*this).c[k].id;
    const std::size_t n = pos_;
    std::vector<int> stack{target};
    while (!stack.empty()) {
        const std::size_t i = std::size_t(stack.back());
        stack.pop_back();
        if (free_[i]) continue;
        free_[i] = 1;
        for (int j = 0; j < slots_[i].parent_count; ++j) stack.push_back(slots_[i].parents[std::size_t(j)]);
    }
    const std::vector<double> g = adjoints(target);
    // Per contraction pattern (a fused product's rounding moves to another
    // slot): each slot's farthest results up and down.
    std::map<std::vector<float>, std::pair<std::vector<double>, std::vector<double>>> extremes;
    std::fill(choice_.begin(), choice_.end(), 0);
    Result r;
    for (;;) {
        start();
        const Out o = formula(*this);
        const double e = std::abs(double(o.c[k].v) - exact) / um;
        if (r.drivers++ == 0 || e > r.worst) {
            r.worst = e;
            for (int c = 0; c < 6; ++c) r.frame[std::size_t(c)] = o.c[c].v;
        }
        std::vector<float> pattern;
        for (std::size_t i = 0; i < pos_; ++i)
            if (free_[i] && slots_[i].kind == Kind::choice) pattern.push_back(value_[i]);
        auto& [up, down] = extremes[pattern];
        up.resize(n, 0.0), down.resize(n, 0.0);
        walk_extremes(up, down);
        // The next driver: the last free slot with an option left moves on,
        // every free slot after it starts again.
        std::size_t i = pos_;
        while (i > 0 && (!free_[i - 1] || choice_[i - 1] + 1 >= slots_[i - 1].option_count)) choice_[--i] = 0;
        if (i == 0) break;
        ++choice_[i - 1];
    }
    for (const auto& [pattern, e] : extremes) {
        const auto& [up, down] = e;
        double pos = 0, neg = 0;
        for (std::size_t i = 0; i < n; ++i) {
            pos += g[i] > 0 ? g[i] * up[i] : -g[i] * down[i];
            neg += g[i] > 0 ? g[i] * down[i] : -g[i] * up[i];
        }
        r.bound = std::max(r.bound, std::max(pos, neg) / um);
    }
    return r;
}

// Method m (hughes-moller or stark) at n, component k: every driver.
inline EveryDevice::Result every_device(Method m, const vec3<float>& n, int k, double exact, double um)
{
    EveryDevice d;
    if (m == Method::stark) return d.search([&](EveryDevice& t) { return stark(t, n); }, k, exact, um);
    if (m == Method::hughes_moller) return d.search([&](EveryDevice& t) { return hughes_moller(t, n); }, k, exact, um);
    throw std::logic_error("every_device: hughes-moller and stark only");
}

} // namespace onb::adversarial
