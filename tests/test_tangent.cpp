// Packed tangent frames (onb_tangent.glsl, onb/tangent.hpp): round-trip
// bounds and bad input on the CPU twin, then the device against the twin,
// bit for bit on lavapipe, for pack and unpack.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

#include "gpu/tangent_runner.hpp"
#include "onb/tangent.hpp"
#include "study/check.hpp"
#include "study/pack_accuracy.hpp"
#include "test_support.hpp"

using namespace onb;

namespace {

const float inf = std::numeric_limits<float>::infinity();
const float nan = std::numeric_limits<float>::quiet_NaN();

// Every combination of awkward normals, tangents and w (bad input and the
// cases next to it).
std::vector<TangentFrame> bad_input_frames()
{
    const std::vector<glm::vec3> vectors = {
        {0, 0, 0}, {-0.0f, -0.0f, -0.0f}, {nan, 0, 1}, {0, inf, 0}, {-inf, 1, 1}, {inf, inf, inf},
        {1e38f, 1e38f, 1e38f}, {1e-40f, 0, 0}, {1e-40f, 1e-40f, -1e-40f}, {1e-30f, 0, 0}, {0, 0, -1},
        {0, 0, 1}, {-0.0f, 0.0f, -1.0f}, {1, 0, -0.0f}, {0, -1, 0}, {3, 4, 12}, {0.6f, 0.8f, -0.0f}, {1, 1, 1}};
    std::vector<TangentFrame> out;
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

std::vector<TangentFrame> all_test_frames(std::size_t random_count)
{
    std::vector<TangentFrame> frames = study::random_frames(random_count, 7);
    for (const auto& set : study::stress_frame_sets(7)) frames.insert(frames.end(), set.frames.begin(), set.frames.end());
    const auto bad = bad_input_frames();
    frames.insert(frames.end(), bad.begin(), bad.end());
    return frames;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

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
        const study::PackStats s = study::measure_pack(default_tangent_reference, tangent_layout32, set.frames);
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
        EXPECT_EQ(study::measure_pack(default_tangent_reference, tangent_layout32, away_from_south).perturbed_flips_absolute,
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
        study::measure_pack(default_tangent_reference, tangent_layout64, study::random_frames(100000, 5));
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
    const study::PackStats eq = study::measure_pack(Method::branchless, tangent_layout32, sets[1].frames);
    EXPECT_GT(eq.naive_failures, sets[1].frames.size() / 4);
    EXPECT_EQ(eq.over_one_degree, 0u);
    const study::PackStats hm = study::measure_pack(Method::hughes_moller, tangent_layout32, sets[2].frames);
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
    for (const float pw : {0.0f, -0.0f, nan, 5.0f}) EXPECT_EQ(pack_tangent_frame(glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), pw) >> 31, 0u);
    for (const float nw : {-1e-30f, -7.0f, -inf}) EXPECT_EQ(pack_tangent_frame(glm::vec3(0, 0, 1), glm::vec3(1, 0, 0), nw) >> 31, 1u);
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
            const TangentFrame f = unpack_tangent_frame(m, tangent_layout32, p);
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
            const TangentFrame f = unpack_tangent_frame(m, tangent_layout64, p);
            ASSERT_TRUE(finite(f.n) && finite(f.t) && (f.w == 1.0f || f.w == -1.0f)) << name(m) << " word " << p;
            ASSERT_LT(std::abs(glm::dot(f.n, f.t)), bound) << name(m) << " word " << p;
        }
    }
}

// --- The device against the twin.

class DeviceTangent : public ::testing::Test {
protected:
    void TearDown() override { EXPECT_EQ(test::device().validation_messages(), 0u); }
};

bool exact_device() { return tolerance_mode(test::device().info()) == ToleranceMode::bit_exact_where_possible; }

