#include "study/pack_accuracy.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <tuple>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "vectors/random.hpp"

namespace onb::study {

namespace {

using glm::dvec3;
constexpr double degrees = 180.0 / 3.14159265358979323846;

// Four uniform doubles in [0, 1) from (index, seed, stream).
glm::dvec4 uniforms(std::uint32_t index, std::uint32_t seed, std::uint32_t stream)
{
    const glm::uvec4 h = pcg4d(glm::uvec4(index, seed, stream, 0x7a6e6u));
    return glm::dvec4(h) * 0x1p-32;
}

// A unit tangent at angle phi around unit n, from a fixed basis of n.
dvec3 tangent_at(const dvec3& n, double phi)
{
    const dvec3 a = std::abs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    const dvec3 e1 = glm::normalize(glm::cross(n, a)), e2 = glm::cross(n, e1);
    return std::cos(phi) * e1 + std::sin(phi) * e2;
}

FrameInput frame_from(const dvec3& n, std::uint32_t index, std::uint32_t seed)
{
    const glm::dvec4 u = uniforms(index, seed, 2);
    const dvec3 nu = glm::normalize(n);
    return {glm::vec3(nu), glm::vec3(tangent_at(nu, 2.0 * 3.14159265358979323846 * u.x)), u.y < 0.5 ? -1.0f : 1.0f};
}

double angle_between(const dvec3& a, const dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The input frame made orthonormal, as (t, b, n) in double.
void ideal_frame(const FrameInput& f, dvec3 (&out)[3])
{
    const dvec3 n = glm::normalize(dvec3(f.n));
    const dvec3 t = glm::normalize(dvec3(f.t) - glm::dot(dvec3(f.t), n) * n);
    out[0] = t;
    out[1] = (f.w < 0.0f ? -1.0 : 1.0) * glm::cross(n, t);
    out[2] = n;
}

// The encoder that builds the reference from the exact normal (not the
// decoded one): the mistake the format avoids. Otherwise pack_tangent_frame.
std::uint64_t naive_pack(Method ref, TangentBits l, const FrameInput& f)
{
    using namespace tangent_detail;
    const int m = (1 << (l.normal_bits - 1)) - 1;
    if (usable_scale(f.n) == 0.0f || usable_scale(f.t) == 0.0f) return pack_tangent_frame(ref, l, f.n, f.t, f.w);
    const vec3f ns = f.n / usable_scale(f.n);
    Codes c;
    oct_encode(ns, m, c.kx, c.ky);
    c.negative_w = f.w < 0.0f;
    const vec3f nu = ns / std::sqrt(dot3(ns, ns));
    const vec3f ts = f.t / usable_scale(f.t);
    const vec3f tp = ts - nu * dot3(ts, nu);
    const Basis<float> r = compute(ref, nu);
    c.angle = angle_encode(dot3(tp, r.b1), dot3(tp, r.b2), l.angle_bits);
    return assemble(c, l);
}

// True when some sign pattern of a perturbation_ulp change (relative, or
// absolute in units of 2^-24) of the decoded normal's components moves the decoded tangent by over 1 degree.
bool flips_when_perturbed(Method ref, TangentBits l, std::uint64_t word, const TangentFrame& decoded, bool absolute)
{
    using namespace tangent_detail;
    const Codes c = split(word, l);
    const vec2f e = angle_decode(c.angle, l.angle_bits);
    const float eps = float(perturbation_ulp) * 0x1p-24f;
    for (int pattern = 0; pattern < 27; ++pattern) {
        if (pattern == 13) continue; // no change
        const int s[3] = {pattern % 3 - 1, pattern / 3 % 3 - 1, pattern / 9 - 1};
        vec3f n = decoded.n;
        for (int i = 0; i < 3; ++i) {
            if (absolute)
                n[i] += float(s[i]) * eps;
            else
                n[i] *= 1.0f + float(s[i]) * eps;
        }
        const Basis<float> r = compute(ref, n);
        const vec3f t = r.b1 * e.x + r.b2 * e.y;
        if (angle_between(dvec3(t), dvec3(decoded.t)) * degrees > 1.0) return true;
    }
    return false;
}

FrameSet make_set(std::string name, std::string description, const std::vector<dvec3>& normals, std::uint32_t seed)
{
    FrameSet s{std::move(name), std::move(description), {}};
    s.frames.reserve(normals.size());
    for (std::size_t i = 0; i < normals.size(); ++i) s.frames.push_back(frame_from(normals[i], std::uint32_t(i), seed));
    return s;
}

} // namespace

FrameInputs random_frames(std::size_t count, std::uint32_t seed)
{
    FrameInputs out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        // Marsaglia 1972: uniform in the unit disc, lifted to the sphere.
        for (std::uint32_t attempt = 0;; ++attempt) {
            const glm::dvec4 u = uniforms(std::uint32_t(i), seed, 2 * attempt + 1);
            const double a = 2 * u.x - 1, b = 2 * u.y - 1, s = a * a + b * b;
            if (s >= 1.0 || s == 0.0) continue;
            const double r = 2 * std::sqrt(1 - s);
            out.push_back(frame_from(dvec3(a * r, b * r, 1 - 2 * s), std::uint32_t(i), seed));
            break;
        }
    }
    return out;
}

FrameInputs bad_input_frames()
{
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<glm::vec3> vectors = {{0, 0, 0},
                                            {-0.0f, -0.0f, -0.0f},
                                            {nan, 0, 1},
                                            {0, inf, 0},
                                            {-inf, 1, 1},
                                            {inf, inf, inf},
                                            {1e38f, 1e38f, 1e38f},
                                            {1e-40f, 0, 0},
                                            {1e-40f, 1e-40f, -1e-40f},
                                            {1e-30f, 0, 0},
                                            {0, 0, -1},
                                            {0, 0, 1},
                                            {-0.0f, 0.0f, -1.0f},
                                            {1, 0, -0.0f},
                                            {0, -1, 0},
                                            {3, 4, 12},
                                            {0.6f, 0.8f, -0.0f},
                                            {1, 1, 1}};
    FrameInputs out;
    for (const glm::vec3& n : vectors) {
        std::vector<glm::vec3> tangents = vectors;
        tangents.push_back(n);         // parallel
        tangents.push_back(-2.0f * n); // antiparallel, not unit
        tangents.push_back(n + glm::vec3(1e-3f, 0, 0));
        for (const glm::vec3& t : tangents)
            for (const float w : {1.0f, -1.0f, 0.0f, -0.0f, nan, 2.0f, -0.5f, -inf}) out.push_back({n, t, w});
    }
    return out;
}

std::vector<FrameSet> stress_frame_sets(std::uint32_t seed)
{
    const double pi = 3.14159265358979323846;
    std::vector<dvec3> poles, band, hm, stark;
    for (const double z : {1.0, -1.0}) {
        poles.push_back(dvec3(0, 0, z));
        for (int e = 0; e <= 56; ++e) {
            const double r = std::pow(10.0, -8.0 + e / 8.0);
            for (int k = 0; k < 64; ++k) {
                const double p = 2 * pi * (k + 0.5 * (e & 1)) / 64;
                poles.push_back(dvec3(r * std::cos(p), r * std::sin(p), z * std::sqrt(1 - r * r)));
            }
        }
    }
    for (const double z : {0.0, -0.0, 1e-30, -1e-30, 1e-7, -1e-7, 1e-3, -1e-3})
        for (int k = 0; k < 256; ++k) {
            const double p = 2 * pi * k / 256;
            band.push_back(dvec3(std::cos(p), std::sin(p), z));
        }
    // |x| = |z| exactly and nearly, over y, in all sign combinations.
    for (int k = -128; k <= 128; ++k)
        for (const double d : {0.0, 1e-7, -1e-7, 1e-4})
            for (int s = 0; s < 4; ++s) {
                const double y = k / 128.0 * 0.999, a = std::sqrt((1 - y * y) / 2);
                hm.push_back(dvec3((s & 1 ? -a : a) * (1 + d), y, s & 2 ? -a : a));
            }
    // The two smallest |components| equal (Stark's selection changes).
    for (int k = 0; k <= 256; ++k)
        for (int axis = 0; axis < 3; ++axis)
            for (int s = 0; s < 8; ++s) {
                const double small = k / 256.0 * 0.577, big = std::sqrt(1 - 2 * small * small);
                dvec3 v(small, small, small);
                v[axis] = big;
                for (int i = 0; i < 3; ++i)
                    if (s >> i & 1) v[i] = -v[i];
                stark.push_back(v);
            }
    std::vector<FrameSet> sets;
    sets.push_back(make_set("poles", "within 1e-8 .. 1e-1 of +-z, and +-z", poles, seed));
    sets.push_back(make_set("equator", "z = +-0, +-1e-30, +-1e-7, +-1e-3 (branchless's seam)", band, seed));
    sets.push_back(make_set("seam-hughes-moller", "|x| = |z| and within 1e-7, 1e-4", hm, seed));
    sets.push_back(make_set("seam-stark", "the two smallest |components| equal", stark, seed));
    return sets;
}

double rotation_angle(const dvec3 (&a)[3], const dvec3 (&b)[3])
{
    // |R - I|_F^2 = 8 sin^2(angle / 2) for R = B A^T; accurate for small
    // angles, unlike acos((trace R - 1) / 2).
    double sum = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            double v = 0;
            for (int k = 0; k < 3; ++k) v += b[k][r] * a[k][c];
            const double d = v - (r == c ? 1.0 : 0.0);
            sum += d * d;
        }
    return 2.0 * std::asin(std::min(1.0, std::sqrt(sum / 8.0)));
}

