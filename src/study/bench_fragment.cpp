// bench_fragment.cpp — the full-screen fragment pass of `onb bench`'s scene
// section (bench_fragment.hpp).
#include "study/bench_fragment.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "gpu/graphics.hpp"
#include "gpu/kernels.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"

namespace onb::study {

json fragment_section(gpu::Device& device, int rounds, std::uint32_t width, std::uint32_t height)
{
    auto target = gpu::Offscreen::create(device, width, height, 1);
    // Pass 0 is the one without the frame; pass 1 + m builds method m's.
    std::vector<gpu::RenderBenchPipeline> pipelines;
    for (int m = -1; m < int(all_methods.size()); ++m) {
        const gpu::SpecConstant c[] = {{1, std::uint32_t(std::max(m, 0))}, {2, std::uint32_t(m >= 0)}};
        pipelines.emplace_back(*target, c);
    }
    const gpu::RenderBenchPush push{{1.0f / float(width), 1.0f / float(height)}};
    const std::size_t passes = pipelines.size();
    std::vector<std::vector<double>> ns(passes);
    for (int r = -1; r < rounds; ++r) { // round -1 warms up
        std::vector<gpu::Draw> draws;
        std::vector<std::size_t> order;
        for (std::size_t k = 0; k < passes; ++k) {
            const std::size_t p = (k + std::size_t(r + 1)) % passes;
            order.push_back(p);
            draws.push_back(pipelines[p].draw({}, push, 3));
        }
        const auto t = target->run(draws, true);
        if (r >= 0)
            for (std::size_t k = 0; k < passes; ++k) ns[order[k]].push_back(t[k]);
    }
    const double pixels = double(width) * height;
    const auto ms = [](const Stats& s) {
        return json{{"ms", s.median / 1e6}, {"min", s.min / 1e6}, {"max", s.max / 1e6}};
    };
    json j;
    j["width"] = width;
    j["height"] = height;
    j["rounds"] = rounds;
    j["what"] = "full-screen fragment pass, one frame per pixel from a procedural normal, against the same pass "
                "without the frame (shaders/kernels/onb_render_bench.frag)";
    const Stats null_s = stats(ns[0]);
    j["without_frame"] = ms(null_s);
    for (std::size_t m = 0; m < all_methods.size(); ++m) {
        std::vector<double> net;
        for (std::size_t r = 0; r < ns[0].size(); ++r) net.push_back(ns[m + 1][r] - ns[0][r]);
        const Stats g = stats(ns[m + 1]), n = stats(net);
        json e = ms(g);
        e["net_ns_per_pixel"] = n.median / pixels;
        e["net_min"] = n.min / pixels;
        e["net_max"] = n.max / pixels;
        e["ratio_to_without_frame"] = g.median / null_s.median;
        j[std::string(name(all_methods[m]))] = e;
    }
    return j;
}

} // namespace onb::study
