// Packed tangent frames (onb_tangent.glsl, onb/tangent.hpp): round-trip
// bounds and bad input on the CPU twin, then the device against the twin,
// bit for bit on lavapipe, for pack and unpack.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>

#include "gpu/tangent_runner.hpp"
#include "onb/tangent.hpp"
#include "study/compare.hpp"
#include "study/pack_accuracy.hpp"
#include "study/pack_peers.hpp"
#include "tangent_golden.hpp"
#include "test_support.hpp"

using namespace onb;
using namespace onb::study;

namespace {

const float inf = std::numeric_limits<float>::infinity();
const float nan = std::numeric_limits<float>::quiet_NaN();

std::vector<TangentFrame> all_test_frames(std::size_t random_count)
{
    std::vector<TangentFrame> frames = study::random_frames(random_count, 7);
    for (const auto& set : study::stress_frame_sets(7))
        frames.insert(frames.end(), set.frames.begin(), set.frames.end());
    const auto bad = study::bad_input_frames();
    frames.insert(frames.end(), bad.begin(), bad.end());
    return frames;
}

bool finite(const glm::vec3& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// --- The format on the CPU.

// The bounds: the largest errors are properties of the lattices (the
// encoders pick the nearest of the neighbouring codes), so more frames cannot
// push them much past what 10^6 random frames and the stress sets gave:
// normal 0.1577 deg, rotation 0.1799 deg (docs/tangent.md). The margin, 5.7% on
// the normal and 11% on the rotation (to the goal of 0.2 deg), covers
// frames nearer a cell's far corner than any sampled; a change of lattice or
// encoder that loses even a quarter of a bit fails them.
TEST(Tangent, RoundTripWithinBoundsOnRandomAndStressSets)
{
    std::vector<study::FrameSet> sets = study::stress_frame_sets(3);
    sets.push_back({"random", "", study::random_frames(200000, 3)});
    for (const auto& set : sets) {
        const study::PackStats s = study::measure_pack(default_tangent_reference, tangent_bits32, set.frames);
        SCOPED_TRACE(set.name);
        EXPECT_LE(s.normal_max, 0.1667);
        EXPECT_LE(s.rotation_max, 0.2);
        if (set.name == "random") {
            EXPECT_LE(s.rotation_rms, 0.105); // 0.098 measured at 10^6
        }
        EXPECT_EQ(s.over_one_degree, 0u);
        EXPECT_EQ(s.handedness_errors, 0u);
        // Built from the decoded normal, continuous never flips under the
        // relative perturbation (any conforming driver running our decoder),
        // and under the absolute one only at -z itself, its singular point.
        EXPECT_EQ(s.perturbed_flips, 0u);
        study::FrameInputs away_from_south;
        for (const auto& f : set.frames) {
            glm::vec3 n, t;
            float w;
            unpack_tangent_frame(pack_tangent_frame(f.n, f.t, f.w), n, t, w);
            if (n != glm::vec3(0, 0, -1)) away_from_south.push_back(f);
        }
        EXPECT_EQ(
            study::measure_pack(default_tangent_reference, tangent_bits32, away_from_south).perturbed_flips_absolute,
            0u);
    }
}

// 21:21:21:1: 7.8e-5 deg normal, 1.2e-4 deg rotation measured over 10^6
// random frames; the bounds leave 10%. (Picking the nearest code by a dot
// product instead of a cross product, whose digits cancel at these cell
// sizes, gave 2.4e-4 and 2.9e-4: this test catches that.)
TEST(Tangent, SixtyFourBitLayoutIsNearFloat)
{
    const study::PackStats s =
        study::measure_pack(default_tangent_reference, tangent_bits64, study::random_frames(100000, 5));
    EXPECT_LE(s.normal_max, 8.6e-5);
    EXPECT_LE(s.rotation_max, 1.32e-4);
    EXPECT_EQ(s.handedness_errors, 0u);
}

// The naive encoder (reference from the exact normal) fails where the
// reference turns fast or jumps: a count that must not be zero, or the
// format's reason to use the decoded normal would be untested.
TEST(Tangent, NaiveEncoderFailsWhereTheDecodedOneDoesNot)
{
    const auto sets = study::stress_frame_sets(3);
    const study::PackStats eq = study::measure_pack(Method::branchless, tangent_bits32, sets[1].frames);
    EXPECT_GT(eq.naive_failures, sets[1].frames.size() / 4);
    EXPECT_EQ(eq.over_one_degree, 0u);
    const study::PackStats hm = study::measure_pack(Method::hughes_moller, tangent_bits32, sets[2].frames);
    EXPECT_GT(hm.naive_failures, 0u);
    EXPECT_GT(hm.perturbed_flips, 0u); // ties |x| = |z| break under perturbation
}

TEST(Tangent, BadInputIsDefined)
{
    glm::vec3 n, t;
    float w;
    // Zero, NaN and Inf normals become +z; their tangent the reference's b1.
    for (const glm::vec3 bad : {glm::vec3(0), glm::vec3(nan, 0, 1), glm::vec3(0, inf, 0), glm::vec3(1e-40f, 0, 0)}) {
        unpack_tangent_frame(pack_tangent_frame(bad, glm::vec3(1, 0, 0), 1.0f), n, t, w);
        EXPECT_EQ(n, glm::vec3(0, 0, 1));
    }
    Basis<float> ref = compute(default_tangent_reference, glm::vec3(0.6f, 0, 0.8f));
    for (const glm::vec3 bad : {glm::vec3(0), glm::vec3(nan, 0, 0), glm::vec3(0, -inf, 0), glm::vec3(0.6f, 0, 0.8f),
                                glm::vec3(-1.2f, 0, -1.6f)}) {
        const std::uint32_t p = pack_tangent_frame(glm::vec3(0.6f, 0, 0.8f), bad, -1.0f);
        EXPECT_EQ((p >> 20) & 0x7ffu, 0u); // angle code 0
        unpack_tangent_frame(p, n, t, w);
        EXPECT_LT(glm::distance(t, ref.b1), 1e-6f);
        EXPECT_EQ(w, -1.0f);
    }
    // w: only its sign; 0, -0 and NaN give +1.
    for (const float pw : {0.0f, -0.0f, nan, 5.0f})
        EXPECT_EQ(pack_tangent_frame(glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), pw) >> 31, 0u);
    for (const float nw : {-1e-30f, -7.0f, -inf})
        EXPECT_EQ(pack_tangent_frame(glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), nw) >> 31, 1u);
    // Non-unit input: scaling by a power of two changes no bit; 1e38 (whose
    // squares overflow) still gives the frame within the round trip's bound.
    for (const auto& f : study::random_frames(2000, 11)) {
        const std::uint32_t p = pack_tangent_frame(f.n, f.t, f.w);
        EXPECT_EQ(pack_tangent_frame(f.n * 0x1p100f, f.t * 0x1p-100f, f.w), p);
        unpack_tangent_frame(pack_tangent_frame(f.n * 1e38f, f.t * 1e38f, f.w), n, t, w);
        EXPECT_GT(glm::dot(n, f.n), std::cos(0.17f * 3.14159265f / 180.0f));
        EXPECT_GT(glm::dot(t, f.t), std::cos(0.2f * 3.14159265f / 180.0f));
    }
    // A tangent not perpendicular to n is made so against the input normal.
    const glm::vec3 n0 = glm::normalize(glm::vec3(1, 2, 3)), t0 = glm::normalize(glm::cross(n0, glm::vec3(0, 0, 1)));
    unpack_tangent_frame(pack_tangent_frame(n0, t0 + 0.7f * n0, 1.0f), n, t, w);
    EXPECT_LT(std::acos(std::min(1.0f, glm::dot(t, t0))), 0.2f * 3.14159265f / 180.0f);
}