TEST_F(DeviceTangent, PackEqualsTheTwinBitForBit)
{
    TangentRunner runner(test::device(), 64, 1 << 14); // several chunks
    const auto frames = all_test_frames(20000);
    for (const int bits : {32, 64})
        for (const Method m : all_methods) {
            const TangentLayout l = bits == 64 ? tangent_layout64 : tangent_layout32;
            const auto words = runner.pack(m, bits, frames);
            ASSERT_EQ(words.size(), frames.size());
            std::size_t differ = 0, beyond = 0;
            for (std::size_t i = 0; i < frames.size(); ++i) {
                const std::uint64_t want = pack_tangent_frame(m, l, frames[i].n, frames[i].t, frames[i].w);
                if (words[i] == want) continue;
                differ++;
                // inversesqrt (hughes-moller, stark) may move the angle by one code.
                const std::uint64_t angle_mask = ((std::uint64_t(1) << l.angle_bits) - 1) << (2 * l.normal_bits);
                const auto a = [&](std::uint64_t p) { return std::int64_t((p & angle_mask) >> (2 * l.normal_bits)); };
                const std::int64_t d = std::abs(a(words[i]) - a(want));
                if ((words[i] & ~angle_mask) != (want & ~angle_mask) || (d != 1 && d != (1 << l.angle_bits) - 1))
                    beyond++;
            }
            SCOPED_TRACE(std::string(name(m)) + " " + std::to_string(bits));
            if (exact_device() && exact_on_ieee_driver(m)) {
                EXPECT_EQ(differ, 0u);
            }
            EXPECT_EQ(beyond, 0u);
        }
}

TEST_F(DeviceTangent, UnpackEqualsTheTwinBitForBit)
{
    TangentRunner runner(test::device(), 64, 1 << 14);
    std::vector<std::uint64_t> words;
    for (std::uint64_t k = 0; k < 40000; ++k) words.push_back((k * 0x9e3779b97f4a7c15ull) >> 17);
    for (const std::uint64_t special : {0ull, 0xffffffffull, 0x7fffffffull, 0x80000000ull, 0x000ffbffull,
                                        0x000003ffull, 0xfffffc00ull})
        words.push_back(special);
    for (const auto& f : all_test_frames(2000)) words.push_back(pack_tangent_frame(f.n, f.t, f.w));
    for (const int bits : {32, 64})
        for (const Method m : all_methods) {
            const TangentLayout l = bits == 64 ? tangent_layout64 : tangent_layout32;
            std::vector<std::uint64_t> in = words;
            if (bits == 32)
                for (auto& p : in) p &= 0xffffffffu;
            const auto got = runner.unpack(m, bits, in);
            std::size_t differ = 0, beyond = 0;
            for (std::size_t i = 0; i < in.size(); ++i) {
                const TangentFrame want = unpack_tangent_frame(m, l, in[i]);
                const float d[7] = {got[i].n.x - want.n.x, got[i].n.y - want.n.y, got[i].n.z - want.n.z,
                                    got[i].t.x - want.t.x, got[i].t.y - want.t.y, got[i].t.z - want.t.z,
                                    got[i].w - want.w};
                bool same = std::memcmp(&got[i], &want, sizeof want) == 0;
                if (!same) differ++;
                // inversesqrt's 2 ULP, carried through the tangent's sum.
                for (const float e : d)
                    if (!(std::abs(e) <= 1e-6f)) {
                        beyond++;
                        break;
                    }
            }
            SCOPED_TRACE(std::string(name(m)) + " " + std::to_string(bits));
            if (exact_device() && exact_on_ieee_driver(m)) {
                EXPECT_EQ(differ, 0u);
            }
            EXPECT_EQ(beyond, 0u);
        }
}

// The device's own round trip (pack, then unpack, both on the device) of
// every stress set and 10^5 random frames, within the CPU bounds above.
TEST_F(DeviceTangent, RoundTripOfStressSetsWithinBounds)
{
    TangentRunner runner(test::device());
    std::vector<study::FrameSet> sets = study::stress_frame_sets(9);
    sets.push_back({"random", "", study::random_frames(100000, 9)});
    for (const auto& set : sets) {
        const auto back = runner.unpack(default_tangent_reference, 32,
                                        runner.pack(default_tangent_reference, 32, set.frames));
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

// CI's slice of the exhaustive decode: every 4099th word (odd, so the slice
// covers every field's values), the same figure as the twin over those words.
TEST_F(DeviceTangent, StridedDecodeOfAllWordsIsFiniteAndOrthonormal)
{
    TangentRunner runner(test::device());
    const std::uint32_t stride = 4099, count = 1u << 20;
    const UnpackAllResult r = runner.unpack_all(default_tangent_reference, 12345, stride, count);
    EXPECT_EQ(r.nonfinite, 0u);
    EXPECT_EQ(r.bad_handedness, 0u);
    EXPECT_LT(r.largest_deviation, 1e-6f);
    EXPECT_GT(r.largest_deviation, 0.0f); // the counters were written
}

} // namespace
