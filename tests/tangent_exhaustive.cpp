// tangent_exhaustive.cpp — every 32-bit word of the packed tangent frame
// (or every STRIDE-th) decoded by the C++ twin with the default reference,
// scored as `onb pack-accuracy --exhaustive` scores the device's decode
// (study::decode_pass). The `exhaustive` stage of tools/bootstrap.sh test
// runs it beside that command: the README's claim on both sides.
// Usage: onb_tangent_exhaustive [STRIDE]; exit 0 when every word passes.
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "study/pack_accuracy.hpp"

int main(int argc, char** argv)
{
    using namespace onb;
    const std::uint32_t stride = argc > 1 ? std::uint32_t(std::strtoul(argv[1], nullptr, 10)) : 1;
    if (stride == 0) {
        std::fprintf(stderr, "onb_tangent_exhaustive: STRIDE must be a positive integer\n");
        return 2;
    }
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    const auto start = std::chrono::steady_clock::now();
    const gpu::UnpackAllResult r = study::unpack_all_on_cpu(default_tangent_reference, stride, threads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool pass = study::decode_pass(r);
    const std::string which = stride == 1 ? "every word" : "every " + std::to_string(stride) + "th word";
    std::printf("C++ twin, %s reference: %" PRIu64 " words (%s) on %u threads in %.1f s: non-finite %" PRIu64
                ", w not +-1 %" PRIu64 ", largest deviation from orthonormal %.3e  %s\n",
                std::string(name(default_tangent_reference)).c_str(), r.words, which.c_str(), threads, seconds,
                r.nonfinite, r.bad_handedness, double(r.largest_deviation), pass ? "ok" : "FAIL");
    return pass ? 0 : 1;
}
