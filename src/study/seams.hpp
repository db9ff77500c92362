// seams.hpp — `onb seams`: how far the frame turns between neighbouring normals, per
// method, and where each method's field is singular or jumps (docs/stability.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gpu/frames_kernel.hpp"
#include "onb/onb.hpp"
#include "study/compare.hpp"

namespace onb::study {

// ---- Seams: the rotation between the frames at n and at neighbours n' at angle delta.

struct SeamOptions {
    double delta = 1e-3;      // angle(n, n'), radians
    std::size_t width = 720;  // longitudes, cell centres
    std::size_t height = 361; // latitudes from -90 to +90 degrees inclusive (odd: the equator is a row)
    double cap_degrees = 5.0; // radius of the cap or band left out around singular points and seams
};

// Where a method's frame field is singular or jumps: its row of onb::method_table.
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
    double max_off_seams = 0; // leaving out caps and seam bands too
    glm::dvec3 max_off_seams_at{0};
    // Off caps and seam bands: the largest turn / (delta x the field's
    // largest turn rate there), <= 1 where the field is smooth (for the
    // south_pole methods the rate is 1 / sin((eps - delta) / 2), eps = angle
    // from -z; see smooth_rate in stability.cpp).
    double smooth_law_ratio = 0;
    // none_equator_seam methods: on the equator row, the largest
    // |turn to the southern neighbour - acos(-cos 2 phi)| (radians).
    double equator_law_error = 0;
    double equator_max_turn = 0; // the largest turn across the equator
    Agreement agreement;         // device frames against the CPU reference
    bool must_be_bit_exact = false;
    bool pass = false; // agreement and, where it applies, the law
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

SeamReport run_seams(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
                     const SeamOptions& options);

std::string seams_json(const gpu::DeviceInfo& info, const SeamReport& seams);
void print_seams(std::ostream& out, const SeamReport& seams);

} // namespace onb::study
