// bench_alu.cpp — `onb bench`'s ALU-bound section: normals made in
// registers, frames folded into one vec4 per invocation
// (shaders/kernels/onb_bench_alu.comp); each method's net cost is its paired
// (same round) difference to the null kernel.
#include <algorithm>

#include "gpu/kernels.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"

namespace onb::study {

namespace {

using Rounds = std::vector<std::vector<double>>; // [kernel][round] ns; kernel 0 is the null kernel

double net_of(const Rounds& ns, Method m, std::size_t r)
{
    const auto k = std::size_t(std::find(all_methods.begin(), all_methods.end(), m) - all_methods.begin());
    return ns[k + 1][r] - ns[0][r];
}

// Rounds [b0, b0 + block) of each block of `block` rounds (one block when
// there are fewer than 20 rounds).
std::size_t block_of(std::size_t rounds)
{
    return rounds < 20 ? rounds : 10;
}

// The median net of method m per block: all must be positive (a method does
// the null kernel's work and more), else the figure is noise.
std::vector<double> net_by_block(const Rounds& ns, Method m)
{
    const std::size_t rounds = ns[0].size(), block = block_of(rounds);
    std::vector<double> medians;
    for (std::size_t b0 = 0; b0 + block <= rounds; b0 += block) {
        std::vector<double> n;
        for (std::size_t r = b0; r < b0 + block; ++r) n.push_back(net_of(ns, m, r));
        medians.push_back(stats(n).median);
    }
    return medians;
}

// How far a ratio of medians moves within this run: the ratio num/den per
// block of 10 rounds.
json ratio_by_block(const Rounds& ns, Method num, Method den)
{
    const auto a = net_by_block(ns, num), b = net_by_block(ns, den);
    std::vector<double> ratios;
    for (std::size_t i = 0; i < a.size(); ++i) ratios.push_back(a[i] / b[i]);
    const Stats st = stats(ratios);
    return json{{"median", st.median},
                {"min", st.min},
                {"max", st.max},
                {"blocks", ratios.size()},
                {"rounds_per_block", block_of(ns[0].size())}};
}

// The methods built with ONB_ALLOW_CONTRACTION (kernels 8..14): their net
// and the ratio of the precise net to it, per block of rounds.
json contracted_json(const Rounds& ns, double frames)
{
    json c;
    c["what"] = "onb.glsl included with ONB_ALLOW_CONTRACTION: no NoContraction, so the driver may fuse";
    for (std::size_t m = 0; m < all_methods.size(); ++m) {
        const std::size_t k = 1 + all_methods.size() + m;
        std::vector<double> net, ratio;
        for (std::size_t r = 0; r < ns[0].size(); ++r) net.push_back(ns[k][r] - ns[0][r]);
        const auto precise = net_by_block(ns, all_methods[m]);
        Rounds pair{ns[0], ns[k]};
        const auto loose = net_by_block(pair, all_methods[0]); // kernel 1 of the pair: the contracted one
        for (std::size_t b = 0; b < precise.size(); ++b) ratio.push_back(precise[b] / loose[b]);
        const Stats n = stats(net), q = stats(ratio);
        c[std::string(name(all_methods[m]))] = {
            {"net_ns_per_frame", n.median / frames},
            {"net_min", n.min / frames},
            {"net_max", n.max / frames},
            {"precise_over_contracted",
             {{"median", q.median}, {"min", q.min}, {"max", q.max}, {"blocks", ratio.size()}}}};
    }
    return c;
}

} // namespace

json alu_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps)
{
    const std::uint32_t iters = 64, alu_local = 64;
    // Quick: 2^18 invocations, ~10 ms a kernel, so a busy machine's hiccups
    // average out within a dispatch (at load 9-11 on 2 cores, 2 quick runs
    // in 5 at 2^14 had a block whose net was below zero, 2 in 10 at 2^16).
    const std::size_t invocations = quick ? (std::size_t(1) << 18) : (std::size_t(1) << 19);
    const double frames = double(invocations) * iters;
    auto sums = device.make_buffer(invocations * 16);
    std::vector<gpu::BenchAluKernel> kernels;
    std::vector<std::vector<gpu::Dispatch>> ks;
    // The null kernel, the methods, then the methods without `precise`
    // (ONB_ALLOW_CONTRACTION), all interleaved in each round.
    for (const bool contracted : {false, true})
        for (int m = contracted ? 0 : -1; m < int(all_methods.size()); ++m) {
            const gpu::SpecConstant c[] = {
                {0, alu_local}, {1, std::uint32_t(std::max(m, 0))}, {2, std::uint32_t(m < 0)}, {3, iters}};
            kernels.emplace_back(device, c, contracted);
            ks.push_back({kernels.back().dispatch({sums.get()}, {seed}, std::uint32_t(invocations / alu_local))});
        }
    // The nets are a few tenths of a ns over a null kernel that costs more:
    // 4x the rounds (40 by default) to bring their medians out of the noise,
    // which costs seconds.
    // Quick runs take 20 (two blocks, milliseconds each): fewer let load
    // push a block's net below zero, which the bench refuses.
    const int alu_rounds = quick ? std::max(reps, 20) : 4 * std::max(reps, 10);
    const Rounds ns = timer.interleaved(ks, alu_rounds);
    json a;
    a["clock"] = timer.clock_json();
    // Per frame of the null kernel: the rotation (9 mul, 6 add) and the
    // accumulation (6 add); lavapipe fuses none of them. The floor of
    // bench_machine.cpp divides it by the CPU's peak.
    a["null_flops_per_frame"] = 21;
    a["iters_per_invocation"] = iters;
    a["frames_per_dispatch"] = frames;
    a["rounds"] = alu_rounds;
    const Stats null_s = stats(ns[0]);
    a["null"] = {{"ns_per_frame", null_s.median / frames}, {"min", null_s.min / frames}, {"max", null_s.max / frames}};
    for (std::size_t m = 0; m < all_methods.size(); ++m) {
        std::vector<double> net;
        for (std::size_t r = 0; r < ns[0].size(); ++r) net.push_back(ns[m + 1][r] - ns[0][r]);
        const Stats n = stats(net), g = stats(ns[m + 1]);
        a[std::string(name(all_methods[m]))] = {{"net_ns_per_frame", n.median / frames},
                                                {"net_min", n.min / frames},
                                                {"net_max", n.max / frames},
                                                {"ns_per_frame", g.median / frames}};
        auto blocks = net_by_block(ns, all_methods[m]);
        for (double& b : blocks) b /= frames;
        a[std::string(name(all_methods[m]))]["net_by_block"] = blocks;
    }
    a["contracted"] = contracted_json(ns, frames);
    a["net_ratio_by_block"] = {{"continuous/branchless", ratio_by_block(ns, Method::continuous, Method::branchless)},
                               {"branchless/frisvad", ratio_by_block(ns, Method::branchless, Method::frisvad)}};
    return a;
}

} // namespace onb::study
