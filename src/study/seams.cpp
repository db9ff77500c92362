#include "study/seams.hpp"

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

#include "study/stability_common.hpp"

namespace onb::study {

Singularity singularity(Method m)
{
    return info(m).singularity;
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

namespace {

// Blocks of `cells` normals: n on a latitude-longitude grid of cell
// centres, then its neighbours at angle delta north, south, east, west.
struct SeamGrid {
    std::size_t width = 0, height = 0, cells = 0;
    Normals normals;
    std::vector<glm::dvec3> exact; // n in double, one per cell
};

SeamGrid seam_grid(const SeamOptions& o)
{
    SeamGrid g{o.width, o.height, o.width * o.height, {}, {}};
    const std::size_t W = g.width, H = g.height, cells = g.cells;
    g.normals.resize(5 * cells);
    g.exact.resize(cells);
    const double cd = std::cos(o.delta), sd = std::sin(o.delta);
    for (std::size_t r = 0; r < H; ++r) {
        const double lat = H > 1 ? pi * (double(r) / double(H - 1) - 0.5) : 0.0;
        for (std::size_t c = 0; c < W; ++c) {
            const double lon = 2.0 * pi * (double(c) + 0.5) / double(W) - pi;
            const glm::dvec3 n(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
            const glm::dvec3 east(-std::sin(lon), std::cos(lon), 0.0);
            const glm::dvec3 north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
            const std::size_t k = r * W + c;
            g.exact[k] = n;
            g.normals[k] = glm::vec3(n);
            g.normals[cells + k] = glm::vec3(cd * n + sd * north);
            g.normals[2 * cells + k] = glm::vec3(cd * n - sd * north);
            g.normals[3 * cells + k] = glm::vec3(cd * n + sd * east);
            g.normals[4 * cells + k] = glm::vec3(cd * n - sd * east);
        }
    }
    return g;
}

// The turn between the frames of normals k and k2; a non-finite frame
// counts as a full jump.
double turn(const SeamGrid& g, const gpu::Frames& frames, std::size_t k, std::size_t k2)
{
    const double a = turn_angle(g.normals[k], frames[k], g.normals[k2], frames[k2]);
    return std::isnan(a) ? pi : a;
}

// Each cell's largest turn to its four neighbours, the maxima with and
// without the caps and seam bands, and the smooth law's ratio.
void neighbour_turns(const SeamGrid& g, const gpu::Frames& frames, Singularity sing, const SeamOptions& o,
                     SeamMethod& s)
{
    const double cap = o.cap_degrees * pi / 180.0;
    s.turn.assign(g.cells, 0.0f);
    for (std::size_t k = 0; k < g.cells; ++k) {
        double t = 0;
        for (std::size_t d = 1; d <= 4; ++d) t = std::max(t, turn(g, frames, k, d * g.cells + k));
        s.turn[k] = float(t);
        const glm::dvec3& n = g.exact[k];
        const double dist = distance_from_seam(sing, n);
        if (t > s.max_turn) s.max_turn = t, s.max_turn_at = n;
        const bool in_cap = sing == Singularity::south_pole && dist <= cap;
        if (!in_cap && t > s.max_outside_cap) s.max_outside_cap = t, s.max_outside_cap_at = n;
        if (dist > cap && t > s.max_off_seams) s.max_off_seams = t, s.max_off_seams_at = n;
        if (dist > cap)
            s.smooth_law_ratio = std::max(s.smooth_law_ratio, t / (o.delta * smooth_rate(sing, dist, o.delta)));
    }
}

// Each cell's largest turn to the adjacent cells east and north.
void adjacent_turns(const SeamGrid& g, const gpu::Frames& frames, SeamMethod& s)
{
    const std::size_t W = g.width, H = g.height;
    s.adjacent_turn.assign(g.cells, 0.0f);
    for (std::size_t r = 0; r < H; ++r)
        for (std::size_t c = 0; c < W; ++c) {
            const std::size_t k = r * W + c, east = r * W + (c + 1) % W, north = (r + 1 < H ? k + W : k);
            s.adjacent_turn[k] = float(std::max(turn(g, frames, k, east), turn(g, frames, k, north)));
        }
}

// On the equator row (odd heights only): the turn to the southern
// neighbour against the seam law. With an even height no row lies on the
// equator: the law is not measured (NaN).
void equator_turns(const SeamGrid& g, const gpu::Frames& frames, SeamMethod& s)
{
    if (g.height % 2 == 0) {
        s.equator_law_error = s.equator_max_turn = std::numeric_limits<double>::quiet_NaN();
        return;
    }
    const std::size_t equator_row = (g.height - 1) / 2;
    for (std::size_t c = 0; c < g.width; ++c) {
        const std::size_t k = equator_row * g.width + c;
        const std::size_t south = 2 * g.cells + k;
        const double t = turn_angle(g.normals[k], frames[k], g.normals[south], frames[south]);
        const double phi = std::atan2(double(g.normals[k].y), double(g.normals[k].x));
        s.equator_law_error = std::max(s.equator_law_error, std::abs(t - equator_law(phi)));
        s.equator_max_turn = std::max(s.equator_max_turn, t);
    }
}

} // namespace

SeamReport run_seams(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                     const SeamOptions& o)
{
    SeamReport report;
    report.options = o;
    // Bounds (docs/stability.md derives them). Across the equator the turn
    // is the seam law within sqrt(2) delta (the southern field turns at most
    // sqrt 2 per radian there) plus 1e-6 rad of float noise, ten times the
    // largest the frames' 1.2e-7 orthonormality error can cause. Off the
    // seams, each field turns at most smooth_rate(n) per radian moved; 1%
    // slack covers the float noise (largest relative effect: Frisvad's
    // 1.6e-5 frame error at the edge of a 5 deg cap, 0.2%).
    report.equator_law_tolerance = std::numbers::sqrt2 * o.delta + 1e-6;
    report.smooth_law_tolerance = 0.01;
    const SeamGrid grid = seam_grid(o);
    const bool has_equator_row = grid.height % 2 == 1;

    for (Method m : methods) {
        SeamMethod s;
        s.method = m;
        s.must_be_bit_exact = bit_exact_required(tolerance_mode(info));
        const gpu::Frames frames = runner.compute(m, grid.normals);
        s.agreement = compare(m, grid.normals, frames, tolerance_mode(info));
        const Singularity sing = singularity(m);
        neighbour_turns(grid, frames, sing, o, s);
        adjacent_turns(grid, frames, s);
        if (sing == Singularity::none_equator_seam) equator_turns(grid, frames, s);
        bool law_ok = true;
        if (sing == Singularity::none_equator_seam)
            law_ok = !has_equator_row || s.equator_law_error <= report.equator_law_tolerance;
        law_ok = law_ok && s.smooth_law_ratio <= 1.0 + report.smooth_law_tolerance;
        s.pass = agreement_ok(s.agreement, s.must_be_bit_exact) && law_ok;
        report.methods.push_back(std::move(s));
    }
    return report;
}

std::string seams_json(const gpu::DeviceInfo& info, const SeamReport& seams)
{
    const auto& o = seams.options;
    ordered_json j;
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
    ordered_json methods = ordered_json::object();
    ordered_json order = ordered_json::array();
    for (const auto& s : seams.methods) {
        const Singularity sing = singularity(s.method);
        order.push_back(std::string(name(s.method)));
        ordered_json m = {{"singularity", describe(sing)},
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
    std::snprintf(line, sizeof line, "%-16s %11s %15s %15s %20s %8s  %s\n", "method", "max (deg)", "outside cap (deg)",
                  "off seams (deg)", "smooth law, seam law", "differ", "result");
    out << line;
    for (const auto& s : seams.methods) {
        const Singularity sing = singularity(s.method);
        std::string law = sci(s.smooth_law_ratio);
        if (sing == Singularity::none_equator_seam) law += ", " + sci(s.equator_law_error * deg) + " deg";
        std::snprintf(line, sizeof line, "%-16s %11.4g %15.4g %15.4g %20s %8" PRIu64 "  %s\n",
                      std::string(name(s.method)).c_str(), s.max_turn * deg, s.max_outside_cap * deg,
                      s.max_off_seams * deg, law.c_str(), s.agreement.differing, s.pass ? "ok" : "FAIL");
        out << line;
    }
    out << "law: off the caps and seam bands, turn / (delta x the field's largest rate) <= "
        << sci(1 + seams.smooth_law_tolerance) << "; branchless/revised: |turn across the equator - (180 - 2 phi)| <= "
        << sci(seams.equator_law_tolerance * deg) << " deg\n";
}

} // namespace onb::study
