// onb_wgsl — the C++ side of the WGSL check (tools/wgsl-check.sh): writes the
// inputs a WebGPU harness runs shaders/onb.wgsl and onb_tangent.wgsl on, then
// compares what the harness wrote back with the C++ reference, with
// `onb check`'s sets, bad inputs, ±0 and NaN rules (study/compare.hpp compare()).
//
//   onb_wgsl export DIR [--count N] [--seed S]
//   onb_wgsl reference DIR       (the C++ reference's results, for the verifier's test)
//   onb_wgsl verify DIR --implementation NAME [--rule exact|bound] [--denormals preserve|either]
//
// Files in DIR, all little-endian, no header (manifest.json says what is where):
//   normals.bin       u32 bits of float n, 3 per vector: the check sets, then
//                     the bad-input classes of `onb bad-inputs`
//   tangent_in.bin    u32 bits of float n, t, w, 7 per frame (test_tangent.cpp's sets)
//   words_in.bin      u32 low, high of a 64-bit word, 2 per word
// and from the harness, per method id M (0..6, src/onb/method.hpp):
//   frames_M.bin      b1, b2 per vector, 6 u32 bits
//   pack_M.bin        onb_pack_tangent_frame, then onb_pack_tangent_frame64's low,
//                     high word, 3 u32 per frame, reference method M
//   unpack_M.bin      onb_unpack_tangent_frame(low) n, t, w, then
//                     onb_unpack_tangent_frame64(low, high) n, t, w: 14 u32 per word
//   adapter.txt       one line naming the adapter
#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define ONB_WGSL_HAVE_FTZ 1
#endif

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "onb/tangent.hpp"
#include "study/bad_inputs.hpp"
#include "study/compare.hpp"
#include "study/pack_accuracy.hpp"
#include "study/tolerance.hpp"
#include "vectors/sets.hpp"

using namespace onb;
using namespace onb::study;

namespace {

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::vector<std::uint32_t> read_words(const std::string& path, std::size_t expected)
{
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw UsageError(path + ": cannot open (did the harness run?)");
    const auto bytes = std::size_t(in.tellg());
    if (bytes != expected * 4)
        throw UsageError(path + ": " + std::to_string(bytes) + " bytes, expected " + std::to_string(expected * 4));
    std::vector<std::uint32_t> out(expected);
    in.seekg(0);
    in.read(reinterpret_cast<char*>(out.data()), std::streamsize(bytes));
    return out;
}

void write_words(const std::string& path, const void* data, std::size_t words)
{
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(words * 4));
    if (!out) throw UsageError(path + ": cannot write");
}

struct NamedSet {
    std::string name;
    Normals normals;
    bool bad_input = false;   // a class of `onb bad-inputs`
    bool finite_input = true; // every component finite
};

bool finite_normals(const Normals& v)
{
    for (const auto& n : v)
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) return false;
    return true;
}

std::vector<NamedSet> all_sets(std::size_t count, std::uint32_t seed)
{
    std::vector<NamedSet> out;
    for (auto& s : builtin_sets(count, seed)) out.push_back({s.name, std::move(s.normals), false, true});
    for (auto& c : study::bad_input_classes()) {
        const bool finite = finite_normals(c.normals);
        out.push_back({c.name, std::move(c.normals), true, finite});
    }
    return out;
}

const float inf = std::numeric_limits<float>::infinity();
const float nan = std::numeric_limits<float>::quiet_NaN();

std::vector<TangentFrame> tangent_frames(std::uint32_t seed)
{
    std::vector<TangentFrame> frames = study::random_frames(20000, seed);
    for (const auto& set : study::stress_frame_sets(seed))
        frames.insert(frames.end(), set.frames.begin(), set.frames.end());
    const auto bad = study::bad_input_frames();
    frames.insert(frames.end(), bad.begin(), bad.end());
    return frames;
}

