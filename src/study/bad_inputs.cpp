#include "study/bad_inputs.hpp"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "io/text.hpp"
#include "study/stability_common.hpp"
#include "study/float_ops.hpp"

namespace onb::study {

namespace {

// Unit vectors with a denormal component: the component adds nothing to |n|
// in float, so each is unit as given.
Normals denormal_unit_set()
{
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
    return v;
}

} // namespace

std::vector<InputClass> bad_input_classes()
{
    std::vector<InputClass> out;
    const Normals unit = uniform_set(4096, 7);
    out.push_back({"unit", "4096 random unit vectors (reference row)", unit, true});
    out.push_back({"unit, +-0 components", "the six axes with every signed zero elsewhere", axes_set(), true});
    out.push_back({"unit, denormal component", "e.g. (1e-40, 1, 0), (0, 1e-40, -1), (0.6, 0.8, 1e-40)",
                   denormal_unit_set(), true});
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
    out.push_back({"tiny (denormal)",
                   "all components denormal or zero, |n| << 1",
                   {{1e-40f, 0, 0},
                    {0, 0, 1e-40f},
                    {0, 0, -1e-40f},
                    {1e-40f, 1e-40f, 1e-40f},
                    {-1.4e-45f, 1.4e-45f, -1.4e-45f},
                    {1e-39f, -1e-39f, 0}},
                   false});
    out.push_back(
        {"NaN in x", "(NaN, y, z), y, z unit-like", {{nan_f, 0.6f, 0.8f}, {nan_f, 0, -1}, {nan_f, 1, 0}}, false});
    out.push_back({"NaN in y", "(x, NaN, z)", {{0.6f, nan_f, 0.8f}, {0, nan_f, -1}, {1, nan_f, 0}}, false});
    out.push_back({"NaN in z", "(x, y, NaN)", {{0.6f, 0.8f, nan_f}, {0, 1, nan_f}, {1, 0, nan_f}}, false});
    out.push_back({"NaN everywhere", "(NaN, NaN, NaN)", {{nan_f, nan_f, nan_f}}, false});
    out.push_back({"+-Inf in x or y",
                   "(+-Inf, y, z), (x, +-Inf, z)",
                   {{inf_f, 0, 0.5f}, {-inf_f, 0, -0.5f}, {0, inf_f, 0.5f}, {0, -inf_f, -0.5f}},
                   false});
    out.push_back({"+-Inf in z",
                   "(x, y, +-Inf)",
                   {{0.6f, 0.8f, inf_f}, {0.6f, 0.8f, -inf_f}, {0, 0, inf_f}, {0, 0, -inf_f}},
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
        {d, 1.0f},           // operand: d * 1 = d unless operands are flushed
        {1e-30f, 1e-10f},    // result: 1e-40 unless results are flushed
        {2e-38f, -1.5e-38f}, // sum of normals: 5e-39
        {d, 3.0f},           // d * 3, d / 3
        {-d, d},             // -d + d = +0; -d / d = -1 unless flushed (0 / 0 = NaN)
        {1.4e-45f, 0.5f},    // the smallest denormal halved: rounds to 0 or 1.4e-45
    };
    const auto dev = float_ops_on_device(device, pairs);
    const auto cpu = float_ops_on_cpu(pairs);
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

namespace {
// The reference as a driver that flushes every denormal operand and result
// (SwiftShader; Vulkan allows it) computes it: x86's flush-to-zero and
// denormals-are-zero modes on around the same code. Elsewhere the plain one.
gpu::Frames reference_for(Method m, const Normals& normals, bool flushed)
{
#if defined(__SSE2__)
    if (flushed) {
        const unsigned saved = _mm_getcsr();
        _mm_setcsr(saved | 0x8040u); // FTZ (bit 15) | DAZ (bit 6)
        gpu::Frames f = reference_frames(m, normals);
        _mm_setcsr(saved);
        return f;
    }
#endif
    return reference_frames(m, normals);
}

// The device's frames against the CPU's bit for bit, and their error and
// handedness, into `row`.
void score_frames(BadInputRow& row, const Normals& normals, const gpu::Frames& dev, const gpu::Frames& cpu,
                  bool cpu_flushed)
{
    double max_error = -1;
    for (std::size_t i = 0; i < dev.size(); ++i) {
        const float* d = &dev[i].b1.x;
        const float* c = &cpu[i].b1.x;
        for (int k = 0; k < 6; ++k) {
            if (bits(d[k]) == bits(c[k])) continue;
            // A flushing device may also flush what the CPU only
            // copies (a negated denormal): zero and denormal agree.
            if (cpu_flushed && std::abs(d[k]) < FLT_MIN && std::abs(c[k]) < FLT_MIN) continue;
            row.differing_bits++;
            if (std::isnan(d[k]) && std::isnan(c[k])) {
                row.nan_payload_only++;
                if ((bits(d[k]) & 0x7fffffffu) == (bits(c[k]) & 0x7fffffffu)) row.nan_sign_only++;
            }
        }
        if (!all_finite(dev[i].b1) || !all_finite(dev[i].b2)) continue;
        row.finite_frames++;
        const FrameQuality q = quality(normals[i], dev[i]);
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
}
} // namespace

BadInputReport run_bad_inputs(gpu::FramesKernel& runner, gpu::Device& device, const std::vector<Method>& methods,
                              std::size_t random_unit_count)
{
    BadInputReport report;
    report.denormals = probe_denormals(device);
#if defined(__SSE2__)
    const auto& dn = report.denormals;
    report.cpu_flushed = !dn.inputs_preserved && !dn.results_preserved && !dn.sums_preserved;
#endif
    for (const auto& cls : bad_input_classes()) {
        for (Method m : methods) {
            BadInputRow row;
            row.input_class = cls.name;
            row.method = m;
            row.count = cls.normals.size();
            row.finite_unit = cls.finite_unit;
            const gpu::Frames dev = runner.compute(m, cls.normals);
            const gpu::Frames cpu = reference_for(m, cls.normals, report.cpu_flushed);
            const Agreement a = compare(m, cls.normals, dev, tolerance_mode(device.info()));
            row.beyond_tolerance = a.beyond_tolerance;
            row.first_input = cls.normals.front();
            row.first_frame = dev.front();
            score_frames(row, cls.normals, dev, cpu, report.cpu_flushed);
            bool finite_inputs = true;
            for (const auto& n : cls.normals) finite_inputs = finite_inputs && all_finite(n);
            // Against the flushed reference every method is held bit for
            // bit (compare()'s bound is for the plain reference).
            const bool exact = bit_exact_required(tolerance_mode(device.info())) || report.cpu_flushed;
            row.agrees =
                exact ? row.differing_bits == row.nan_payload_only : row.beyond_tolerance == 0 || !finite_inputs;
            if (!row.agrees) report.device_matches_cpu = false;
            report.rows.push_back(row);
        }
    }
    // Finite unit inputs must give finite frames: many random ones too, on
    // the device, in chunks of stream_chunk (memory bounded whatever the count).
    for (std::size_t first = 0; first < random_unit_count; first += stream_chunk) {
        const Normals unit = uniform_set(std::min(stream_chunk, random_unit_count - first), 1234, first);
        for (Method m : methods) {
            const gpu::Frames f = runner.compute(m, unit);
            report.unit_inputs_checked += f.size();
            for (const auto& b : f) report.unit_nonfinite_frames += !all_finite(b.b1) || !all_finite(b.b2);
        }
    }
    bool unit_rows_finite = true;
    for (const auto& r : report.rows)
        if (r.finite_unit && r.finite_frames != r.count) unit_rows_finite = false;
    report.pass = report.device_matches_cpu && unit_rows_finite && report.unit_nonfinite_frames == 0;
    return report;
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
    ordered_json j;
    j["device"] = device_json(info);
    const auto& d = report.denormals;
    j["denormals"] = {{"inputs_preserved", d.inputs_preserved}, {"results_preserved", d.results_preserved},
                      {"sums_preserved", d.sums_preserved},     {"copies_preserved", d.copies_preserved},
                      {"matches_cpu", d.matches_cpu},           {"summary", d.summary()}};
    j["unit_inputs_checked"] = report.unit_inputs_checked;
    j["unit_nonfinite_frames"] = report.unit_nonfinite_frames;
    j["device_matches_cpu"] = report.device_matches_cpu;
    j["cpu_reference_flushed"] = report.cpu_flushed;
    j["pass"] = report.pass;
    ordered_json rows = ordered_json::array();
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
                        {"first_input", io::format_floats(&r.first_input.x, 3)},
                        {"first_frame", io::format_floats(&f.b1.x, 6)}});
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
      << " non-finite.\n\nDenormals on this device: " << report.denormals.summary()
      << (report.cpu_flushed ? "; compared with the CPU reference run with denormals flushed too" : "") << ".\n";
    return s.str();
}

void print_bad_inputs(std::ostream& out, const BadInputReport& report)
{
    char line[256];
    std::snprintf(line, sizeof line, "%-26s %-16s %7s %7s %10s %-16s %s\n", "input", "method", "inputs", "finite",
                  "max err", "handedness", "device vs cpu");
    out << line;
    for (const auto& r : report.rows) {
        std::string agree = !r.agrees               ? "DIFFERENT"
                            : r.differing_bits == 0 ? "identical"
                            : r.differing_bits == r.nan_payload_only
                                ? "NaN payloads differ"
                                : std::to_string(r.differing_bits) + " components differ";
        std::snprintf(line, sizeof line, "%-26s %-16s %7zu %7zu %10.3g %-16s %s\n", r.input_class.c_str(),
                      std::string(name(r.method)).c_str(), r.count, r.finite_frames, r.max_error, handedness(r).c_str(),
                      agree.c_str());
        out << line;
    }
    out << "random finite unit inputs: " << report.unit_inputs_checked << " frames, " << report.unit_nonfinite_frames
        << " non-finite\n";
    out << "denormals: " << report.denormals.summary() << "\n";
    if (report.cpu_flushed)
        out << "the device flushes denormals: compared with the CPU reference run flushing them too\n";
    out << (report.pass ? "bad inputs: device == CPU, every finite unit input gives a finite frame\n"
                        : "bad inputs: FAIL\n");
}

} // namespace onb::study
