#include "study/float_ops.hpp"

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "gpu/kernels.hpp"
#include "study/stability_common.hpp"

namespace onb::study {

std::vector<FloatOps> float_ops_on_device(gpu::Device& device, const std::vector<std::pair<float, float>>& pairs)
{
    if (pairs.empty()) return {};
    constexpr std::uint32_t local = 64;
    const gpu::SpecConstant constants[] = {{0, local}};
    const gpu::StabArithKernel kernel(device, constants);
    std::vector<float> in;
    for (const auto& [a, b] : pairs) {
        in.push_back(a);
        in.push_back(b);
    }
    auto in_buf = device.make_buffer(in.size() * 4);
    auto out_buf = device.make_buffer(pairs.size() * 5 * 4);
    in_buf->write(in.data(), in.size() * 4);
    std::vector<std::uint32_t> out(pairs.size() * 5, gpu::poison_word);
    out_buf->write(out.data(), out.size() * 4);
    const auto groups = std::uint32_t((pairs.size() + local - 1) / local);
    const gpu::Dispatch d = kernel.dispatch({in_buf.get(), out_buf.get()}, {std::uint32_t(pairs.size())}, groups);
    device.run({&d, 1});
    out_buf->read(out.data(), out.size() * 4);
    std::vector<FloatOps> r(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const std::uint32_t* w = &out[5 * i];
        for (int k = 0; k < 5; ++k)
            if (w[k] == gpu::poison_word)
                throw gpu::Error("device left arithmetic result " + std::to_string(i) + " unwritten");
        r[i] = {from_bits(w[0]), from_bits(w[1]), from_bits(w[2]), from_bits(w[3]), from_bits(w[4])};
    }
    return r;
}

std::vector<FloatOps> float_ops_on_cpu(const std::vector<std::pair<float, float>>& pairs)
{
    std::vector<FloatOps> r;
    for (const auto& [a, b] : pairs) {
        const float s = a + b;
        r.push_back({a * b, s, a / b, 1.0f / s, a});
    }
    return r;
}

} // namespace onb::study