// test_tangent.cpp's words: a golden-ratio walk, the special words, packed frames.
std::vector<std::uint64_t> tangent_words(const std::vector<TangentFrame>& frames)
{
    std::vector<std::uint64_t> words;
    for (std::uint64_t k = 0; k < 40000; ++k) words.push_back((k * 0x9e3779b97f4a7c15ull) >> 17);
    for (const std::uint64_t special : {0ull, 0xffffffffull, 0x7fffffffull, 0x80000000ull, 0x000ffbffull, 0x000003ffull,
                                        0xfffffc00ull, ~0ull, 0xffffffff00000000ull})
        words.push_back(special);
    for (std::size_t i = 0; i < frames.size(); i += 8) {
        words.push_back(pack_tangent_frame(frames[i].n, frames[i].t, frames[i].w));
        words.push_back(pack_tangent_frame64(frames[i].n, frames[i].t, frames[i].w));
    }
    return words;
}

struct Inputs {
    std::vector<NamedSet> sets;
    std::size_t vectors = 0;
    std::vector<TangentFrame> frames;
    std::vector<std::uint64_t> words;
};

Inputs make_inputs(std::size_t count, std::uint32_t seed)
{
    Inputs in{all_sets(count, seed), 0, tangent_frames(7), {}};
    for (const auto& s : in.sets) in.vectors += s.normals.size();
    in.words = tangent_words(in.frames);
    return in;
}

nlohmann::json manifest(const Inputs& in, std::size_t count, std::uint32_t seed)
{
    nlohmann::json sets = nlohmann::json::array();
    std::size_t offset = 0;
    for (const auto& s : in.sets) {
        sets.push_back({{"name", s.name}, {"offset", offset}, {"count", s.normals.size()}, {"bad_input", s.bad_input}});
        offset += s.normals.size();
    }
    nlohmann::json methods = nlohmann::json::array();
    for (Method m : all_methods) methods.push_back({{"id", int(m)}, {"name", std::string(name(m))}});
    return {{"count", count},           {"seed", seed}, {"vectors", in.vectors}, {"tangent_frames", in.frames.size()},
            {"words", in.words.size()}, {"sets", sets}, {"methods", methods}};
}

int run_export(const std::string& dir, std::size_t count, std::uint32_t seed)
{
    const Inputs in = make_inputs(count, seed);
    Normals all;
    for (const auto& s : in.sets) all.insert(all.end(), s.normals.begin(), s.normals.end());
    static_assert(sizeof(glm::vec3) == 12 && sizeof(TangentFrame) == 28);
    write_words(dir + "/normals.bin", all.data(), 3 * all.size());
    write_words(dir + "/tangent_in.bin", in.frames.data(), 7 * in.frames.size());
    write_words(dir + "/words_in.bin", in.words.data(), 2 * in.words.size());
    std::ofstream(dir + "/manifest.json") << manifest(in, count, seed).dump(1) << "\n";
    std::printf("onb_wgsl: %zu vectors in %zu sets, %zu tangent frames, %zu words in %s\n", in.vectors, in.sets.size(),
                in.frames.size(), in.words.size(), dir.c_str());
    return 0;
}

nlohmann::json read_manifest(const std::string& dir)
{
    std::ifstream mf(dir + "/manifest.json");
    if (!mf) throw UsageError(dir + "/manifest.json: cannot open (run `onb_wgsl export` first)");
    try {
        return nlohmann::json::parse(mf);
    } catch (const nlohmann::json::exception& e) {
        throw UsageError(dir + "/manifest.json: " + e.what());
    }
}

