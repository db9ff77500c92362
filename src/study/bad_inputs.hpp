// bad_inputs.hpp — `onb bad-inputs`: what each method returns for zero, non-unit, denormal
// and non-finite input, on the device and on the CPU (docs/bad-inputs.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gpu/device.hpp"
#include "gpu/frames_kernel.hpp"
#include "onb/onb.hpp"
#include "vectors/sets.hpp"

namespace onb::study {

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
    double max_error = 0; // orthonormality of (n/|n|, b1, b2), or of (b1, b2) where n/|n| is undefined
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
    Basis<float> first_frame{}; // the device's frame of the class's first input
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
    // The device flushes denormal operands and results, so the CPU reference
    // it is compared with does too (x86's FTZ and DAZ modes).
    bool cpu_flushed = false;
    bool pass = false;
};

BadInputReport run_bad_inputs(gpu::FramesKernel& runner, gpu::Device& device, const std::vector<Method>& methods,
                              std::size_t random_unit_count = std::size_t(1) << 20);

std::string bad_inputs_json(const gpu::DeviceInfo& info, const BadInputReport& report);
std::string bad_inputs_markdown(const gpu::DeviceInfo& info, const BadInputReport& report);
void print_bad_inputs(std::ostream& out, const BadInputReport& report);

} // namespace onb::study
