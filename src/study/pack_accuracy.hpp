// pack_accuracy.hpp — how well a packed tangent frame (onb/tangent.hpp)
// comes back: the errors of `onb pack-accuracy`, the failures of the naive
// encoder, the frames that flip when a decoder's normal is rounded
// differently; and the command's run, table, JSON and pass rule.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "onb/method.hpp"
#include "onb/tangent.hpp"
#include "gpu/tangent_runner.hpp"
#include "study/pack_peers.hpp"

namespace onb::study {

// One input frame of `onb pack`: normal, tangent, handedness.
using FrameInput = TangentFrame;
using FrameInputs = std::vector<FrameInput>;

struct FrameSet {
    std::string name;
    std::string description;
    FrameInputs frames;
};

// Uniform normals (Marsaglia in double, rounded), a uniform tangent angle
// around each and w = +-1 at random, from pcg4d(index, seed): the same set
// for the same (count, seed).
FrameInputs random_frames(std::size_t count, std::uint32_t seed);

// The stress sets: poles (within 1e-8 .. 1e-1 of +-z, and +-z exactly), the
// equator band (z = +-0, +-1e-30, +-1e-7, +-1e-3 at 256 azimuths), and each
// reference's seam: |x| = |z| (hughes-moller), two smallest |components|
// equal (stark), near -z (frisvad, continuous), with random tangents.
std::vector<FrameSet> stress_frame_sets(std::uint32_t seed);

// Bad input and its neighbours: every combination of awkward normals and
// tangents (zero, +-0, NaN, +-inf, huge, denormal, the poles, parallel and
// antiparallel tangents) with awkward w (+-1, +-0, NaN, 2, -0.5, -inf).
FrameInputs bad_input_frames();

// The round trip's errors over a set, in degrees, computed in double against
// the input frame made orthonormal (n normalised, t by Gram-Schmidt).
struct PackStats {
    std::size_t frames = 0;
    double normal_rms = 0, normal_max = 0;     // angle between n and its decoding
    double tangent_rms = 0, tangent_max = 0;   // angle between t and its decoding
    double rotation_rms = 0, rotation_max = 0; // rotation taking (t, b, n) to the decoded frame
    std::size_t over_one_degree = 0;           // frames rotated by more than 1 degree
    std::size_t handedness_errors = 0;         // decoded w of the wrong sign
    // Frames whose tangent comes back more than 1 degree off when the encoder
    // builds the reference from the exact normal instead of the decoded one.
    std::size_t naive_failures = 0;
    // Frames whose decoded tangent moves by more than 1 degree when the
    // decoded normal's components are each moved by up to perturbation_ulp
    // (every sign pattern): what a conforming driver's sqrt and division may
    // do, whether it contracts multiply-adds or not.
    std::size_t perturbed_flips = 0;
    // The same with each component moved by up to perturbation_ulp * 2^-24
    // (absolute): what a decoder of its own that forms z = 1 - |x| - |y| in
    // float (Cigolle et al.'s listing) may do, so z = 0 may come out +-tiny.
    std::size_t perturbed_flips_absolute = 0;
};

// The relative perturbation of the decoded normal's components: Vulkan's
// bounds for sqrt (inherited from 1 / inversesqrt: 2 ULP and 2.5 ULP) and for
// the division by it (2.5 ULP) add to 7 ULP; 8 is used.
inline constexpr double perturbation_ulp = 8.0;

PackStats measure_pack(Method reference, TangentBits bits, const FrameInputs& frames);

// `onb pack`'s account of what it packed, chunk by chunk: the frames that got
// a stand-in (a zero or non-finite normal, a zero, non-finite or parallel
// tangent), and measure_pack()'s errors over the others (a stand-in's input
// has no orthonormal frame to measure against).
struct PackReport {
    PackStats stats;
    std::uint64_t seen = 0, replaced = 0, first_replaced = 0; // 1-based index of the first
    void add(Method reference, TangentBits bits, const FrameInputs& chunk);
};
// The error table `onb pack` prints: RMS and max in degrees, flips, stand-ins.
void print_pack_report(std::ostream& out, const PackReport& r);

// The rotation angle (radians) between two frames given as (t, b, n).
double rotation_angle(const glm::dvec3 (&a)[3], const glm::dvec3 (&b)[3]);

// The bit split of the word of `onb pack --layout BITS` (32 or 64), and its name
// ("10:10:11:1").
TangentBits tangent_bits(int bits);
std::string tangent_bits_name(int bits);

// `onb pack-accuracy`: measure_pack() over the random set and the stress
// sets for every layout and reference, optionally the peers over the random
// set, and the exhaustive decode on the device.
struct PackAccuracyOptions {
    std::size_t samples = 1000000; // random frames per layout and reference
    std::uint32_t seed = 1;
    std::vector<int> layouts{32, 64};
    std::vector<Method> references{all_methods.begin(), all_methods.end()};
    bool peers = false;
};

struct PackRow {
    int bits = 32;
    Method reference{};
    std::string set;
    PackStats stats;
};

// One reference's decode of every stride-th 32-bit word.
struct DecodeRow {
    Method reference{};
    gpu::UnpackAllResult result;
    bool pass = false;
};

struct PackAccuracyReport {
    PackAccuracyOptions options;
    std::vector<PackRow> rows;
    std::vector<PeerStats> peers; // with options.peers
    bool exhaustive = false;      // run_exhaustive_decode() ran
    std::uint32_t stride = 1;
    std::string device; // the device's name, when exhaustive
    std::vector<DecodeRow> decodes;
};

// The rows (and the peers), each printed to `out` as it ends.
PackAccuracyReport run_pack_accuracy(const PackAccuracyOptions& options, std::ostream& out);

// Every 32-bit word (or every stride-th) decoded on the device for each of
// the report's references, each line printed to `out` as it ends (minutes
// per reference on lavapipe).
void run_exhaustive_decode(gpu::TangentRunner& runner, const std::string& device_name, std::uint32_t stride,
                           PackAccuracyReport& report, std::ostream& out);

// The same decode by the C++ twin on `threads` CPU threads, with the
// kernel's measure (onb_unpack_all.comp): every 32-bit word in about a minute
// on two cores, where the device has no say.
gpu::UnpackAllResult unpack_all_on_cpu(Method reference, std::uint32_t stride, unsigned threads);

// The exhaustive pass rule: no word decodes to a non-finite frame or to
// w != +-1, and none deviates from orthonormal by more than 1e-5 (float's
// rounding is ~6e-7 here; a broken reference is far above).
bool decode_pass(const gpu::UnpackAllResult& r);
// False when a decode failed (the rows have no pass rule: they are figures).
bool pack_accuracy_pass(const PackAccuracyReport& report);

std::string pack_accuracy_json(const PackAccuracyReport& report);

} // namespace onb::study