// What a harness would write if it computed like the C++ reference: the
// verifier's own test (tests/wgsl_verify_test.sh) plants errors in these.
int run_reference(const std::string& dir, std::size_t count, std::uint32_t seed)
{
    const Inputs in = make_inputs(count, seed);
    for (Method m : all_methods) {
        gpu::Frames frames;
        for (const auto& s : in.sets) {
            const gpu::Frames f = reference_frames(m, s.normals);
            frames.insert(frames.end(), f.begin(), f.end());
        }
        write_words(dir + "/frames_" + std::to_string(int(m)) + ".bin", frames.data(), 6 * frames.size());
        std::vector<std::uint32_t> packed;
        for (const auto& f : in.frames) {
            const std::uint64_t p64 = pack_tangent_frame(m, tangent_bits64, f.n, f.t, f.w);
            packed.insert(packed.end(), {std::uint32_t(pack_tangent_frame(m, tangent_bits32, f.n, f.t, f.w)),
                                         std::uint32_t(p64), std::uint32_t(p64 >> 32)});
        }
        write_words(dir + "/pack_" + std::to_string(int(m)) + ".bin", packed.data(), packed.size());
        std::vector<TangentFrame> unpacked;
        for (const std::uint64_t w : in.words) {
            unpacked.push_back(unpack_tangent_frame(m, tangent_bits32, w & 0xffffffffu));
            unpacked.push_back(unpack_tangent_frame(m, tangent_bits64, w));
        }
        write_words(dir + "/unpack_" + std::to_string(int(m)) + ".bin", unpacked.data(), 7 * unpacked.size());
    }
    std::ofstream(dir + "/adapter.txt") << "the C++ reference (onb_wgsl reference)\n";
    return 0;
}

// ---- verify

struct Tally {
    std::size_t rows = 0, failed = 0;
    void add(bool pass) { rows++, failed += !pass; }
};

void print_frame_row(const NamedSet& s, Method m, const Agreement& a, const ErrorStats& e, bool pass,
                     std::uint64_t flushed)
{
    const std::string word = agreement_word(pass, a.differing);
    const std::string result = pass && flushed ? word + ", " + std::to_string(flushed) + " flushed" : word;
    char ulp[24];
    if (a.max_ulp == UINT64_MAX)
        std::snprintf(ulp, sizeof ulp, "nan");
    else
        std::snprintf(ulp, sizeof ulp, "%" PRIu64, a.max_ulp);
    const std::string set = (s.bad_input ? "bad: " : "") + s.name;
    std::printf("%-4s %-14s %-24s %8" PRIu64 " %8" PRIu64 " %8s %9" PRIu64 " %10.3e %10.3e %7" PRIu64 " %9" PRIu64
                "  %s\n",
                "wgsl", std::string(name(m)).c_str(), set.c_str(), e.count, a.differing, ulp, a.beyond_tolerance,
                e.rms(), e.max_error, e.negative_det, e.nonfinite, result.c_str());
}

gpu::Frames frames_of(const std::vector<std::uint32_t>& words, std::size_t offset, std::size_t count)
{
    gpu::Frames f(count);
    std::memcpy(f.data(), words.data() + 6 * offset, count * sizeof(Basis<float>));
    return f;
}

// Which denormal behaviour a result may have. WGSL lets an implementation
// flush any denormal, input or result, to a zero of its sign: "either" takes
// each component as it is, or as the reference computed with every denormal
// flushed (inputs zeroed first, then x86 FTZ and DAZ).
enum class Denormals { preserve, either };

// The reference under x86's FTZ and DAZ (what a flushing GPU does), for the
// scope of the object.
class FlushDenormals {
public:
#ifdef ONB_WGSL_HAVE_FTZ
    FlushDenormals() : saved_(_mm_getcsr())
    {
        _mm_setcsr(saved_ | 0x8040u);
    } // FTZ bit 15, DAZ bit 6
    ~FlushDenormals()
    {
        _mm_setcsr(saved_);
    }

private:
    unsigned saved_;
#else
    FlushDenormals()
    {
        throw UsageError("--denormals either needs x86 (FTZ/DAZ for the reference)");
    }
#endif
};

