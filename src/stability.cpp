#include "stability.hpp"

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "spirv.hpp"

namespace onb::stability {

namespace {

constexpr double pi = std::numbers::pi;
constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
constexpr float inf_f = std::numeric_limits<float>::infinity();

std::uint32_t bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

float from_bits(std::uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

bool agreement_ok(const Agreement& a, bool exact)
{
    return a.beyond_tolerance == 0 && (!exact || a.differing == 0);
}

} // namespace

// ---------------------------------------------------------------- arithmetic

std::vector<ArithResult> device_arith(gpu::Device& device, const std::vector<std::pair<float, float>>& pairs)
{
    if (pairs.empty()) return {};
    constexpr std::uint32_t local = 64;
    constexpr std::uint32_t poison = 0x7fa5a5a5u; // a signalling NaN no operation here produces
    const gpu::SpecConstant constants[] = {{0, local}};
    auto kernel = device.make_kernel(spirv::onb_stab_arith_comp, 2, sizeof(std::uint32_t), constants);
    std::vector<float> in;
    for (const auto& [a, b] : pairs) {
        in.push_back(a);
        in.push_back(b);
    }
    auto in_buf = device.make_buffer(in.size() * 4);
    auto out_buf = device.make_buffer(pairs.size() * 5 * 4);
    in_buf->write(in.data(), in.size() * 4);
    std::vector<std::uint32_t> out(pairs.size() * 5, poison);
    out_buf->write(out.data(), out.size() * 4);
    const auto groups = std::uint32_t((pairs.size() + local - 1) / local);
    const gpu::Dispatch d{kernel.get(), {in_buf.get(), out_buf.get()}, {std::uint32_t(pairs.size())}, groups};
    device.run({&d, 1});
    out_buf->read(out.data(), out.size() * 4);
    std::vector<ArithResult> r(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const std::uint32_t* w = &out[5 * i];
        for (int k = 0; k < 5; ++k)
            if (w[k] == poison) throw gpu::Error("device left arithmetic result " + std::to_string(i) + " unwritten");
        r[i] = {from_bits(w[0]), from_bits(w[1]), from_bits(w[2]), from_bits(w[3]), from_bits(w[4])};
    }
    return r;
}

std::vector<ArithResult> cpu_arith(const std::vector<std::pair<float, float>>& pairs)
{
    std::vector<ArithResult> r;
    for (const auto& [a, b] : pairs) {
        const float s = a + b;
        r.push_back({a * b, s, a / b, 1.0f / s, a});
    }
    return r;
}

namespace {
bool same_bits(const ArithResult& a, const ArithResult& b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}
} // namespace

// ---------------------------------------------------------------- Figure 1 and 2

DiscReport run_disc(FrameRunner& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                    std::size_t side)
{
    DiscReport report;
    report.side = side;
    const Normals normals = disc_grid(side);
    // disc_grid() drops the cells outside the disc; find each point's cell
    // again from x = 2 (j + 1/2) / side - 1 and y = 1 - 2 (i + 1/2) / side.
    std::vector<std::size_t> cell(normals.size());
    for (std::size_t k = 0; k < normals.size(); ++k) {
        const auto j = std::size_t(std::lround((double(normals[k].x) + 1.0) * double(side) / 2.0 - 0.5));
        const auto i = std::size_t(std::lround((1.0 - double(normals[k].y)) * double(side) / 2.0 - 0.5));
        cell[k] = i * side + j;
    }
    for (Method m : methods) {
        DiscMethod d{m, std::vector<float>(side * side, nan_f), {}, {}, bit_exact_required(tolerance_mode(info), m), false};
        const Frames frames = runner.compute(m, normals);
        d.agreement = compare(m, normals, frames, tolerance_mode(info));
        d.stats = error_stats(normals, frames);
        for (std::size_t k = 0; k < normals.size(); ++k) {
            const auto& f = frames[k];
            d.error[cell[k]] = all_finite(f.b1) && all_finite(f.b2) ? float(frame_error(normals[k], f.b1, f.b2))
                                                                    : inf_f;
        }
        d.pass = agreement_ok(d.agreement, d.must_be_bit_exact);
        report.methods.push_back(std::move(d));
    }
    return report;
}

Figure2 run_figure2(gpu::Device& device, std::size_t points)
{
    Figure2 f;
    std::vector<std::pair<float, float>> pairs;
    const double lo = -1.0 + 3e-8, hi = -1.0 + 5e-7;
    for (std::size_t i = 0; i < points; ++i) {
        const double z = points > 1 ? lo + (hi - lo) * double(i) / double(points - 1) : lo;
        f.z.push_back(z);
        f.dbl.push_back(1.0 / (1.0 + z));
        pairs.emplace_back(1.0f, float(z));
    }
    const auto dev = device_arith(device, pairs);
    const auto cpu = cpu_arith(pairs);
    f.allowed_ulp = device.info().is_lavapipe() ? 0 : 3;
    for (std::size_t i = 0; i < points; ++i) {
        f.single.push_back(dev[i].reciprocal_of_sum);
        f.ratio.push_back(f.dbl[i] / double(dev[i].reciprocal_of_sum));
        f.max_ulp = std::max(f.max_ulp, ulp_distance(dev[i].reciprocal_of_sum, cpu[i].reciprocal_of_sum));
    }
    f.device_matches_cpu = f.max_ulp <= f.allowed_ulp;
    return f;
}

// ---------------------------------------------------------------- seams

Singularity singularity(Method m)
{
    switch (m) {
    case Method::branchless:
    case Method::revised: return Singularity::none_equator_seam;
    case Method::frisvad:
    case Method::frisvad_max:
    case Method::continuous: return Singularity::south_pole;
    case Method::hughes_moller: return Singularity::planes_x_eq_z;
    case Method::stark: return Singularity::smallest_component;
    }
    return Singularity::none_equator_seam;
}

std::string describe(Singularity s)
{
    switch (s) {
    case Singularity::none_equator_seam: return "no singular point; seam at the equator z = 0";
    case Singularity::south_pole: return "singular point at -z; no seam";
    case Singularity::planes_x_eq_z: return "no singular point; seams at |x| = |z|";
    case Singularity::smallest_component: return "no singular point; seams where the two smallest |components| tie";
    }
    return "?";
}

double turn_angle(const glm::vec3& n, const Basis<float>& f, const glm::vec3& n2, const Basis<float>& f2)
{
    // Rows of F = [b1 b2 n]^T and F'; R = F' F^T, R_ij = F'_i . F_j.
    const glm::dvec3 a[3] = {glm::dvec3(f.b1), glm::dvec3(f.b2), glm::dvec3(n)};
    const glm::dvec3 b[3] = {glm::dvec3(f2.b1), glm::dvec3(f2.b2), glm::dvec3(n2)};
    double r[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = glm::dot(b[i], a[j]);
    // cos from the trace, sin from the skew part: accurate at 0 and at pi,
    // where acos of the trace alone loses half the digits.
    const double c = (r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0;
    const double sx = r[2][1] - r[1][2], sy = r[0][2] - r[2][0], sz = r[1][0] - r[0][1];
    const double s = std::sqrt(sx * sx + sy * sy + sz * sz) / 2.0;
    return std::atan2(s, c);
}

namespace {
// Angle of n from the method's singular set (radians): the -z pole, or the
// nearest seam.
double distance_from_seam(Singularity s, const glm::dvec3& n)
{
    switch (s) {
    case Singularity::none_equator_seam: return std::asin(std::min(1.0, std::abs(n.z)));
    case Singularity::south_pole: return std::acos(std::clamp(-n.z, -1.0, 1.0));
    case Singularity::planes_x_eq_z:
        return std::asin(std::min(1.0, std::abs(std::abs(n.x) - std::abs(n.z)) / std::numbers::sqrt2));
    case Singularity::smallest_component: {
        double m[3] = {std::abs(n.x), std::abs(n.y), std::abs(n.z)};
        std::sort(m, m + 3);
        return std::asin(std::min(1.0, (m[1] - m[0]) / std::numbers::sqrt2));
    }
    }
    return 0;
}

// The largest turn per radian moved of the method's frame field at angle
// `dist` from its singular set, off the seams (docs/stability.md):
// Frisvad's field is the minimal rotation from +z, turning
// sqrt(1 + tan^2(theta/2)) <= 1 / sin(eps/2) at eps from -z (eps shrinks by
// up to delta along the step); branchless and revised use it, or its mirror,
// only on their own hemisphere (eps >= 90 deg: sqrt 2); Hughes-Moller's two
// fields turn about the z or x axis, sqrt(1 + (n_axis / rho)^2) <= sqrt 2 in
// their regions; Stark's turns about the axis of the smallest component,
// |n_e| <= 1/sqrt 3, so at most sqrt(3/2).
double smooth_rate(Singularity s, double dist, double delta)
{
    switch (s) {
    case Singularity::south_pole: return 1.0 / std::sin((dist - delta) / 2.0);
    case Singularity::none_equator_seam:
    case Singularity::planes_x_eq_z: return std::numbers::sqrt2;
    case Singularity::smallest_component: return std::sqrt(1.5);
    }
    return 0;
}

// The seam law at n = (cos phi, sin phi, +-0): the northern and southern
// frames differ by a turn of acos(-cos 2 phi) about n, 180 deg - 2 phi for
// phi in [0, 90 deg] (folded into [0, 180 deg] elsewhere).
double equator_law(double phi)
{
    return std::acos(std::clamp(-std::cos(2.0 * phi), -1.0, 1.0));
}
} // namespace

SeamReport run_seams(FrameRunner& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                     const SeamOptions& o)
{
    SeamReport report;
    report.options = o;
    const double delta = o.delta, cap = o.cap_degrees * pi / 180.0;
    // Bounds (docs/stability.md derives them). Across the equator the turn
    // is the seam law within sqrt(2) delta (the southern field turns at most
    // sqrt 2 per radian there) plus 1e-6 rad of float noise, ten times the
    // largest the frames' 1.2e-7 orthonormality error can cause. Off the
    // seams, each field turns at most smooth_rate(n) per radian moved; 1%
    // slack covers the float noise (largest relative effect: Frisvad's
    // 1.6e-5 frame error at the edge of a 5 deg cap, 0.2%).
    report.equator_law_tolerance = std::numbers::sqrt2 * delta + 1e-6;
    report.smooth_law_tolerance = 0.01;

    const std::size_t W = o.width, H = o.height, cells = W * H;
    // Blocks of `cells` normals: n, then its neighbours north, south, east, west.
    Normals normals(5 * cells);
    std::vector<glm::dvec3> exact(cells);
    const double cd = std::cos(delta), sd = std::sin(delta);
    for (std::size_t r = 0; r < H; ++r) {
        const double lat = H > 1 ? pi * (double(r) / double(H - 1) - 0.5) : 0.0;
        for (std::size_t c = 0; c < W; ++c) {
            const double lon = 2.0 * pi * (double(c) + 0.5) / double(W) - pi;
            const glm::dvec3 n(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
            const glm::dvec3 east(-std::sin(lon), std::cos(lon), 0.0);
            const glm::dvec3 north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
            const std::size_t k = r * W + c;
            exact[k] = n;
            normals[k] = glm::vec3(n);
            normals[cells + k] = glm::vec3(cd * n + sd * north);
            normals[2 * cells + k] = glm::vec3(cd * n - sd * north);
            normals[3 * cells + k] = glm::vec3(cd * n + sd * east);
            normals[4 * cells + k] = glm::vec3(cd * n - sd * east);
        }
    }
    const std::size_t equator_row = (H - 1) / 2;
    const bool has_equator_row = H % 2 == 1;

    for (Method m : methods) {
        SeamMethod s;
        s.method = m;
        s.must_be_bit_exact = bit_exact_required(tolerance_mode(info), m);
        s.turn.assign(cells, 0.0f);
        s.adjacent_turn.assign(cells, 0.0f);
        const Frames frames = runner.compute(m, normals);
        s.agreement = compare(m, normals, frames, tolerance_mode(info));
        const Singularity sing = singularity(m);
        for (std::size_t k = 0; k < cells; ++k) {
            double t = 0;
            for (int d = 1; d <= 4; ++d) {
                const std::size_t k2 = std::size_t(d) * cells + k;
                const double a = turn_angle(normals[k], frames[k], normals[k2], frames[k2]);
                t = std::max(t, std::isnan(a) ? pi : a); // a non-finite frame counts as a full jump
            }
            s.turn[k] = float(t);
            const glm::dvec3& n = exact[k];
            const double dist = distance_from_seam(sing, n);
            if (t > s.max_turn) s.max_turn = t, s.max_turn_at = n;
            const bool in_cap = sing == Singularity::south_pole && dist <= cap;
            if (!in_cap && t > s.max_outside_cap) s.max_outside_cap = t, s.max_outside_cap_at = n;
            if (dist > cap && t > s.max_off_seams) s.max_off_seams = t, s.max_off_seams_at = n;
            if (dist > cap) s.smooth_law_ratio = std::max(s.smooth_law_ratio, t / (delta * smooth_rate(sing, dist, delta)));
        }
        for (std::size_t r = 0; r < H; ++r)
            for (std::size_t c = 0; c < W; ++c) {
                const std::size_t k = r * W + c, east = r * W + (c + 1) % W, north = (r + 1 < H ? k + W : k);
                double t = 0;
                for (std::size_t k2 : {east, north}) {
                    const double a = turn_angle(normals[k], frames[k], normals[k2], frames[k2]);
                    t = std::max(t, std::isnan(a) ? pi : a);
                }
                s.adjacent_turn[k] = float(t);
            }
        // With an even height no row lies on the equator: the law is not
        // measured (NaN), and only the smooth law is checked.
        if (sing == Singularity::none_equator_seam && !has_equator_row)
            s.equator_law_error = s.equator_max_turn = std::numeric_limits<double>::quiet_NaN();
        if (sing == Singularity::none_equator_seam && has_equator_row) {
            for (std::size_t c = 0; c < W; ++c) {
                const std::size_t k = equator_row * W + c;
                const std::size_t south = 2 * cells + k;
                const double t = turn_angle(normals[k], frames[k], normals[south], frames[south]);
                const double phi = std::atan2(double(normals[k].y), double(normals[k].x));
                s.equator_law_error = std::max(s.equator_law_error, std::abs(t - equator_law(phi)));
                s.equator_max_turn = std::max(s.equator_max_turn, t);
            }
        }
        bool law_ok = true;
        if (sing == Singularity::none_equator_seam)
            law_ok = !has_equator_row || s.equator_law_error <= report.equator_law_tolerance;
        law_ok = law_ok && s.smooth_law_ratio <= 1.0 + report.smooth_law_tolerance;
        s.pass = agreement_ok(s.agreement, s.must_be_bit_exact) && law_ok;
        report.methods.push_back(std::move(s));
    }
    return report;
}

// ---------------------------------------------------------------- bad inputs

std::vector<InputClass> bad_input_classes()
{
    std::vector<InputClass> out;
    const Normals unit = uniform_set(4096, 7);
    out.push_back({"unit", "4096 random unit vectors (reference row)", unit, true});
    out.push_back({"unit, +-0 components", "the six axes with every signed zero elsewhere", axes_set(), true});
    {
        // Unit vectors with a denormal component: the component adds nothing
        // to |n| in float, so each is unit as given.
        Normals v;
        for (float d : {1e-40f, -1e-40f, 1.4e-45f, -1.4e-45f, 1.17549e-38f}) {
            v.push_back({d, 1, 0});
            v.push_back({d, 0, 1});
            v.push_back({d, 0, -1});
            v.push_back({0, d, -1});
            v.push_back({d, d, -1});
            v.push_back({d, -d, 1});
            v.push_back({1, 0, d});
            v.push_back({0, -1, d});
            v.push_back({0.6f, 0.8f, d});
            v.push_back({-0.8f, 0.6f, d});
            v.push_back({d, 0.6f, -0.8f});
        }
        out.push_back({"unit, denormal component", "e.g. (1e-40, 1, 0), (0, 1e-40, -1), (0.6, 0.8, 1e-40)", v, true});
    }
    for (float scale : {0.5f, 0.9f, 1.1f, 2.0f}) {
        Normals v;
        for (const auto& n : uniform_set(1024, 9)) v.push_back(n * scale);
        char name[32];
        std::snprintf(name, sizeof name, "length %g", double(scale));
        out.push_back({name, "1024 random directions scaled", v, false});
    }
    {
        Normals v;
        for (float x : {0.0f, -0.0f})
            for (float y : {0.0f, -0.0f})
                for (float z : {0.0f, -0.0f}) v.push_back({x, y, z});
        out.push_back({"zero", "(+-0, +-0, +-0), all eight", v, false});
    }
    out.push_back({"tiny (denormal)", "all components denormal or zero, |n| << 1",
                   {{1e-40f, 0, 0}, {0, 0, 1e-40f}, {0, 0, -1e-40f}, {1e-40f, 1e-40f, 1e-40f},
                    {-1.4e-45f, 1.4e-45f, -1.4e-45f}, {1e-39f, -1e-39f, 0}},
                   false});
    out.push_back({"NaN in x", "(NaN, y, z), y, z unit-like", {{nan_f, 0.6f, 0.8f}, {nan_f, 0, -1}, {nan_f, 1, 0}}, false});
    out.push_back({"NaN in y", "(x, NaN, z)", {{0.6f, nan_f, 0.8f}, {0, nan_f, -1}, {1, nan_f, 0}}, false});
    out.push_back({"NaN in z", "(x, y, NaN)", {{0.6f, 0.8f, nan_f}, {0, 1, nan_f}, {1, 0, nan_f}}, false});
    out.push_back({"NaN everywhere", "(NaN, NaN, NaN)", {{nan_f, nan_f, nan_f}}, false});
    out.push_back({"+-Inf in x or y", "(+-Inf, y, z), (x, +-Inf, z)",
                   {{inf_f, 0, 0.5f}, {-inf_f, 0, -0.5f}, {0, inf_f, 0.5f}, {0, -inf_f, -0.5f}},
                   false});
    out.push_back({"+-Inf in z", "(x, y, +-Inf)", {{0.6f, 0.8f, inf_f}, {0.6f, 0.8f, -inf_f}, {0, 0, inf_f}, {0, 0, -inf_f}},
                   false});
    out.push_back({"Inf everywhere", "(+-Inf, +-Inf, +-Inf)", {{inf_f, inf_f, inf_f}, {-inf_f, inf_f, -inf_f}}, false});
    return out;
}

std::string DenormalBehaviour::summary() const
{
    auto word = [](bool kept) { return kept ? "preserved" : "flushed to zero"; };
    std::string s = "denormal operands ";
    s += word(inputs_preserved);
    s += ", denormal products ";
    s += word(results_preserved);
    s += ", denormal sums ";
    s += word(sums_preserved);
    s += ", denormal copies ";
    s += word(copies_preserved);
    s += matches_cpu ? "; every probe bit for bit as the CPU" : "; differs from the CPU";
    return s;
}

DenormalBehaviour probe_denormals(gpu::Device& device)
{
    const float d = 1e-40f; // denormal (float's smallest normal is 1.18e-38)
    const std::vector<std::pair<float, float>> pairs = {
        {d, 1.0f},          // operand: d * 1 = d unless operands are flushed
        {1e-30f, 1e-10f},   // result: 1e-40 unless results are flushed
        {2e-38f, -1.5e-38f}, // sum of normals: 5e-39
        {d, 3.0f},          // d * 3, d / 3
        {-d, d},            // -d + d = +0; -d / d = -1 unless flushed (0 / 0 = NaN)
        {1.4e-45f, 0.5f},   // the smallest denormal halved: rounds to 0 or 1.4e-45
    };
    const auto dev = device_arith(device, pairs);
    const auto cpu = cpu_arith(pairs);
    DenormalBehaviour b;
    b.inputs_preserved = bits(dev[0].product) == bits(d);
    b.results_preserved = bits(dev[1].product) == bits(cpu[1].product) && dev[1].product != 0.0f;
    b.sums_preserved = bits(dev[2].sum) == bits(cpu[2].sum) && dev[2].sum != 0.0f;
    b.copies_preserved = bits(dev[0].copy) == bits(d);
    b.matches_cpu = true;
    for (std::size_t i = 0; i < pairs.size(); ++i) b.matches_cpu = b.matches_cpu && same_bits(dev[i], cpu[i]);
    return b;
}

namespace {
// Orthonormality of (n/|n|, b1, b2) as footnote 1 (in double), or of (b1, b2)
// alone where n/|n| is undefined (zero, infinite or NaN n); the determinant
// det[b1 b2 n/|n|] (NaN where undefined).
// Below this |det[b1 b2 n/|n|]| a frame counts as degenerate rather than
// right- or left-handed: a frame from a non-unit n can have |det| = |n|
// (Hughes-Moller at |n| = 0.5) and still be plainly right-handed.
constexpr double degenerate_det = 0.1;
struct FrameQuality {
    double error, det;
};
FrameQuality quality(const glm::vec3& n, const Basis<float>& f)
{
    const glm::dvec3 N(n), U(f.b1), V(f.b2);
    const double len = glm::length(N);
    const double eu = glm::length(U) - 1, ev = glm::length(V) - 1, uv = glm::dot(U, V);
    if (!(len > 0) || !std::isfinite(len))
        return {std::sqrt((eu * eu + ev * ev + uv * uv) / 3.0), std::numeric_limits<double>::quiet_NaN()};
    const glm::dvec3 H = N / len;
    return {std::sqrt(squared_error(H, U, V)), glm::dot(glm::cross(U, V), H)};
}
} // namespace

BadInputReport run_bad_inputs(FrameRunner& runner, gpu::Device& device, const std::vector<Method>& methods,
                              std::size_t random_unit_count)
{
    BadInputReport report;
    report.denormals = probe_denormals(device);
    for (const auto& cls : bad_input_classes()) {
        for (Method m : methods) {
            BadInputRow row;
            row.input_class = cls.name;
            row.method = m;
            row.count = cls.normals.size();
            row.finite_unit = cls.finite_unit;
            const Frames dev = runner.compute(m, cls.normals);
            const Frames cpu = reference_frames(m, cls.normals);
            const Agreement a = compare(m, cls.normals, dev, tolerance_mode(device.info()));
            row.beyond_tolerance = a.beyond_tolerance;
            row.first_input = cls.normals.front();
            row.first_frame = dev.front();
            double max_error = -1;
            for (std::size_t i = 0; i < dev.size(); ++i) {
                const float* d = &dev[i].b1.x;
                const float* c = &cpu[i].b1.x;
                for (int k = 0; k < 6; ++k) {
                    if (bits(d[k]) == bits(c[k])) continue;
                    row.differing_bits++;
                    if (std::isnan(d[k]) && std::isnan(c[k])) {
                        row.nan_payload_only++;
                        if ((bits(d[k]) & 0x7fffffffu) == (bits(c[k]) & 0x7fffffffu)) row.nan_sign_only++;
                    }
                }
                if (!all_finite(dev[i].b1) || !all_finite(dev[i].b2)) continue;
                row.finite_frames++;
                const FrameQuality q = quality(cls.normals[i], dev[i]);
                max_error = std::max(max_error, q.error);
                if (std::isnan(q.det))
                    row.undefined_handedness++;
                else if (q.det > degenerate_det)
                    row.right_handed++;
                else if (q.det < -degenerate_det)
                    row.left_handed++;
                else
                    row.degenerate++;
            }
            row.max_error = max_error < 0 ? std::numeric_limits<double>::quiet_NaN() : max_error;
            bool finite_inputs = true;
            for (const auto& n : cls.normals) finite_inputs = finite_inputs && all_finite(n);
            row.agrees = bit_exact_required(tolerance_mode(device.info()), m) ? row.differing_bits == row.nan_payload_only
                                                              : row.beyond_tolerance == 0 || !finite_inputs;
            if (!row.agrees) report.device_matches_cpu = false;
            report.rows.push_back(row);
        }
    }
    // Finite unit inputs must give finite frames: many random ones too, on
    // the device.
    const Normals unit = uniform_set(random_unit_count, 1234);
    for (Method m : methods) {
        const Frames f = runner.compute(m, unit);
        report.unit_inputs_checked += f.size();
        for (const auto& b : f) report.unit_nonfinite_frames += !all_finite(b.b1) || !all_finite(b.b2);
    }
    bool unit_rows_finite = true;
    for (const auto& r : report.rows)
        if (r.finite_unit && r.finite_frames != r.count) unit_rows_finite = false;
    report.pass = report.device_matches_cpu && unit_rows_finite && report.unit_nonfinite_frames == 0;
    return report;
}

// ---------------------------------------------------------------- output

namespace {
using json = nlohmann::ordered_json;

json device_json(const gpu::DeviceInfo& info)
{
    return info.name;
}

json vec_json(const glm::dvec3& v)
{
    return json::array({v.x, v.y, v.z});
}

json agreement_json(const Agreement& a, bool exact)
{
    return {{"components", a.components},
            {"differing", a.differing},
            {"max_ulp", a.max_ulp == UINT64_MAX ? json(nullptr) : json(a.max_ulp)},
            {"beyond_tolerance", a.beyond_tolerance},
            {"bit_exact_required", exact}};
}

std::string sci(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}
} // namespace

std::string disc_json(const gpu::DeviceInfo& info, const DiscReport& disc, const Figure2& fig2)
{
    json j;
    j["device"] = device_json(info);
    j["side"] = disc.side;
    j["grid"] = "x = 2 (j + 1/2) / side - 1, y = 1 - 2 (i + 1/2) / side, z = -sqrt(1 - x^2 - y^2); "
                "row-major error[method][i][j], NaN outside the disc";
    json methods = json::object();
    json order = json::array();
    for (const auto& d : disc.methods) {
        order.push_back(std::string(name(d.method)));
        methods[std::string(name(d.method))] = {
            {"points", d.stats.count},
            {"rms", d.stats.rms()},
            {"max", d.stats.max_error},
            {"negative_det", d.stats.negative_det},
            {"nonfinite", d.stats.nonfinite},
            {"agreement", agreement_json(d.agreement, d.must_be_bit_exact)},
            {"pass", d.pass}};
    }
    j["order"] = order;
    j["methods"] = methods;
    j["figure2"] = {{"z", fig2.z},
                    {"single", fig2.single},
                    {"double", fig2.dbl},
                    {"ratio", fig2.ratio},
                    {"max_ulp", fig2.max_ulp},
                    {"allowed_ulp", fig2.allowed_ulp},
                    {"device_matches_cpu", fig2.device_matches_cpu}};
    return j.dump(1) + "\n";
}

std::string seams_json(const gpu::DeviceInfo& info, const SeamReport& seams)
{
    const auto& o = seams.options;
    json j;
    j["device"] = device_json(info);
    j["delta"] = o.delta;
    j["width"] = o.width;
    j["height"] = o.height;
    j["cap_degrees"] = o.cap_degrees;
    j["grid"] = "turn[method][layer][row][col] radians, row r: latitude -90 + 180 r / (height - 1) deg, col c: "
                "longitude -180 + 360 (c + 1/2) / width deg; layer 0: max over the four neighbours at delta, "
                "layer 1: max over the adjacent cells east and north";
    j["equator_law_tolerance"] = seams.equator_law_tolerance;
    j["smooth_law_tolerance"] = seams.smooth_law_tolerance;
    json methods = json::object();
    json order = json::array();
    for (const auto& s : seams.methods) {
        const Singularity sing = singularity(s.method);
        order.push_back(std::string(name(s.method)));
        json m = {{"singularity", describe(sing)},
                  {"max_turn", s.max_turn},
                  {"max_turn_at", vec_json(s.max_turn_at)},
                  {"max_outside_cap", s.max_outside_cap},
                  {"max_outside_cap_at", vec_json(s.max_outside_cap_at)},
                  {"max_off_seams", s.max_off_seams},
                  {"max_off_seams_at", vec_json(s.max_off_seams_at)}};
        m["smooth_law_ratio"] = s.smooth_law_ratio;
        if (sing == Singularity::none_equator_seam) {
            m["equator_law_error"] = s.equator_law_error;
            m["equator_max_turn"] = s.equator_max_turn;
        }
        m["agreement"] = agreement_json(s.agreement, s.must_be_bit_exact);
        m["pass"] = s.pass;
        methods[std::string(name(s.method))] = m;
    }
    j["order"] = order;
    j["methods"] = methods;
    return j.dump(1) + "\n";
}

namespace {
std::string handedness(const BadInputRow& r)
{
    if (r.finite_frames == 0) return "-";
    if (r.undefined_handedness == r.finite_frames) return "undefined";
    std::string s;
    auto add = [&](std::size_t k, const char* what) {
        if (!k) return;
        if (!s.empty()) s += "+";
        s += (k == r.finite_frames ? std::string(what) : std::to_string(k) + " " + what);
    };
    add(r.right_handed, "right");
    add(r.left_handed, "left");
    add(r.degenerate, "degenerate");
    add(r.undefined_handedness, "undefined");
    return s;
}
} // namespace

std::string bad_inputs_json(const gpu::DeviceInfo& info, const BadInputReport& report)
{
    json j;
    j["device"] = device_json(info);
    const auto& d = report.denormals;
    j["denormals"] = {{"inputs_preserved", d.inputs_preserved},
                      {"results_preserved", d.results_preserved},
                      {"sums_preserved", d.sums_preserved},
                      {"copies_preserved", d.copies_preserved},
                      {"matches_cpu", d.matches_cpu},
                      {"summary", d.summary()}};
    j["unit_inputs_checked"] = report.unit_inputs_checked;
    j["unit_nonfinite_frames"] = report.unit_nonfinite_frames;
    j["device_matches_cpu"] = report.device_matches_cpu;
    j["pass"] = report.pass;
    json rows = json::array();
    for (const auto& r : report.rows) {
        const auto& f = r.first_frame;
        rows.push_back({{"class", r.input_class},
                        {"method", std::string(name(r.method))},
                        {"inputs", r.count},
                        {"finite_frames", r.finite_frames},
                        {"max_error", r.max_error},
                        {"right_handed", r.right_handed},
                        {"left_handed", r.left_handed},
                        {"degenerate", r.degenerate},
                        {"undefined_handedness", r.undefined_handedness},
                        {"handedness", handedness(r)},
                        {"differing_bits", r.differing_bits},
                        {"nan_payload_only", r.nan_payload_only},
                        {"nan_sign_only", r.nan_sign_only},
                        {"beyond_tolerance", r.beyond_tolerance},
                        {"agrees", r.agrees},
                        {"finite_unit", r.finite_unit},
                        {"first_input", format_floats(&r.first_input.x, 3)},
                        {"first_frame", format_floats(&f.b1.x, 6)}});
    }
    j["rows"] = rows;
    return j.dump(1) + "\n";
}

std::string bad_inputs_markdown(const gpu::DeviceInfo& info, const BadInputReport& report)
{
    std::vector<Method> methods;
    std::vector<std::string> classes;
    for (const auto& r : report.rows) {
        if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
        if (std::find(classes.begin(), classes.end(), r.input_class) == classes.end()) classes.push_back(r.input_class);
    }
    auto find = [&](const std::string& c, Method m) -> const BadInputRow* {
        for (const auto& r : report.rows)
            if (r.input_class == c && r.method == m) return &r;
        return nullptr;
    };
    std::ostringstream s;
    s << "Measured by `onb bad-inputs` on " << info.name << ". Each cell: finite frames / inputs, the largest "
      << "orthonormality error (footnote 1 over n/|n|, b1, b2; over b1, b2 alone where n/|n| is undefined) "
      << "and the handedness of det[b1 b2 n/|n|] (R right, L left, D degenerate |det| < 0.1, U undefined).\n\n";
    s << "| input |";
    for (Method m : methods) s << " " << name(m) << " |";
    s << "\n|---|";
    for (std::size_t i = 0; i < methods.size(); ++i) s << "---|";
    s << "\n";
    for (const auto& c : classes) {
        s << "| " << c << " |";
        for (Method m : methods) {
            const BadInputRow* r = find(c, m);
            if (!r) {
                s << " |";
                continue;
            }
            s << " " << r->finite_frames << "/" << r->count;
            if (r->finite_frames) {
                s << " · " << sci(r->max_error) << " · ";
                std::string h;
                auto add = [&](std::size_t k, const char* letter) {
                    if (!k) return;
                    h += (k == r->finite_frames ? std::string(letter) : std::to_string(k) + letter);
                };
                add(r->right_handed, "R");
                add(r->left_handed, "L");
                add(r->degenerate, "D");
                add(r->undefined_handedness, "U");
                s << h;
            }
            if (!r->agrees) s << " · **device ≠ CPU**";
            s << " |";
        }
        s << "\n";
    }
    std::size_t payload = 0, sign_only = 0;
    for (const auto& r : report.rows) payload += r.nan_payload_only, sign_only += r.nan_sign_only;
    s << "\nDevice against CPU: " << (report.device_matches_cpu ? "identical bit for bit" : "DIFFERENT")
      << (payload ? ", NaN bits aside: " + std::to_string(payload) + " NaN components differ, " +
                        std::to_string(sign_only) + " of them in the sign bit only"
                  : ", NaN bits included")
      << ". Random finite unit inputs: " << report.unit_inputs_checked << " frames, " << report.unit_nonfinite_frames
      << " non-finite.\n\nDenormals on this device: " << report.denormals.summary() << ".\n";
    return s.str();
}

std::string npy_float32(const std::vector<std::size_t>& shape, const std::vector<float>& values)
{
    std::string dims;
    for (std::size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
    if (shape.size() == 1) dims += ","; // Python's one-element tuple
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
    // Magic (6) + version (2) + length (2) + header + '\n', padded to 64.
    const std::size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
    header.append(total - 10 - header.size() - 1, ' ');
    header += '\n';
    std::string out("\x93NUMPY\x01\x00", 8);
    out += char(header.size() & 0xff);
    out += char(header.size() >> 8);
    out += header;
    static_assert(std::endian::native == std::endian::little);
    out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    return out;
}

void print_disc(std::ostream& out, const DiscReport& disc, const Figure2& fig2)
{
    char line[256];
    out << "Figure 1 disc, " << disc.side << " x " << disc.side
        << " grid, footnote-1 error of the device's frames; device against the CPU reference\n";
    std::snprintf(line, sizeof line, "%-14s %8s %10s %10s %7s %9s %8s  %s\n", "method", "points", "rms", "max",
                  "neg det", "nonfinite", "differ", "result");
    out << line;
    for (const auto& d : disc.methods) {
        std::snprintf(line, sizeof line, "%-14s %8" PRIu64 " %10.3e %10.3e %7" PRIu64 " %9" PRIu64 " %8" PRIu64 "  %s\n",
                      std::string(name(d.method)).c_str(), d.stats.count, d.stats.rms(), d.stats.max_error,
                      d.stats.negative_det, d.stats.nonfinite, d.agreement.differing, d.pass ? "ok" : "FAIL");
        out << line;
    }
    double worst = 1;
    for (double r : fig2.ratio) worst = std::max(worst, std::max(r, 1.0 / r));
    out << "Figure 2: 1/(1 + z) at " << fig2.z.size() << " z in [-1 + 3e-8, -1 + 5e-7]: float off by up to a factor "
        << sci(worst) << "; device against CPU: " << fig2.max_ulp << " ulp (allowed " << fig2.allowed_ulp << ")"
        << (fig2.device_matches_cpu ? "" : " FAIL") << "\n";
}

void print_seams(std::ostream& out, const SeamReport& seams)
{
    const auto& o = seams.options;
    char line[320];
    const double deg = 180.0 / pi;
    std::snprintf(line, sizeof line,
                  "Seams: turn between the frames at n and at its 4 neighbours %.3g rad away, %zu x %zu grid; "
                  "caps and seam bands of %.3g deg left out\n",
                  o.delta, o.width, o.height, o.cap_degrees);
    out << line;
    std::snprintf(line, sizeof line, "%-14s %11s %15s %15s %20s %8s  %s\n", "method", "max (deg)", "outside cap (deg)",
                  "off seams (deg)", "smooth law, seam law", "differ", "result");
    out << line;
    for (const auto& s : seams.methods) {
        const Singularity sing = singularity(s.method);
        std::string law = sci(s.smooth_law_ratio);
        if (sing == Singularity::none_equator_seam) law += ", " + sci(s.equator_law_error * deg) + " deg";
        std::snprintf(line, sizeof line, "%-14s %11.4g %15.4g %15.4g %20s %8" PRIu64 "  %s\n",
                      std::string(name(s.method)).c_str(), s.max_turn * deg, s.max_outside_cap * deg,
                      s.max_off_seams * deg, law.c_str(), s.agreement.differing, s.pass ? "ok" : "FAIL");
        out << line;
    }
    out << "law: off the caps and seam bands, turn / (delta x the field's largest rate) <= "
        << sci(1 + seams.smooth_law_tolerance) << "; branchless/revised: |turn across the equator - (180 - 2 phi)| <= "
        << sci(seams.equator_law_tolerance * deg) << " deg\n";
}

void print_bad_inputs(std::ostream& out, const BadInputReport& report)
{
    char line[256];
    std::snprintf(line, sizeof line, "%-26s %-14s %7s %7s %10s %-16s %s\n", "input", "method", "inputs", "finite",
                  "max err", "handedness", "device vs cpu");
    out << line;
    for (const auto& r : report.rows) {
        std::string agree = !r.agrees                  ? "DIFFERENT"
                            : r.differing_bits == 0 ? "identical"
                            : r.differing_bits == r.nan_payload_only
                                ? "NaN payloads differ"
                                : std::to_string(r.differing_bits) + " components differ";
        std::snprintf(line, sizeof line, "%-26s %-14s %7zu %7zu %10.3g %-16s %s\n", r.input_class.c_str(),
                      std::string(name(r.method)).c_str(), r.count, r.finite_frames, r.max_error,
                      handedness(r).c_str(), agree.c_str());
        out << line;
    }
    out << "random finite unit inputs: " << report.unit_inputs_checked << " frames, " << report.unit_nonfinite_frames
        << " non-finite\n";
    out << "denormals: " << report.denormals.summary() << "\n";
    out << (report.pass ? "bad inputs: device == CPU, every finite unit input gives a finite frame\n"
                        : "bad inputs: FAIL\n");
}

} // namespace onb::stability
