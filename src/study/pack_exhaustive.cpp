// pack_exhaustive.cpp — every 32-bit packed word decoded by the C++ twin
// (study::unpack_all_on_cpu), beside the device's onb_unpack_all.comp.
#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "study/pack_accuracy.hpp"

namespace onb::study {

namespace {

bool finite3(const glm::vec3& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// onb_unpack_all.comp's fold over words first + k * stride, k = part, part +
// parts, ... (mod 2^32), for one thread.
gpu::UnpackAllResult unpack_part(Method m, std::uint32_t stride, std::uint64_t count, unsigned part, unsigned parts)
{
    gpu::UnpackAllResult r;
    for (std::uint64_t k = part; k < count; k += parts) {
        const TangentFrame f = unpack_tangent_frame(m, tangent_bits32, std::uint32_t(k * stride));
        const glm::vec3 b = f.w * glm::cross(f.n, f.t);
        r.words++;
        if (f.w != 1.0f && f.w != -1.0f) r.bad_handedness++;
        if (!finite3(f.n) || !finite3(f.t) || !finite3(b)) {
            r.nonfinite++;
            continue;
        }
        const float d = std::max({std::abs(glm::dot(f.n, f.n) - 1.0f), std::abs(glm::dot(f.t, f.t) - 1.0f),
                                  std::abs(glm::dot(b, b) - 1.0f), std::abs(glm::dot(f.n, f.t)),
                                  std::abs(glm::dot(f.n, b)), std::abs(glm::dot(f.t, b))});
        r.largest_deviation = std::max(r.largest_deviation, d);
    }
    return r;
}

} // namespace

gpu::UnpackAllResult unpack_all_on_cpu(Method reference, std::uint32_t stride, unsigned threads)
{
    const std::uint64_t count = ((std::uint64_t(1) << 32) + stride - 1) / stride;
    std::vector<gpu::UnpackAllResult> parts(std::max(1u, threads));
    std::vector<std::thread> pool;
    for (unsigned i = 0; i < parts.size(); ++i)
        pool.emplace_back([&, i] { parts[i] = unpack_part(reference, stride, count, i, unsigned(parts.size())); });
    for (auto& t : pool) t.join();
    gpu::UnpackAllResult all;
    for (const auto& p : parts) {
        all.words += p.words;
        all.nonfinite += p.nonfinite;
        all.bad_handedness += p.bad_handedness;
        all.largest_deviation = std::max(all.largest_deviation, p.largest_deviation);
    }
    return all;
}

} // namespace onb::study
