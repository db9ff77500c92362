// bench_alu.cpp — `onb bench`'s ALU-bound section: normals made in
// registers, frames folded into one vec4 per invocation
// (shaders/kernels/onb_bench_alu.comp); each method's net cost is its paired
// (same round) difference to the null kernel.
#include <algorithm>

#include "gpu/spirv.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"

namespace onb::bench {

namespace {

using Rounds = std::vector<std::vector<double>>; // [kernel][round] ns; kernel 0 is the null kernel

double net_of(const Rounds& ns, Method m, std::size_t r)
{
    const auto k = std::size_t(std::find(all_methods.begin(), all_methods.end(), m) - all_methods.begin());
    return ns[k + 1][r] - ns[0][r];
}

// How far a ratio of medians moves within this run: the ratio num/den per
// block of 10 rounds (one block when there are fewer than 20).
json ratio_by_block(const Rounds& ns, Method num, Method den)
{
    const std::size_t rounds = ns[0].size(), block = rounds < 20 ? rounds : 10;
    std::vector<double> ratios;
    for (std::size_t b0 = 0; b0 + block <= rounds; b0 += block) {
        std::vector<double> n1, n2;
        for (std::size_t r = b0; r < b0 + block; ++r) {
            n1.push_back(net_of(ns, num, r));
            n2.push_back(net_of(ns, den, r));
        }
        ratios.push_back(stats(n1).median / stats(n2).median);
    }
    const Stats st = stats(ratios);
    return json{{"median", st.median}, {"min", st.min}, {"max", st.max}, {"blocks", ratios.size()},
                {"rounds_per_block", block}};
}

} // namespace

json alu_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps)
{
    const std::uint32_t iters = 64, alu_local = 64;
    const std::size_t invocations = quick ? (std::size_t(1) << 14) : (std::size_t(1) << 19);
    const double frames = double(invocations) * iters;
    auto sums = device.make_buffer(invocations * 16);
    std::vector<std::unique_ptr<gpu::Kernel>> kernels;
    std::vector<std::vector<gpu::Dispatch>> ks;
    for (int m = -1; m < int(all_methods.size()); ++m) {
        const gpu::SpecConstant c[] = {
            {0, alu_local}, {1, std::uint32_t(std::max(m, 0))}, {2, std::uint32_t(m < 0)}, {3, iters}};
        kernels.push_back(device.make_kernel(spirv::onb_bench_alu_comp, 1, sizeof(std::uint32_t), c));
        ks.push_back({{kernels.back().get(), {sums.get()}, {seed}, std::uint32_t(invocations / alu_local)}});
    }
    // The nets are a few tenths of a ns over a null kernel that costs more:
    // 4x the rounds (40 by default) to bring their medians out of the noise,
    // which costs seconds.
    const int alu_rounds = quick ? reps : 4 * std::max(reps, 10);
    const Rounds ns = timer.interleaved(ks, alu_rounds);
    json a;
    a["iters_per_invocation"] = iters;
    a["frames_per_dispatch"] = frames;
    a["rounds"] = alu_rounds;
    const Stats null_s = stats(ns[0]);
    a["null"] = {{"ns_per_frame", null_s.median / frames}, {"min", null_s.min / frames},
                 {"max", null_s.max / frames}};
    for (std::size_t m = 0; m < all_methods.size(); ++m) {
        std::vector<double> net;
        for (std::size_t r = 0; r < ns[0].size(); ++r) net.push_back(ns[m + 1][r] - ns[0][r]);
        const Stats n = stats(net), g = stats(ns[m + 1]);
        a[std::string(name(all_methods[m]))] = {{"net_ns_per_frame", n.median / frames},
                                                {"net_min", n.min / frames},
                                                {"net_max", n.max / frames},
                                                {"ns_per_frame", g.median / frames}};
    }
    a["net_ratio_by_block"] = {
        {"continuous/branchless", ratio_by_block(ns, Method::continuous, Method::branchless)},
        {"branchless/frisvad", ratio_by_block(ns, Method::branchless, Method::frisvad)}};
    return a;
}

} // namespace onb::bench