// n with each denormal component replaced by a zero of its sign. Needed on
// top of DAZ: a denormal that is only negated (b2.z = -n.y) keeps its value
// on x86 (a sign flip), but not on a flushing GPU (SwiftShader).
Normals flushed(const Normals& normals)
{
    Normals out = normals;
    for (auto& n : out)
        for (int c = 0; c < 3; ++c)
            if (std::fpclassify(n[c]) == FP_SUBNORMAL) n[c] = std::copysign(0.0f, n[c]);
    return out;
}

gpu::Frames flushed_reference(Method m, const Normals& normals)
{
    const Normals zeroed = flushed(normals);
    const FlushDenormals scope;
    return reference_frames(m, zeroed);
}

// compare()'s rule for one component: the same bits, NaN for NaN, or (where
// the method is not bit-exact) within the bound.
bool agrees(float d, float r, double tol, bool exact)
{
    if (ulp_distance(d, r) == 0 || (std::isnan(d) && std::isnan(r))) return true;
    return !exact && std::abs(double(d) - double(r)) <= tol;
}

// compare() against both references, component by component; `flushed`
// counts the components that only the flushing reference explains.
Agreement compare_either(Method m, const Normals& normals, const gpu::Frames& dev, ToleranceMode mode,
                         std::uint64_t& flushed)
{
    const gpu::Frames keep = reference_frames(m, normals), flush = flushed_reference(m, normals);
    const bool exact = bit_exact_required(mode);
    Agreement a;
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const auto tk = exact ? std::array<double, 6>{} : vulkan_tolerance(m, normals[i], keep[i]);
        const auto tf = exact ? std::array<double, 6>{} : vulkan_tolerance(m, normals[i], flush[i]);
        const float *d = &dev[i].b1.x, *k = &keep[i].b1.x, *f = &flush[i].b1.x;
        bool beyond = false;
        for (int c = 0; c < 6; ++c) {
            a.components++;
            const std::uint64_t ulp = std::min(ulp_distance(d[c], k[c]), ulp_distance(d[c], f[c]));
            if (ulp != 0) a.differing++, a.max_ulp = std::max(a.max_ulp, ulp);
            const bool as_kept = agrees(d[c], k[c], tk[c], exact), as_flushed = agrees(d[c], f[c], tf[c], exact);
            if (!as_kept && as_flushed) flushed++;
            if (!as_kept && !as_flushed) beyond = true;
        }
        if (beyond && a.beyond_tolerance++ == 0) a.first_beyond = i;
    }
    return a;
}

void verify_frames(const std::string& dir, const Inputs& in, ToleranceMode mode, Denormals denormals, Tally& tally)
{
    std::printf("%-4s %-14s %-24s %8s %8s %8s %9s %10s %10s %7s %9s  %s\n", "lang", "method", "set", "frames", "differ",
                "max ulp", "beyond", "rms", "max err", "neg det", "nonfinite", "result");
    for (Method m : all_methods) {
        const auto words = read_words(dir + "/frames_" + std::to_string(int(m)) + ".bin", 6 * in.vectors);
        std::size_t offset = 0;
        for (const auto& s : in.sets) {
            const gpu::Frames dev = frames_of(words, offset, s.normals.size());
            offset += s.normals.size();
            // Vulkan's bound says nothing for NaN and Inf input (nor do
            // WGSL's rules); bit-exact rules hold for every input.
            std::uint64_t flushed = 0;
            const Agreement a = denormals == Denormals::preserve ? compare(m, s.normals, dev, mode)
                                                                 : compare_either(m, s.normals, dev, mode, flushed);
            const bool pass = a.beyond_tolerance == 0 || (mode == ToleranceMode::vulkan_rules && !s.finite_input);
            print_frame_row(s, m, a, error_stats(s.normals, dev), pass, flushed);
            tally.add(pass);
        }
    }
}