// A strided sample of all 2^32 words (the exhaustive run is on the device):
// finite, unit, orthogonal, w = +-1, right-handed when w = +1.
TEST(Tangent, SampledWordsDecodeToOrthonormalFrames)
{
    for (const Method m : all_methods) {
        // Frisvad's references lose precision near -z (1.7e-2 and 7.5e-3
        // measured over this sample), which the format's docs warn of; the
        // others are float-exact (6e-7 measured, 2 ULP of 1 allowed + 1).
        const bool frisvad_like = m == Method::frisvad || m == Method::frisvad_max;
        const float bound = frisvad_like ? 5e-2f : 1.2e-6f;
        float worst = 0;
        for (std::uint64_t k = 0; k < (1u << 16); ++k) {
            const std::uint32_t p = std::uint32_t(k * 65521u + (k >> 8) * 0x80000000u);
            const TangentFrame f = unpack_tangent_frame(m, tangent_bits32, p);
            ASSERT_TRUE(finite(f.n) && finite(f.t)) << name(m) << " word " << p;
            ASSERT_TRUE(f.w == 1.0f || f.w == -1.0f);
            const glm::mat3 tbn_m = tbn(f);
            const float det = glm::dot(glm::cross(tbn_m[0], tbn_m[1]), tbn_m[2]);
            ASSERT_NEAR(det, f.w, bound) << name(m) << " word " << p;
            worst = std::max({worst, std::abs(glm::dot(f.n, f.n) - 1), std::abs(glm::dot(f.t, f.t) - 1),
                              std::abs(glm::dot(f.n, f.t))});
        }
        EXPECT_LT(worst, bound) << name(m);
        // The 64-bit layout cannot be decoded exhaustively: 2^16 scattered words.
        for (std::uint64_t k = 0; k < (1u << 16); ++k) {
            const std::uint64_t p = k * 0x9e3779b97f4a7c15ull;
            const TangentFrame f = unpack_tangent_frame(m, tangent_bits64, p);
            ASSERT_TRUE(finite(f.n) && finite(f.t) && (f.w == 1.0f || f.w == -1.0f)) << name(m) << " word " << p;
            ASSERT_LT(std::abs(glm::dot(f.n, f.t)), bound) << name(m) << " word " << p;
        }
    }
}

