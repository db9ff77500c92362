// bench_tangent.cpp — `onb bench`'s vertex-shaped streaming section
// (shaders/kernels/onb_bench_tangent.comp): each vertex's TBN built from a
// 32-bit packed tangent frame (4 B read, onb_unpack_tbn, one row per
// reference method) against the same TBN from a float normal, tangent and w
// (28 B read), both writing the 9 floats of the TBN (36 B). A null kernel
// reads the word and writes 36 B with no decode: a method's paired (same
// round) difference to it is the decode's net ALU cost at this traffic.
#include <algorithm>
#include <cstring>

#include "gpu/frames_kernel.hpp"
#include "gpu/kernels.hpp"
#include "onb/method.hpp"
#include "onb/tangent.hpp"
#include "study/bench_common.hpp"
#include "study/pack_accuracy.hpp"

namespace onb::study {

namespace {

constexpr std::uint32_t mode_packed = 0, mode_float = 1, mode_null = 2;
constexpr std::uint32_t tangent_local = 128; // Vulkan promises 128
constexpr std::size_t out_floats = 9;        // the TBN's three columns

// The inputs: one packed buffer per reference method (the word depends on
// it), and the float frames that the default reference's words decode to,
// so the float kernel and the packed one must give the same TBN.
struct TangentRig {
    std::size_t n = 0;
    std::vector<std::vector<std::uint32_t>> words; // [method index][vertex]
    std::vector<float> floats;                     // 7 per vertex: n, t, w
    std::vector<std::unique_ptr<gpu::Buffer>> word_bufs;
    std::unique_ptr<gpu::Buffer> float_buf, out;
    std::vector<gpu::BenchTangentKernel> kernels; // null, float, then one per method
};

std::size_t method_index(Method m)
{
    return std::size_t(std::find(all_methods.begin(), all_methods.end(), m) - all_methods.begin());
}

void make_rig(gpu::Device& device, TangentRig& r, std::size_t n, std::uint32_t seed)
{
    r.n = n;
    const study::FrameInputs frames = study::random_frames(n, seed);
    for (Method m : all_methods) {
        std::vector<std::uint32_t> w(n);
        for (std::size_t i = 0; i < n; ++i)
            w[i] = std::uint32_t(pack_tangent_frame(m, tangent_bits32, frames[i].n, frames[i].t, frames[i].w));
        r.words.push_back(std::move(w));
    }
    r.floats.resize(7 * n);
    const auto& ref_words = r.words[method_index(default_tangent_reference)];
    for (std::size_t i = 0; i < n; ++i) {
        const TangentFrame f = unpack_tangent_frame(default_tangent_reference, tangent_bits32, ref_words[i]);
        const float v[7] = {f.n.x, f.n.y, f.n.z, f.t.x, f.t.y, f.t.z, f.w};
        std::copy(v, v + 7, r.floats.begin() + std::ptrdiff_t(7 * i));
    }
    for (const auto& w : r.words) {
        r.word_bufs.push_back(device.make_buffer(n * 4));
        r.word_bufs.back()->write(w.data(), n * 4);
    }
    r.float_buf = device.make_buffer(n * 28);
    r.float_buf->write(r.floats.data(), n * 28);
    r.out = device.make_buffer(n * out_floats * 4);
    const auto kernel = [&](std::uint32_t mode, Method m) {
        const gpu::SpecConstant c[] = {{0, tangent_local}, {1, std::uint32_t(m)}, {2, mode}};
        r.kernels.emplace_back(device, c);
    };
    kernel(mode_null, default_tangent_reference);
    kernel(mode_float, default_tangent_reference);
    for (Method m : all_methods) kernel(mode_packed, m);
}

// Kernel k (0 null, 1 float, 2 + method index) over all vertices; the
// null and float kernels read the default reference's words.
std::vector<gpu::Dispatch> dispatches(gpu::Device& device, TangentRig& r, std::size_t k)
{
    const std::size_t w = k < 2 ? method_index(default_tangent_reference) : k - 2;
    return r.kernels[k].split({r.word_bufs[w].get(), r.float_buf.get(), r.out.get()}, r.n, tangent_local,
                              device.info().max_group_count_x, {0, std::uint32_t(r.n)});
}

// Runs kernel k once on a poisoned output and compares every component of
// every TBN with the C++ twin's (onb/tangent.hpp), bit for bit: the decode
// is exact rational arithmetic and the driver must give the same bits
// (docs/tangent.md). The float kernel must equal the default reference's.
json verify(gpu::Device& device, TangentRig& r, std::size_t k, Method m, std::ostream& log)
{
    const std::vector<std::uint32_t> poison(r.n * out_floats, gpu::poison_word);
    r.out->write(poison.data(), poison.size() * 4);
    device.run(dispatches(device, r, k), false);
    std::vector<float> got(r.n * out_floats);
    r.out->read(got.data(), got.size() * 4);
    const auto& words = r.words[method_index(m)];
    std::size_t bad = 0;
    for (std::size_t i = 0; i < r.n; ++i) {
        const glm::mat3 want = tbn(unpack_tangent_frame(m, tangent_bits32, words[i]));
        if (std::memcmp(&want[0][0], &got[out_floats * i], out_floats * 4) != 0) ++bad;
    }
    const std::string what = k == 1 ? std::string("float") : std::string(name(m));
    if (bad) log << "warning: tangent " << what << ": " << bad << " of " << r.n << " TBNs differ from the C++ twin\n";
    return {{"checked", r.n}, {"differing", bad}, {"bit_exact", true}};
}

} // namespace

json tangent_section(gpu::Device& device, Timer& timer, std::uint32_t seed, bool quick, int reps, std::ostream& log)
{
    TangentRig r;
    // 2^18 even when quick: at 2^16 a kernel is ~40 us, near the dispatch's
    // own overhead, and the nets drown; the rounds are cheap (a ms each).
    make_rig(device, r, quick ? (std::size_t(1) << 18) : (std::size_t(1) << 21), seed);
    json t;
    t["vertices"] = r.n;
    t["local_size"] = tangent_local;
    t["reference_of_float_input"] = name(default_tangent_reference);
    t["verified"]["float"] = verify(device, r, 1, default_tangent_reference, log);
    for (std::size_t m = 0; m < all_methods.size(); ++m)
        t["verified"][name(all_methods[m])] = verify(device, r, 2 + m, all_methods[m], log);

    std::vector<std::vector<gpu::Dispatch>> ks;
    for (std::size_t k = 0; k < r.kernels.size(); ++k) ks.push_back(dispatches(device, r, k));
    const int rounds = quick ? std::max(reps, 10) : 4 * std::max(reps, 10);
    // Timed by timestamps where they cover the work, else by the wall clock
    // (Timer). These kernels once covered only 0.3-5% of the wall time: they
    // ran after the fragment pass had bound a framebuffer (see bench.cpp).
    const auto ns = timer.interleaved(ks, rounds);
    t["rounds"] = rounds;
    t["clock"] = timer.clock_json();
    t["timestamp_coverage"] = t["clock"]["timestamp_coverage"];
    const std::size_t packed_bytes = 4 + out_floats * 4, float_bytes = 28 + out_floats * 4;
    t["null"] = frame_json(ns[0], r.n, packed_bytes);
    t["float"] = frame_json(ns[1], r.n, float_bytes);
    const double float_median = stats(ns[1]).median;
    for (std::size_t m = 0; m < all_methods.size(); ++m) {
        const auto& p = ns[2 + m];
        std::vector<double> net;
        for (std::size_t i = 0; i < p.size(); ++i) net.push_back(p[i] - ns[0][i]);
        const Stats s = stats(net);
        json row = frame_json(p, r.n, packed_bytes);
        row["net_ns_per_vertex"] = s.median / double(r.n);
        row["net_min"] = s.min / double(r.n);
        row["net_max"] = s.max / double(r.n);
        row["float_over_packed"] = float_median / stats(p).median; // > 1: the packed row is faster
        t["packed"][name(all_methods[m])] = row;
    }
    t["bytes_per_vertex"] = {{"packed", packed_bytes}, {"float", float_bytes}};
    return t;
}

} // namespace onb::study