PackStats measure_pack(Method ref, TangentBits layout, const FrameInputs& frames)
{
    PackStats s;
    double sn = 0, st = 0, sr = 0;
    for (const FrameInput& f : frames) {
        const std::uint64_t word = pack_tangent_frame(ref, layout, f.n, f.t, f.w);
        const TangentFrame d = unpack_tangent_frame(ref, layout, word);
        dvec3 ideal[3], got[3];
        ideal_frame(f, ideal);
        got[0] = dvec3(d.t);
        got[1] = double(d.w) * glm::cross(dvec3(d.n), dvec3(d.t));
        got[2] = dvec3(d.n);
        const double en = angle_between(ideal[2], got[2]) * degrees;
        const double et = angle_between(ideal[0], got[0]) * degrees;
        const double er = rotation_angle(ideal, got) * degrees;
        sn += en * en;
        st += et * et;
        sr += er * er;
        s.normal_max = std::max(s.normal_max, en);
        s.tangent_max = std::max(s.tangent_max, et);
        s.rotation_max = std::max(s.rotation_max, er);
        if (er > 1.0) s.over_one_degree++;
        if ((d.w < 0.0f) != (f.w < 0.0f)) s.handedness_errors++;
        const TangentFrame nd = unpack_tangent_frame(ref, layout, naive_pack(ref, layout, f));
        if (angle_between(ideal[0], dvec3(nd.t)) * degrees > 1.0) s.naive_failures++;
        if (flips_when_perturbed(ref, layout, word, d, false)) s.perturbed_flips++;
        if (flips_when_perturbed(ref, layout, word, d, true)) s.perturbed_flips_absolute++;
        s.frames++;
    }
    if (s.frames) {
        s.normal_rms = std::sqrt(sn / double(s.frames));
        s.tangent_rms = std::sqrt(st / double(s.frames));
        s.rotation_rms = std::sqrt(sr / double(s.frames));
    }
    return s;
}