// --- The measures behind docs/tangent.md's tables.

// study::rotation_angle against known rotations: theta about an axis, by
// Rodrigues' formula, applied to a frame that is not the identity.
TEST(RotationAngle, KnownRotations)
{
    const glm::dvec3 axis = glm::normalize(glm::dvec3(1, -2, 0.5));
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.4, -0.8));
    const glm::dvec3 t = glm::normalize(glm::cross(n, glm::dvec3(0, 0, 1)));
    const glm::dvec3 a[3] = {t, glm::cross(n, t), n};
    const auto rotate = [&](const glm::dvec3& v, double theta) {
        return v * std::cos(theta) + glm::cross(axis, v) * std::sin(theta) +
               axis * glm::dot(axis, v) * (1 - std::cos(theta));
    };
    const double pi = 3.14159265358979323846;
    EXPECT_NEAR(study::rotation_angle(a, a), 0.0, 1e-15); // a is orthonormal to rounding
    for (const double degrees : {0.1, 1.0, 90.0, 179.0}) {
        const double theta = degrees * pi / 180;
        const glm::dvec3 b[3] = {rotate(a[0], theta), rotate(a[1], theta), rotate(a[2], theta)};
        EXPECT_NEAR(study::rotation_angle(a, b), theta, 1e-12 * std::max(1.0, theta)) << degrees << " deg";
        EXPECT_NEAR(study::rotation_angle(b, a), theta, 1e-12 * std::max(1.0, theta)) << degrees << " deg back";
    }
}