// Only the angle code may move, by one, where inversesqrt may round otherwise.
bool within_one_angle_code(std::uint64_t got, std::uint64_t want, TangentBits l)
{
    const std::uint64_t angle_mask = ((std::uint64_t(1) << l.angle_bits) - 1) << (2 * l.normal_bits);
    const auto a = [&](std::uint64_t p) { return std::int64_t((p & angle_mask) >> (2 * l.normal_bits)); };
    const std::int64_t d = std::abs(a(got) - a(want));
    return (got & ~angle_mask) == (want & ~angle_mask) && (d == 1 || d == (std::int64_t(1) << l.angle_bits) - 1);
}

void print_tangent_row(const char* what, Method ref, std::size_t count, std::size_t differ, std::size_t beyond,
                       bool pass)
{
    std::printf("%-4s %-14s %-24s %8zu %8zu %8s %9zu %10s %10s %7s %9s  %s\n", "wgsl", std::string(name(ref)).c_str(),
                what, count, differ, "", beyond, "", "", "", "", agreement_word(pass, differ));
}

void verify_pack(const std::string& dir, const Inputs& in, ToleranceMode mode, Tally& tally)
{
    for (Method ref : all_methods) {
        const auto got = read_words(dir + "/pack_" + std::to_string(int(ref)) + ".bin", 3 * in.frames.size());
        std::size_t differ[2] = {}, beyond[2] = {};
        for (std::size_t i = 0; i < in.frames.size(); ++i) {
            const TangentFrame& f = in.frames[i];
            const std::uint64_t want[2] = {pack_tangent_frame(ref, tangent_bits32, f.n, f.t, f.w),
                                           pack_tangent_frame(ref, tangent_bits64, f.n, f.t, f.w)};
            const std::uint64_t have[2] = {got[3 * i], got[3 * i + 1] | (std::uint64_t(got[3 * i + 2]) << 32)};
            for (int b = 0; b < 2; ++b) {
                if (have[b] == want[b]) continue;
                differ[b]++;
                if (!within_one_angle_code(have[b], want[b], b ? tangent_bits64 : tangent_bits32)) beyond[b]++;
            }
        }
        for (int b = 0; b < 2; ++b) {
            const bool exact = bit_exact_required(mode);
            const bool pass = beyond[b] == 0 && (!exact || differ[b] == 0);
            print_tangent_row(b ? "tangent pack64" : "tangent pack32", ref, in.frames.size(), differ[b], beyond[b],
                              pass);
            tally.add(pass);
        }
    }
}

void verify_unpack(const std::string& dir, const Inputs& in, ToleranceMode mode, Tally& tally)
{
    for (Method ref : all_methods) {
        const auto got = read_words(dir + "/unpack_" + std::to_string(int(ref)) + ".bin", 14 * in.words.size());
        std::size_t differ[2] = {}, beyond[2] = {};
        for (std::size_t i = 0; i < in.words.size(); ++i) {
            const TangentFrame want[2] = {unpack_tangent_frame(ref, tangent_bits32, in.words[i] & 0xffffffffu),
                                          unpack_tangent_frame(ref, tangent_bits64, in.words[i])};
            for (int b = 0; b < 2; ++b) {
                float have[7];
                std::memcpy(have, got.data() + 14 * i + 7 * b, sizeof have);
                const float* w = &want[b].n.x;
                if (std::memcmp(have, w, sizeof have) != 0) differ[b]++;
                // test_tangent.cpp's bound: inversesqrt's 2 ULP through the tangent's sum.
                for (int c = 0; c < 7; ++c)
                    if (!(std::abs(have[c] - w[c]) <= 1e-6f)) {
                        beyond[b]++;
                        break;
                    }
            }
        }
        for (int b = 0; b < 2; ++b) {
            const bool pass = beyond[b] == 0 && (!bit_exact_required(mode) || differ[b] == 0);
            print_tangent_row(b ? "tangent unpack64" : "tangent unpack32", ref, in.words.size(), differ[b], beyond[b],
                              pass);
            tally.add(pass);
        }
    }
}

