// disc.hpp — `onb disc`: the footnote-1 error over the paper's Figure 1 disc, and the
// data of its Figure 2 (docs/stability.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gpu/frames_kernel.hpp"
#include "onb/metrics.hpp"
#include "study/compare.hpp"

namespace onb::study {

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

DiscReport run_disc(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const std::vector<Method>& methods,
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

std::string disc_json(const gpu::DeviceInfo& info, const DiscReport& disc, const Figure2& fig2);
void print_disc(std::ostream& out, const DiscReport& disc, const Figure2& fig2);

} // namespace onb::study