// The peers of docs/tangent.md's "Peers at equal bits" (the figures of
// docs/charts/pack_peers.md, 10^6 frames) over 10^5 frames: each RMS within
// 5% both ways (a peer quantised one bit finer or coarser moves it by far
// more), each largest error at most 10% over the table and over half of it,
// no handedness lost.
TEST(PackPeers, RoundTripWithinTheTablesBounds)
{
    struct Row {
        const char* name;
        double normal_rms, normal_max, rotation_rms, rotation_max;
    };
    const Row table[] = {
        {"onb 10:10:11:1", 0.0839, 0.158, 0.0982, 0.179},
        {"DOOM Eternal angle", 0.0922, 0.235, 0.105, 0.248},
        {"smallest-three", 0.098, 0.304, 0.125, 0.32},
        {"QTangent 4x8", 0.37, 1.07, 0.454, 1.1},
        {"vierkant 12:12:7:1", 0.023, 0.0588, 0.812, 1.41},
        {"onb 21:21:21:1", 4.09e-05, 7.81e-05, 6.46e-05, 0.00012},
        {"QTangent 4x16", 0.00143, 0.00335, 0.00175, 0.00367},
        {"Godot 4 oct+oct", 0.00144, 0.00367, 0.00233, 0.00712},
    };
    const auto stats = study::measure_peers(study::random_frames(100000, 21));
    ASSERT_EQ(stats.size(), std::size(table));
    for (const Row& row : table) {
        SCOPED_TRACE(row.name);
        const auto s = std::find_if(stats.begin(), stats.end(), [&](const auto& p) { return p.name == row.name; });
        ASSERT_NE(s, stats.end());
        EXPECT_EQ(s->frames, 100000u);
        EXPECT_EQ(s->handedness_errors, 0u);
        EXPECT_NEAR(s->normal_rms, row.normal_rms, 0.05 * row.normal_rms);
        EXPECT_NEAR(s->rotation_rms, row.rotation_rms, 0.05 * row.rotation_rms);
        EXPECT_LE(s->normal_max, 1.1 * row.normal_max);
        EXPECT_GE(s->normal_max, 0.5 * row.normal_max);
        EXPECT_LE(s->rotation_max, 1.1 * row.rotation_max);
        EXPECT_GE(s->rotation_max, 0.5 * row.rotation_max);
    }
}

// --- The frozen format: tests/data/tangent_golden.txt (words of 2026-12-18).

using test::same_bits;

