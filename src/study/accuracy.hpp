// accuracy.hpp — `onb accuracy`: the paper's error columns (Table 1) over N
// random unit vectors per method, generated, built, scored and reduced on the
// device; a subsample is recomputed on the CPU and must agree.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gpu/device.hpp"
#include "onb/method.hpp"
#include "vectors/random.hpp"

namespace onb::study {

enum class Reduction {
    automatic, // on the device where shaderFloat64 exists, else on the CPU
    device,    // fused kernel with double-precision scoring (needs shaderFloat64)
    cpu,       // vectors made on the CPU, frames on the device, scored on the CPU
};

struct AccuracyOptions {
    std::uint64_t samples = 1000000000;
    std::uint32_t seed = 1;
    Generator generator = Generator::double_rounded;
    std::vector<Method> methods{paper_methods.begin(), paper_methods.end()};
    Reduction reduction = Reduction::automatic;
    // Called with the fraction done (0..1) after each batch.
    std::function<void(double)> progress;
    // Set (by a signal handler) to stop between batches.
    const std::atomic<bool>* stop = nullptr;
    // On exact CPU drivers the fused kernel takes shortcuts (EXACT_DRIVER in
    // onb_accuracy.comp) that give the same figures, bit for bit; a test turns
    // them off to check it, which also runs the GPUs' code on lavapipe.
    bool exact_driver_shortcuts = true;
};

struct MethodAccuracy {
    Method method{};
    std::uint64_t samples = 0;
    double rms = 0;
    double max_error = 0;
    std::uint64_t worst_index = 0;
    glm::vec3 worst_input{0.0f};
    std::uint64_t negative_det = 0;
    std::uint64_t nonfinite = 0;
    std::uint64_t verified = 0; // samples recomputed on the CPU (all agreed)
    double seconds = 0;         // wall time for this method (for the whole pass when one_pass)
};

struct AccuracyResult {
    std::string device;
    Reduction reduction = Reduction::device; // the one used
    std::vector<MethodAccuracy> methods;
    bool interrupted = false;
    bool one_pass = false; // all methods scored in one pass over the samples (device reduction)
};

// Throws gpu::Error when a recomputed sample disagrees with the device.
AccuracyResult run_accuracy(gpu::Device& device, const AccuracyOptions& options);

std::string to_json(const AccuracyResult& r, const AccuracyOptions& options);

} // namespace onb::study
