// bench_bda.cpp — `onb bench`'s streaming_bda row (issue 13, item 3): the
// packed4 copy and branchless kernels with storage reached through buffer
// device addresses (shaders/kernels/onb_bench_bda.comp) instead of
// descriptors, timed interleaved with the descriptor kernels on the same
// buffers, and checked bit for bit against them first.
#include <algorithm>
#include <cstring>

#include "gpu/frames_kernel.hpp"
#include "gpu/kernels.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"

namespace onb::study {

namespace {

gpu::BenchBdaKernel bda_kernel(gpu::Device& device, int method, std::uint32_t local)
{
    const gpu::SpecConstant c[] = {{0, local}, {1, std::uint32_t(std::max(method, 0))}, {3, std::uint32_t(method < 0)}};
    return gpu::BenchBdaKernel(device, c);
}

// The rig's packed4 dispatches, each chunk's buffers passed as addresses.
std::vector<gpu::Dispatch> by_address(const std::vector<gpu::Dispatch>& ds, const gpu::BenchBdaKernel& k)
{
    std::vector<gpu::Dispatch> out;
    for (const auto& d : ds) {
        const std::uint64_t src = d.buffers[0]->device_address(), dst = d.buffers[1]->device_address();
        out.push_back(k.dispatch({},
                                 {d.push[0], d.push[1], std::uint32_t(src), std::uint32_t(src >> 32),
                                  std::uint32_t(dst), std::uint32_t(dst >> 32)},
                                 d.groups));
    }
    return out;
}

// Runs `ds` on a poisoned first output chunk and returns its words.
std::vector<std::uint32_t> first_chunk(gpu::Device& device, gpu::Buffer& out, std::size_t words,
                                       const std::vector<gpu::Dispatch>& ds)
{
    const std::vector<std::uint32_t> poison(out.size() / 4, gpu::poison_word);
    out.write(poison.data(), poison.size() * 4);
    device.run(ds, false);
    std::vector<std::uint32_t> got(words);
    out.read(got.data(), words * 4);
    return got;
}

// The BDA kernel's first chunk against the descriptor kernel's (itself
// checked against the GLM reference by StreamRig::verify), bit for bit; the
// copy also against its input.
json verify_bda(gpu::Device& device, StreamRig& rig, int m, std::uint32_t local, const gpu::BenchBdaKernel& k,
                std::ostream& log)
{
    const auto ref_ds = rig.all(BufferLayout::packed4, m, local);
    gpu::Buffer& out = *ref_ds.front().buffers[1];
    const std::size_t n = rig.chunk(), words = 6 * n;
    const auto ref = first_chunk(device, out, words, ref_ds);
    const auto got = first_chunk(device, out, words, by_address(ref_ds, k));
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) {
        bool same = std::memcmp(&got[6 * i], &ref[6 * i], 24) == 0;
        if (m < 0)
            for (std::size_t c = 0; c < 6; ++c) same &= std::memcmp(&got[6 * i + c], &rig.normals()[i][c % 3], 4) == 0;
        bad += !same;
    }
    const std::string what = m < 0 ? std::string("copy") : std::string(name(Method(m)));
    if (bad) log << "warning: bda " << what << ": " << bad << " of " << n << " frames differ from packed4's\n";
    return {{"checked", n}, {"differing", bad}, {"bit_exact", true}, {"against", "packed4 descriptor kernel"}};
}

} // namespace

// Copy and branchless, descriptors and addresses, interleaved A B C D in each
// round on the same buffers, so load that changes over time hits all alike.
json bda_section(gpu::Device& device, StreamRig& rig, Timer& timer, Shape shape, int reps, const json& memcpy,
                 json& verified, std::ostream& log)
{
    json s = {{"layout", "packed4"}, {"local_size", shape.local}, {"addressing", "GL_EXT_buffer_reference"}};
    s["supported"] = device.info().buffer_device_address;
    if (!device.info().buffer_device_address) {
        s["why"] = "the device has no bufferDeviceAddress";
        return s;
    }
    log << "streaming through buffer device addresses\n" << std::flush;
    const int branchless = int(Method::branchless);
    const auto copy_k = bda_kernel(device, -1, shape.local), frame_k = bda_kernel(device, branchless, shape.local);
    const std::string at = "bda/packed4/" + std::to_string(shape.local) + "/";
    verified[at + "copy"] = verify_bda(device, rig, -1, shape.local, copy_k, log);
    verified[at + "branchless"] = verify_bda(device, rig, branchless, shape.local, frame_k, log);

    const auto copy_d = rig.all(BufferLayout::packed4, -1, shape.local);
    const auto frame_d = rig.all(BufferLayout::packed4, branchless, shape.local);
    const auto ns =
        timer.interleaved({copy_d, by_address(copy_d, copy_k), frame_d, by_address(frame_d, frame_k)}, reps);
    s["clock"] = timer.clock_json();
    const std::size_t bpf = in_bytes(BufferLayout::packed4) + out_bytes(BufferLayout::packed4);
    s["bytes_per_frame"] = bpf;
    s["packed4_copy"] = frame_json(ns[0], rig.count(), bpf);
    s["copy"] = frame_json(ns[1], rig.count(), bpf);
    s["packed4_branchless"] = frame_json(ns[2], rig.count(), bpf);
    s["branchless"] = frame_json(ns[3], rig.count(), bpf);
    const auto med = [](const std::vector<double>& v) { return stats(v).median; };
    // > 1: addresses are faster. Per-round ratios too, since rounds share load.
    std::vector<double> copy_r, frame_r;
    for (std::size_t r = 0; r < ns[0].size(); ++r) {
        copy_r.push_back(ns[0][r] / ns[1][r]);
        frame_r.push_back(ns[2][r] / ns[3][r]);
    }
    const Stats cr = stats(copy_r), fr = stats(frame_r);
    s["copy_speedup_over_packed4"] = {
        {"median", cr.median}, {"min", cr.min}, {"max", cr.max}, {"of_medians", med(ns[0]) / med(ns[1])}};
    s["branchless_speedup_over_packed4"] = {
        {"median", fr.median}, {"min", fr.min}, {"max", fr.max}, {"of_medians", med(ns[2]) / med(ns[3])}};
    const double mem = memcpy["all_threads"]["gb_per_s"].get<double>();
    s["copy_vs_memcpy_all_threads"] = s["copy"]["gb_per_s"].get<double>() / mem;
    s["packed4_copy_vs_memcpy_all_threads"] = s["packed4_copy"]["gb_per_s"].get<double>() / mem;
    return s;
}

} // namespace onb::study