std::string read_text(const std::string& path)
{
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The table has both directions for every layout and reference, every float
// in its exact spelling, and names the format that the C++ twin, both shader
// includes and docs/tangent.md name.
TEST(TangentGolden, TableIsWholeAndNamesTheFormat)
{
    const test::GoldenTable g = test::read_golden();
    EXPECT_EQ(g.format, tangent_format);
    EXPECT_EQ(std::string(tangent_format), "onb-tangent-" + std::to_string(tangent_format_version));
    std::map<std::tuple<bool, int, Method>, int> count;
    for (const auto& l : g.lines) {
        count[{l.pack, l.layout, l.reference}]++;
        const float* f = &l.frame.n.x;
        for (int k = 0; k < 7; ++k) {
            EXPECT_EQ(l.frame_text[k], test::golden_spelling(f[k])) << "line " << l.line;
        }
        if (l.layout == 32) {
            EXPECT_EQ(l.word >> 32, 0u) << "line " << l.line;
        }
    }
    for (const bool pack : {true, false})
        for (const int bits : {32, 64})
            for (const Method m : all_methods) {
                // The exact forms came after the table was frozen; their
                // reference frames are branchless's bits wherever every component is
                // 2^-60 or more (tests/exact_proof.cpp proves the quotient).
                if (info(m).exact_form) continue;
                EXPECT_GE((count[{pack, bits, m}]), 5) << pack << " " << bits << " " << name(m);
            }
    EXPECT_GE(g.lines.size(), 300u);
    const std::string version = "#define ONB_TANGENT_FORMAT_VERSION " + std::to_string(tangent_format_version);
    for (const char* file : {"shaders/onb_tangent.glsl", "shaders/onb_tangent.hlsl", "docs/tangent.md"}) {
        const std::string text = read_text(std::string(ONB_SOURCE_DIR) + "/" + file);
        EXPECT_NE(text.find(tangent_format), std::string::npos) << file << " does not name " << tangent_format;
        if (file[0] == 's') {
            EXPECT_NE(text.find(version), std::string::npos) << file << " lacks '" << version << "'";
        }
    }
}

// The C++ twin, through the runtime overloads and (continuous, the default)
// through the templates, gives every golden word and every decoded bit.
TEST(TangentGolden, CppTwinGivesTheGoldenBits)
{
    std::size_t lines = 0;
    for (const auto& g : test::read_golden().lines) {
        SCOPED_TRACE("tangent_golden.txt:" + std::to_string(g.line));
        const TangentBits l = g.layout == 64 ? tangent_bits64 : tangent_bits32;
        const TangentFrame& f = g.frame;
        const bool templates = g.reference == default_tangent_reference;
        if (g.pack) {
            EXPECT_EQ(pack_tangent_frame(g.reference, l, f.n, f.t, f.w), g.word);
            if (templates && g.layout == 32) {
                EXPECT_EQ(pack_tangent_frame(f.n, f.t, f.w), g.word);
            }
            if (templates && g.layout == 64) {
                EXPECT_EQ(pack_tangent_frame64(f.n, f.t, f.w), g.word);
            }
        } else {
            const TangentFrame got = unpack_tangent_frame(g.reference, l, g.word);
            EXPECT_TRUE(same_bits(got, f)) << "decoded " << test::golden_spelling(got);
            TangentFrame t;
            if (templates && g.layout == 32) unpack_tangent_frame(std::uint32_t(g.word), t.n, t.t, t.w);
            if (templates && g.layout == 64) unpack_tangent_frame64(g.word, t.n, t.t, t.w);
            if (templates) {
                EXPECT_TRUE(same_bits(t, f));
            }
        }
        lines++;
    }
    EXPECT_GE(lines, 300u);
}

// The one code above 2m of an octahedral axis (1023 in the 32-bit word,
// 2^21 - 1 in the 64-bit one) decodes as 2m, bit for bit.
TEST(TangentGolden, TopOctahedralCodeDecodesAsTheOneBelow)
{
    for (const auto& g : test::read_golden().lines) {
        if (g.pack) continue;
        const TangentBits l = g.layout == 64 ? tangent_bits64 : tangent_bits32;
        const std::uint64_t top = (std::uint64_t(1) << l.normal_bits) - 1;
        for (const int shift : {0, l.normal_bits}) {
            const std::uint64_t field = top << shift;
            const std::uint64_t below = (g.word & ~field) | ((top - 1) << shift), at_top = g.word | field;
            EXPECT_TRUE(
                same_bits(unpack_tangent_frame(g.reference, l, at_top), unpack_tangent_frame(g.reference, l, below)))
                << "line " << g.line << " shift " << shift;
        }
    }
}

// --- The device against the twin.

class DeviceTangent : public ::testing::Test {
protected:
    void TearDown() override { EXPECT_EQ(test::device().validation_messages(), 0u); }
};

bool exact_device()
{
    return tolerance_mode(test::device().info()) == ToleranceMode::bit_exact;
}

using test::within_one_angle_code;
using test::within_unpack_tolerance;

TEST_F(DeviceTangent, PackEqualsTheTwinBitForBit)
{
    gpu::TangentRunner runner(test::device(), 64, 1 << 14); // several chunks
    const auto frames = all_test_frames(20000);
    for (const int bits : {32, 64})
        for (const Method m : all_methods) {
            const TangentBits l = bits == 64 ? tangent_bits64 : tangent_bits32;
            const auto words = runner.pack(m, bits, frames);
            ASSERT_EQ(words.size(), frames.size());
            std::size_t differ = 0, beyond = 0;
            for (std::size_t i = 0; i < frames.size(); ++i) {
                const std::uint64_t want = pack_tangent_frame(m, l, frames[i].n, frames[i].t, frames[i].w);
                if (words[i] == want) continue;
                differ++;
                if (!within_one_angle_code(words[i], want, l)) beyond++;
            }
            SCOPED_TRACE(std::string(name(m)) + " " + std::to_string(bits));
            if (exact_device()) {
                EXPECT_EQ(differ, 0u);
            }
            EXPECT_EQ(beyond, 0u);
        }
}

TEST_F(DeviceTangent, UnpackEqualsTheTwinBitForBit)
{
    gpu::TangentRunner runner(test::device(), 64, 1 << 14);
    std::vector<std::uint64_t> words;
    for (std::uint64_t k = 0; k < 40000; ++k) words.push_back((k * 0x9e3779b97f4a7c15ull) >> 17);
    for (const std::uint64_t special :
         {0ull, 0xffffffffull, 0x7fffffffull, 0x80000000ull, 0x000ffbffull, 0x000003ffull, 0xfffffc00ull})
        words.push_back(special);
    for (const auto& f : all_test_frames(2000)) words.push_back(pack_tangent_frame(f.n, f.t, f.w));
    for (const int bits : {32, 64})
        for (const Method m : all_methods) {
            const TangentBits l = bits == 64 ? tangent_bits64 : tangent_bits32;
            std::vector<std::uint64_t> in = words;
            if (bits == 32)
                for (auto& p : in) p &= 0xffffffffu;
            const auto got = runner.unpack(m, bits, in);
            std::size_t differ = 0, beyond = 0;
            for (std::size_t i = 0; i < in.size(); ++i) {
                const TangentFrame want = unpack_tangent_frame(m, l, in[i]);
                if (std::memcmp(&got[i], &want, sizeof want) != 0) differ++;
                if (!within_unpack_tolerance(got[i], want)) beyond++;
            }
            SCOPED_TRACE(std::string(name(m)) + " " + std::to_string(bits));
            if (exact_device()) {
                EXPECT_EQ(differ, 0u);
            }
            EXPECT_EQ(beyond, 0u);
        }
}

// The golden words through the GLSL kernels (onb_pack.comp, onb_unpack.comp)
// for every layout and reference: bit for bit where the twin tests ask for
// it (and on lavapipe for all seven), else within their tolerance.
TEST_F(DeviceTangent, GoldenWordsAndFramesOnTheDevice)
{
    const test::GoldenTable g = test::read_golden();
    gpu::TangentRunner runner(test::device());
    std::size_t checked = 0;
    for (const int bits : {32, 64})
        for (const Method m : all_methods) {
            const TangentBits l = bits == 64 ? tangent_bits64 : tangent_bits32;
            std::vector<const test::GoldenLine*> packs, unpacks;
            std::vector<TangentFrame> frames;
            std::vector<std::uint64_t> words;
            for (const auto& line : g.lines) {
                if (line.layout != bits || line.reference != m) continue;
                (line.pack ? packs : unpacks).push_back(&line);
                if (line.pack)
                    frames.push_back(line.frame);
                else
                    words.push_back(line.word);
            }
            const bool exact = exact_device();
            const auto got_words = runner.pack(m, bits, frames);
            const auto got_frames = runner.unpack(m, bits, words);
            for (std::size_t i = 0; i < packs.size(); ++i, ++checked) {
                SCOPED_TRACE("tangent_golden.txt:" + std::to_string(packs[i]->line));
                if (exact) {
                    EXPECT_EQ(got_words[i], packs[i]->word);
                } else
                    EXPECT_TRUE(within_one_angle_code(got_words[i], packs[i]->word, l));
            }
            for (std::size_t i = 0; i < unpacks.size(); ++i, ++checked) {
                SCOPED_TRACE("tangent_golden.txt:" + std::to_string(unpacks[i]->line));
                if (exact) {
                    EXPECT_TRUE(same_bits(got_frames[i], unpacks[i]->frame));
                } else
                    EXPECT_TRUE(within_unpack_tolerance(got_frames[i], unpacks[i]->frame));
            }
        }
    EXPECT_GE(checked, 300u);
}

// The device's own round trip (pack, then unpack, both on the device) of
// every stress set and 10^5 random frames, within the CPU bounds above.
TEST_F(DeviceTangent, RoundTripOfStressSetsWithinBounds)
{
    gpu::TangentRunner runner(test::device());
    std::vector<study::FrameSet> sets = study::stress_frame_sets(9);
    sets.push_back({"random", "", study::random_frames(100000, 9)});
    for (const auto& set : sets) {
        const auto back =
            runner.unpack(default_tangent_reference, 32, runner.pack(default_tangent_reference, 32, set.frames));
        double normal_max = 0, rotation_max = 0;
        for (std::size_t i = 0; i < set.frames.size(); ++i) {
            const TangentFrame& f = set.frames[i];
            const glm::dvec3 n = glm::normalize(glm::dvec3(f.n));
            const glm::dvec3 t = glm::normalize(glm::dvec3(f.t) - glm::dot(glm::dvec3(f.t), n) * n);
            const glm::dvec3 ideal[3] = {t, (f.w < 0 ? -1.0 : 1.0) * glm::cross(n, t), n};
            const glm::dvec3 got[3] = {glm::dvec3(back[i].t),
                                       double(back[i].w) * glm::cross(glm::dvec3(back[i].n), glm::dvec3(back[i].t)),
                                       glm::dvec3(back[i].n)};
            normal_max = std::max(normal_max, std::acos(std::min(1.0, glm::dot(n, got[2]))) * 180 / 3.14159265358979);
            rotation_max = std::max(rotation_max, study::rotation_angle(ideal, got) * 180 / 3.14159265358979);
        }
        SCOPED_TRACE(set.name);
        EXPECT_LE(normal_max, 0.1667); // acos loses digits near 0, not near this bound
        EXPECT_LE(rotation_max, 0.2);
    }
}

// The figure onb_unpack_all.comp folds, computed by the C++ twin over the
// same words: the largest deviation from orthonormal of (t, b, n) in float
// (as the kernel: | |v|^2 - 1 | and the three dot products), non-finite
// frames, w not +-1.
gpu::UnpackAllResult twin_unpack_all(Method m, std::uint32_t base, std::uint32_t stride, std::uint32_t count)
{
    gpu::UnpackAllResult r;
    r.words = count;
    const auto dot = [](const glm::vec3& a, const glm::vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
    for (std::uint32_t k = 0; k < count; ++k) {
        const TangentFrame f = unpack_tangent_frame(m, tangent_bits32, std::uint32_t(base + k * stride));
        const glm::vec3 b = f.w * glm::cross(f.n, f.t);
        if (!finite(f.n) || !finite(f.t) || !finite(b)) {
            r.nonfinite++;
        } else {
            float d = std::max(std::max(std::abs(dot(f.n, f.n) - 1.0f), std::abs(dot(f.t, f.t) - 1.0f)),
                               std::abs(dot(b, b) - 1.0f));
            d = std::max(d, std::max(std::max(std::abs(dot(f.n, f.t)), std::abs(dot(f.n, b))), std::abs(dot(f.t, b))));
            r.largest_deviation = std::max(r.largest_deviation, d);
        }
        if (f.w != 1.0f && f.w != -1.0f) r.bad_handedness++;
    }
    return r;
}

// CI's slice of the exhaustive decode (docs/tangent.md's table, every
// reference): every 4099th word of 2^20 (odd, so the slice covers every
// field's values), on the device against the twin's own figure over the same
// words. On lavapipe the figure is the twin's to the bit; elsewhere within
// 2 ULP of 1, Frisvad's references aside: they lose precision near -z (the
// exhaustive run found 4.8e-2 and 1.4e-2), and their figure moves with any
// ulp of its input. The others' frames are orthonormal to 1e-6.
TEST_F(DeviceTangent, StridedDecodeOfAllWordsMatchesTheTwinForEveryReference)
{
    gpu::TangentRunner runner(test::device());
    const std::uint32_t base = 12345, stride = 4099, count = 1u << 20;
    for (const Method m : all_methods) {
        SCOPED_TRACE(std::string(name(m)));
        const gpu::UnpackAllResult r = runner.unpack_all(m, base, stride, count);
        const gpu::UnpackAllResult want = twin_unpack_all(m, base, stride, count);
        EXPECT_EQ(r.words, std::uint64_t(count));
        EXPECT_EQ(r.nonfinite, 0u);
        EXPECT_EQ(r.bad_handedness, 0u);
        EXPECT_EQ(want.nonfinite, 0u);
        EXPECT_EQ(want.bad_handedness, 0u);
        const bool frisvad_like = m == Method::frisvad || m == Method::frisvad_max;
        if (test::device().info().is_exact_cpu_driver()) {
            EXPECT_EQ(r.largest_deviation, want.largest_deviation);
        } else if (!frisvad_like) { // Frisvad's figure near -z moves with any ulp of its input
            EXPECT_NEAR(r.largest_deviation, want.largest_deviation, 2.4e-7f);
        }
        EXPECT_LT(r.largest_deviation, frisvad_like ? 5e-2f : 1e-6f);
        EXPECT_GT(r.largest_deviation, 0.0f); // the counters were written
    }
}

} // namespace