void PackReport::add(Method reference, TangentBits bits, const FrameInputs& chunk)
{
    FrameInputs measurable;
    for (const FrameInput& f : chunk) {
        bool stand_in = false;
        pack_tangent_frame(reference, bits, f.n, f.t, f.w, &stand_in);
        if (stand_in && replaced++ == 0) first_replaced = seen + 1;
        if (!stand_in) measurable.push_back(f);
        seen++;
    }
    const PackStats part = measure_pack(reference, bits, measurable);
    const auto rms = [&](double total, double chunk_rms) {
        const double n = double(stats.frames), m = double(part.frames);
        return std::sqrt((total * total * n + chunk_rms * chunk_rms * m) / (n + m));
    };
    if (part.frames) {
        stats.normal_rms = rms(stats.normal_rms, part.normal_rms);
        stats.tangent_rms = rms(stats.tangent_rms, part.tangent_rms);
        stats.rotation_rms = rms(stats.rotation_rms, part.rotation_rms);
    }
    stats.normal_max = std::max(stats.normal_max, part.normal_max);
    stats.tangent_max = std::max(stats.tangent_max, part.tangent_max);
    stats.rotation_max = std::max(stats.rotation_max, part.rotation_max);
    stats.over_one_degree += part.over_one_degree;
    stats.handedness_errors += part.handedness_errors;
    stats.frames += part.frames;
}

