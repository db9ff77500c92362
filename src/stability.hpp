// stability.hpp — where each method fails, measured on the device and
// cross-checked on the CPU: precision over the paper's Figure 1 disc (and the
// data of its Figure 2), seams (how far the frame turns between neighbouring
// normals) and what bad inputs return. docs/stability.md explains the
// measures; `onb disc`, `onb seams` and `onb bad-inputs` print and write them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "check.hpp"
#include "device.hpp"
#include "onb/metrics.hpp"
#include "runner.hpp"

namespace onb::stability {

// ---- Single-precision arithmetic on the device (shaders/onb_stab_arith.comp).

struct ArithResult {
    float product, sum, quotient, reciprocal_of_sum, copy; // a*b, a+b, a/b, 1/(a+b), a
};
// One result per (a, b) pair, computed on the device.
std::vector<ArithResult> device_arith(gpu::Device& device, const std::vector<std::pair<float, float>>& pairs);
// The same on the CPU (no flush-to-zero: x86-64's default MXCSR).
std::vector<ArithResult> cpu_arith(const std::vector<std::pair<float, float>>& pairs);

// ---- Figure 1: the footnote-1 error over the disc of (x, y, -sqrt(1 - x^2 - y^2)).

struct DiscMethod {
    Method method;
    // side * side, row-major from the top (y = +1) as disc_grid(): the
    // per-frame error of the device's frame; NaN outside the disc, +inf for a
    // frame with a non-finite component.
    std::vector<float> error;
    ErrorStats stats;    // device frames over the disc
    Agreement agreement; // device against the CPU reference
    bool must_be_bit_exact = false;
    bool pass = false;
};

struct DiscReport {
    std::size_t side = 0;
    std::vector<DiscMethod> methods;
};

DiscReport run_disc(FrameRunner& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                    std::size_t side);

// ---- Figure 2: 1/(1 + z) near z = -1 in float (on the device) and double.

struct Figure2 {
    std::vector<double> z;           // the exact abscissa, in double
    std::vector<float> single;       // 1 / (1 + float(z)), device
    std::vector<double> dbl;         // 1 / (1 + z) in double
    std::vector<double> ratio;       // dbl / single
    std::uint64_t max_ulp = 0;       // the device's floats against the CPU's
    std::uint64_t allowed_ulp = 0;   // 0 on lavapipe (IEEE division); 3 elsewhere (Vulkan: 2.5 ULP)
    bool device_matches_cpu = false; // max_ulp <= allowed_ulp
};

// `points` values of z evenly spaced over [-1 + 3e-8, -1 + 5e-7] (the paper's range).
Figure2 run_figure2(gpu::Device& device, std::size_t points);

// ---- Seams: the rotation between the frames at n and at neighbours n' at angle delta.

struct SeamOptions {
    double delta = 1e-3;        // angle(n, n'), radians
    std::size_t width = 720;    // longitudes, cell centres
    std::size_t height = 361;   // latitudes from -90 to +90 degrees inclusive (odd: the equator is a row)
    double cap_degrees = 5.0;   // radius of the cap or band left out around singular points and seams
};

// Where a method's frame field is singular or jumps.
enum class Singularity {
    none_equator_seam,  // branchless, revised: smooth on each hemisphere, jumps at z = 0
    south_pole,         // frisvad, frisvad-max, continuous: one singular point at -z
    planes_x_eq_z,      // hughes-moller: jumps where |x| = |z|
    smallest_component, // stark: jumps where the two smallest |components| tie
};
Singularity singularity(Method m);
std::string describe(Singularity s);

struct SeamMethod {
    Method method;
    // height * width, row 0 = latitude -90: the largest turn (radians) from n
    // to any of its four neighbours (delta north, south, east, west).
    std::vector<float> turn;
    // height * width: the largest turn (radians) to the adjacent grid cells
    // east and north, which shows every seam as a line, while `turn` shows
    // only the cells within delta of one.
    std::vector<float> adjacent_turn;
    double max_turn = 0;
    glm::dvec3 max_turn_at{0};
    double max_outside_cap = 0; // leaving out the cap around a singular point (south_pole only)
    glm::dvec3 max_outside_cap_at{0};
    double max_off_seams = 0;   // leaving out caps and seam bands too
    glm::dvec3 max_off_seams_at{0};
    // Off caps and seam bands: the largest turn / (delta x the field's
    // largest turn rate there), <= 1 where the field is smooth (for the
    // south_pole methods the rate is 1 / sin((eps - delta) / 2), eps = angle
    // from -z; see smooth_rate in stability.cpp).
    double smooth_law_ratio = 0;
    // none_equator_seam methods: on the equator row, the largest
    // |turn to the southern neighbour - acos(-cos 2 phi)| (radians).
    double equator_law_error = 0;
    double equator_max_turn = 0;      // the largest turn across the equator
    Agreement agreement;              // device frames against the CPU reference
    bool must_be_bit_exact = false;
    bool pass = false;                // agreement and, where it applies, the law
};

struct SeamReport {
    SeamOptions options;
    std::vector<SeamMethod> methods;
    // The bounds the pass flags use (docs/stability.md derives them).
    double equator_law_tolerance = 0;
    double smooth_law_tolerance = 0; // relative
};

// The rotation angle of R = F(n') F(n)^T, F = [b1 b2 n] in double from the
// float frames: 2 asin(|F' - F| / sqrt 8), equal to acos((tr R - 1) / 2) for
// orthonormal frames but without its cancellation at small angles.
double turn_angle(const glm::vec3& n, const Basis<float>& f, const glm::vec3& n2, const Basis<float>& f2);

SeamReport run_seams(FrameRunner& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                     const SeamOptions& options);

// ---- Bad inputs.

struct InputClass {
    std::string name, description;
    Normals normals;
    bool finite_unit = false; // every input is a finite unit vector: frames must be finite
};
std::vector<InputClass> bad_input_classes();

struct BadInputRow {
    std::string input_class;
    Method method;
    std::size_t count = 0, finite_frames = 0;
    double max_error = 0;  // orthonormality of (n/|n|, b1, b2), or of (b1, b2) where n/|n| is undefined
    std::size_t right_handed = 0, left_handed = 0, degenerate = 0, undefined_handedness = 0;
    std::size_t differing_bits = 0;   // components whose bits differ between device and CPU
    std::size_t nan_payload_only = 0; // of those, NaN on both sides (sign or payload bits differ)
    std::size_t nan_sign_only = 0;    // of those, only the sign bit differs
    std::size_t beyond_tolerance = 0; // frames outside the Vulkan bound (check.hpp compare())
    // Where the device must equal the CPU: bit for bit (NaN bits aside) on
    // lavapipe for the exact methods; within the Vulkan bound elsewhere, and
    // only for finite inputs, as Vulkan promises nothing for Inf and NaN.
    bool agrees = true;
    bool finite_unit = false;
    Basis<float> first_frame{};       // the device's frame of the class's first input
    glm::vec3 first_input{0};
};

struct DenormalBehaviour {
    bool inputs_preserved = false;  // a denormal times 1 stays that denormal
    bool results_preserved = false; // normal * normal = denormal is kept
    bool sums_preserved = false;    // normal - normal = denormal is kept
    bool copies_preserved = false;  // a denormal loaded and stored unchanged
    bool matches_cpu = false;       // every probe bit for bit as the CPU
    std::string summary() const;
};
DenormalBehaviour probe_denormals(gpu::Device& device);

struct BadInputReport {
    std::vector<BadInputRow> rows;
    DenormalBehaviour denormals;
    std::size_t unit_inputs_checked = 0;   // random unit inputs checked for finiteness
    std::size_t unit_nonfinite_frames = 0; // frames with a non-finite component among them
    bool device_matches_cpu = true;        // every row, NaN payloads aside
    bool pass = false;
};

BadInputReport run_bad_inputs(FrameRunner& runner, gpu::Device& device, const std::vector<Method>& methods,
                              std::size_t random_unit_count = std::size_t(1) << 20);

// ---- Output.

std::string disc_json(const gpu::DeviceInfo& info, const DiscReport& disc, const Figure2& fig2);
std::string seams_json(const gpu::DeviceInfo& info, const SeamReport& seams);
std::string bad_inputs_json(const gpu::DeviceInfo& info, const BadInputReport& report);
std::string bad_inputs_markdown(const gpu::DeviceInfo& info, const BadInputReport& report);
// A NumPy .npy (version 1.0) file of little-endian float32 with this shape.
std::string npy_float32(const std::vector<std::size_t>& shape, const std::vector<float>& values);

void print_disc(std::ostream& out, const DiscReport& disc, const Figure2& fig2);
void print_seams(std::ostream& out, const SeamReport& seams);
void print_bad_inputs(std::ostream& out, const BadInputReport& report);

} // namespace onb::stability
