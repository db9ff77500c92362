// check.hpp — `onb check`: every method over every built-in set on the
// device, compared with the CPU reference (study/compare.hpp) and scored
// with footnote 1.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "onb/metrics.hpp"
#include "gpu/frames_kernel.hpp"
#include "study/compare.hpp"

namespace onb::study {

struct CheckRow {
    gpu::Language language; // of the kernel that computed the frames
    Method method;
    std::string set;
    Agreement agreement;
    ErrorStats device_errors;
    bool pass = false;
};

struct CheckOptions {
    std::size_t uniform_count = std::size_t(1) << 20;
    std::uint32_t seed = 1;
    std::vector<Method> methods{all_methods.begin(), all_methods.end()};
};

std::vector<CheckRow> run_check(gpu::FramesKernel& runner, const gpu::DeviceInfo& info, const CheckOptions& options);
void print_check(std::ostream& out, const gpu::DeviceInfo& info, ToleranceMode mode, const std::vector<CheckRow>& rows);
// onb check's last line and exit status: 1 (README: "the device disagreed
// with the reference") when a row failed or the validation layer sent
// messages (then their count is the line), else 0.
int print_verdict(std::ostream& out, const std::vector<CheckRow>& rows, std::uint64_t validation_messages);

} // namespace onb::study