void print_pack_report(std::ostream& out, const PackReport& r)
{
    const PackStats& s = r.stats;
    char line[160];
    std::snprintf(line, sizeof line,
                  "%" PRIu64 " frames, %" PRIu64 " given a stand-in; errors in degrees of the other %zu against "
                  "their input made orthonormal\n",
                  r.seen, r.replaced, s.frames);
    out << line;
    std::snprintf(line, sizeof line, "%-9s %10s %10s\n", "", "rms", "max");
    out << line;
    for (const auto& [what, rms, max] :
         {std::tuple{"normal", s.normal_rms, s.normal_max}, std::tuple{"tangent", s.tangent_rms, s.tangent_max},
          std::tuple{"rotation", s.rotation_rms, s.rotation_max}}) {
        std::snprintf(line, sizeof line, "%-9s %10.3e %10.3e\n", what, rms, max);
        out << line;
    }
    std::snprintf(line, sizeof line, "rotated by over 1 degree: %zu; handedness flips: %zu\n", s.over_one_degree,
                  s.handedness_errors);
    out << line;
}

TangentBits tangent_bits(int bits)
{
    return bits == 64 ? tangent_bits64 : tangent_bits32;
}

std::string tangent_bits_name(int bits)
{
    const TangentBits l = tangent_bits(bits);
    return std::to_string(l.normal_bits) + ":" + std::to_string(l.normal_bits) + ":" + std::to_string(l.angle_bits) +
           ":1";
}

namespace {

void print_header(std::ostream& out)
{
    out << "layout      reference      set                   frames  normal rms / max deg   tangent rms / max deg  "
           "rotation rms / max deg  >1deg  hand  naive  flips  flips-abs\n";
}

void print_row(std::ostream& out, const PackRow& r)
{
    const PackStats& s = r.stats;
    char line[320];
    std::snprintf(line, sizeof line,
                  "%-11s %-16s %-19s %8zu  %9.3e %9.3e    %9.3e %9.3e    %9.3e %9.3e    %5zu %5zu %6zu %6zu %9zu\n",
                  tangent_bits_name(r.bits).c_str(), std::string(name(r.reference)).c_str(), r.set.c_str(), s.frames,
                  s.normal_rms, s.normal_max, s.tangent_rms, s.tangent_max, s.rotation_rms, s.rotation_max,
                  s.over_one_degree, s.handedness_errors, s.naive_failures, s.perturbed_flips,
                  s.perturbed_flips_absolute);
    out << line;
}

void print_peers(std::ostream& out, std::size_t samples, const std::vector<PeerStats>& peers)
{
    char line[320];
    std::snprintf(line, sizeof line, "\npeers at their own bits per vertex, %zu random frames (degrees)\n", samples);
    out << line;
    std::snprintf(line, sizeof line, "%-22s %4s  %10s %10s  %10s %10s  %s\n", "scheme", "bits", "normal rms", "max",
                  "frame rms", "max", "hand");
    out << line;
    for (const auto& p : peers) {
        std::snprintf(line, sizeof line, "%-22s %4d  %10.3e %10.3e  %10.3e %10.3e  %zu\n", p.name.c_str(), p.bits,
                      p.normal_rms, p.normal_max, p.rotation_rms, p.rotation_max, p.handedness_errors);
        out << line;
    }
}

nlohmann::json to_json(const PackRow& r)
{
    const PackStats& s = r.stats;
    return {{"frames", s.frames},
            {"normal_rms_deg", s.normal_rms},
            {"normal_max_deg", s.normal_max},
            {"tangent_rms_deg", s.tangent_rms},
            {"tangent_max_deg", s.tangent_max},
            {"rotation_rms_deg", s.rotation_rms},
            {"rotation_max_deg", s.rotation_max},
            {"over_one_degree", s.over_one_degree},
            {"handedness_errors", s.handedness_errors},
            {"naive_failures", s.naive_failures},
            {"perturbed_flips", s.perturbed_flips},
            {"perturbed_flips_absolute", s.perturbed_flips_absolute},
            {"layout", tangent_bits_name(r.bits)},
            {"bits", r.bits},
            {"reference", name(r.reference)},
            {"set", r.set}};
}

nlohmann::json to_json(const PeerStats& p)
{
    return {{"name", p.name},
            {"bits", p.bits},
            {"source", p.source},
            {"frames", p.frames},
            {"normal_rms_deg", p.normal_rms},
            {"normal_max_deg", p.normal_max},
            {"rotation_rms_deg", p.rotation_rms},
            {"rotation_max_deg", p.rotation_max},
            {"handedness_errors", p.handedness_errors}};
}

nlohmann::json to_json(const DecodeRow& d, std::uint32_t stride, const std::string& device)
{
    const gpu::UnpackAllResult& r = d.result;
    return {{"reference", name(d.reference)},
            {"words", r.words},
            {"stride", stride},
            {"nonfinite", r.nonfinite},
            {"bad_handedness", r.bad_handedness},
            {"largest_deviation", r.largest_deviation},
            {"device", device},
            {"pass", d.pass}};
}

} // namespace