std::string first_line(const std::string& path)
{
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line.empty() ? "(unknown adapter)" : line;
}

int run_verify(const std::string& dir, const std::string& implementation, const std::string& rule,
               const std::string& denormal_rule)
{
    const auto man = read_manifest(dir);
    const Inputs in = make_inputs(man.at("count").get<std::size_t>(), man.at("seed").get<std::uint32_t>());
    const ToleranceMode mode = rule == "exact" ? ToleranceMode::bit_exact : ToleranceMode::vulkan_rules;
    std::printf("onb check (wgsl) in %s on %s\n", implementation.c_str(), first_line(dir + "/adapter.txt").c_str());
    std::printf(mode == ToleranceMode::bit_exact
                    ? "tolerance: 0 ULP for every method (IEEE division, no contraction, inversesqrt as 1 / sqrt)\n"
                    : "tolerance: Vulkan precision rules, 9.5u to 16u x component magnitude off the exact frame "
                      "(docs/tolerance.md); none for NaN and Inf input\n");
    Tally tally;
    const Denormals denormals = denormal_rule == "preserve" ? Denormals::preserve : Denormals::either;
    std::printf(denormals == Denormals::preserve
                    ? "denormals: preserved, as the reference\n"
                    : "denormals: preserved or flushed, per component (\"N flushed\": N components as the reference "
                      "with every denormal flushed)\n");
    verify_frames(dir, in, mode, denormals, tally);
    verify_pack(dir, in, mode, tally);
    verify_unpack(dir, in, mode, tally);
    if (tally.failed) {
        std::printf("%zu of %zu wgsl rows disagree with the reference beyond tolerance\n", tally.failed, tally.rows);
        return 1;
    }
    std::printf("all %zu wgsl rows agree with the reference within tolerance\n", tally.rows);
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"onb_wgsl: inputs for the WGSL harnesses, and their results against the C++ reference"};
    app.require_subcommand(1);
    std::string dir, implementation, rule = "exact", denormals = "either";
    std::size_t count = std::size_t(1) << 16;
    std::uint32_t seed = 1;
    auto* ex = app.add_subcommand("export", "write the inputs into DIR");
    ex->add_option("dir", dir, "folder")->required()->check(CLI::ExistingDirectory);
    ex->add_option("--count", count, "uniform directions in the random set")
        ->capture_default_str()
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 24));
    ex->add_option("--seed", seed, "seed of the random set")->capture_default_str();
    auto* re = app.add_subcommand("reference", "write the C++ reference's results into DIR, as a harness would");
    re->add_option("dir", dir, "folder with the inputs")->required()->check(CLI::ExistingDirectory);
    auto* ve = app.add_subcommand("verify", "compare the harness's results in DIR with the reference");
    ve->add_option("dir", dir, "folder")->required()->check(CLI::ExistingDirectory);
    ve->add_option("--implementation", implementation, "what ran the WGSL, for the report")->required();
    ve->add_option("--rule", rule, "exact: bit-exact where onb check asks it on lavapipe; bound: Vulkan's rules")
        ->capture_default_str()
        ->check(CLI::IsMember({"exact", "bound"}));
    ve->add_option("--denormals", denormals, "preserve, or either: preserved or flushed to zero, per component")
        ->capture_default_str()
        ->check(CLI::IsMember({"preserve", "either"}));
    try {
        app.parse(argc, argv);
        if (*ex) return run_export(dir, count, seed);
        if (*re) {
            const auto man = read_manifest(dir);
            return run_reference(dir, man.at("count").get<std::size_t>(), man.at("seed").get<std::uint32_t>());
        }
        return run_verify(dir, implementation, rule, denormals);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "onb_wgsl: %s\n", e.what());
        return 2;
    }
}