PackAccuracyReport run_pack_accuracy(const PackAccuracyOptions& options, std::ostream& out)
{
    PackAccuracyReport report;
    report.options = options;
    std::vector<FrameSet> sets{
        {"random", "uniform normal, uniform angle, random w", random_frames(options.samples, options.seed)}};
    for (auto& s : stress_frame_sets(options.seed)) sets.push_back(std::move(s));
    out << "onb pack-accuracy: errors in degrees of the frame unpacked from pack (C++ twin = device bits on "
           "lavapipe)\n";
    print_header(out);
    for (const int bits : options.layouts)
        for (const Method m : options.references)
            for (const auto& set : sets) {
                report.rows.push_back({bits, m, set.name, measure_pack(m, tangent_bits(bits), set.frames)});
                print_row(out, report.rows.back());
            }
    out.flush();
    if (options.peers) {
        report.peers = measure_peers(random_frames(options.samples, options.seed));
        print_peers(out, options.samples, report.peers);
    }
    return report;
}

bool decode_pass(const gpu::UnpackAllResult& r)
{
    return r.nonfinite == 0 && r.bad_handedness == 0 && r.largest_deviation <= 1e-5f;
}

void run_exhaustive_decode(gpu::TangentRunner& runner, const std::string& device_name, std::uint32_t stride,
                           PackAccuracyReport& report, std::ostream& out)
{
    report.exhaustive = true;
    report.stride = stride;
    report.device = device_name;
    const std::uint64_t count = ((std::uint64_t(1) << 32) + stride - 1) / stride;
    const std::string which = stride == 1 ? "every word" : "every " + std::to_string(stride) + "th word";
    char line[320];
    std::snprintf(line, sizeof line, "\ndecode of %" PRIu64 " words (%s) on %s\n", count, which.c_str(),
                  device_name.c_str());
    out << line;
    for (const Method m : report.options.references) {
        const gpu::UnpackAllResult r = runner.unpack_all(m, 0, stride, count);
        report.decodes.push_back({m, r, decode_pass(r)});
        std::snprintf(line, sizeof line,
                      "%-16s non-finite %" PRIu64 ", w not +-1 %" PRIu64
                      ", largest deviation from orthonormal %.3e  %s\n",
                      std::string(name(m)).c_str(), r.nonfinite, r.bad_handedness, double(r.largest_deviation),
                      report.decodes.back().pass ? "ok" : "FAIL");
        out << line << std::flush; // minutes per reference: show each as it ends
    }
}

bool pack_accuracy_pass(const PackAccuracyReport& report)
{
    return std::all_of(report.decodes.begin(), report.decodes.end(), [](const DecodeRow& d) { return d.pass; });
}

std::string pack_accuracy_json(const PackAccuracyReport& report)
{
    nlohmann::json doc{
        {"samples", report.options.samples}, {"seed", report.options.seed}, {"rows", nlohmann::json::array()}};
    for (const auto& r : report.rows) doc["rows"].push_back(to_json(r));
    if (report.options.peers) {
        doc["peers"] = nlohmann::json::array();
        for (const auto& p : report.peers) doc["peers"].push_back(to_json(p));
    }
    if (report.exhaustive) {
        doc["exhaustive"] = nlohmann::json::array();
        for (const auto& d : report.decodes) doc["exhaustive"].push_back(to_json(d, report.stride, report.device));
    }
    return doc.dump(1) + "\n";
}

} // namespace onb::study
