#include "bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include <unistd.h>

#include "check.hpp"
#include "device.hpp"
#include "onb/method.hpp"
#include "random.hpp"
#include "spirv.hpp"

#ifndef ONB_CPUBENCH_DIR
#define ONB_CPUBENCH_DIR ""
#endif

namespace onb::bench {

using nlohmann::json;

const char* name(Layout l)
{
    switch (l) {
    case Layout::packed: return "packed";
    case Layout::vec4: return "vec4";
    case Layout::packed4: return "packed4";
    case Layout::soa: return "soa";
    case Layout::packed8: return "packed8";
    }
    return "?";
}

namespace {

constexpr Layout all_layouts[] = {Layout::packed, Layout::vec4, Layout::packed4, Layout::packed8, Layout::soa};
constexpr std::uint32_t local_sizes[] = {32, 64, 128, 256, 512, 1024};

// Bytes read + written per frame, which is what GB/s counts.
std::size_t in_bytes(Layout l) { return l == Layout::vec4 ? 16 : 12; }
std::size_t out_bytes(Layout l) { return l == Layout::vec4 ? 32 : 24; }
std::uint32_t per_invocation(Layout l) { return l == Layout::packed4 ? 4 : l == Layout::packed8 ? 8 : 1; }

struct Stats {
    double median = 0, min = 0, max = 0;
};

Stats stats(std::vector<double> v)
{
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {med, v.front(), v.back()};
}

// ns per frame (median, min, max) and GB/s at the median.
json frame_json(const std::vector<double>& ns, std::size_t frames, std::size_t bytes_per_frame)
{
    const Stats s = stats(ns);
    const double f = double(frames);
    return {{"ns_per_frame", s.median / f},
            {"min", s.min / f},
            {"max", s.max / f},
            {"gb_per_s", double(bytes_per_frame) * f / s.median},
            {"reps", ns.size()}};
}

// The dispatches for `invocations` of a 1-D kernel, split where the device's
// group-count limit requires (push words: first invocation, count).
std::vector<gpu::Dispatch> dispatches(const gpu::Device& device, const gpu::Kernel& k, std::vector<gpu::Buffer*> bufs,
                                      std::size_t invocations, std::uint32_t local, std::uint32_t count)
{
    return gpu::split_dispatches(k, bufs, invocations, local, device.info().max_group_count_x, {count});
}

// Several timed kernels, each a run of dispatches: `reps` rounds after one
// warm-up round, the kernels interleaved within each round (A B C A B C ...),
// one submission per round (the GPU time of a round over its wall time goes
// to timestamp_coverage). Returns each kernel's GPU ns per round (the sum of
// its dispatches' timestamp intervals).
std::vector<double> timestamp_coverage;

std::vector<std::vector<double>> time_interleaved(gpu::Device& device,
                                                  const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps)
{
    std::vector<gpu::Dispatch> round;
    for (const auto& k : kernels) round.insert(round.end(), k.begin(), k.end());
    std::vector<std::vector<double>> ns(kernels.size());
    for (int r = -1; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto t = device.run(round, true);
        const double wall = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
        if (r < 0) continue; // warm-up: first touch of pages, caches, thread pool
        // Sanity of the timestamps: the GPU intervals must fit in the host's
        // wall time of the submission (which adds recording and the wait).
        double gpu = 0;
        for (double x : t) gpu += x;
        timestamp_coverage.push_back(gpu / wall);
        std::size_t d = 0;
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            double sum = 0;
            for (std::size_t j = 0; j < kernels[k].size(); ++j) sum += t[d++];
            ns[k].push_back(sum);
        }
    }
    return ns;
}

// Normals in a layout, as 32-bit words.
std::vector<float> layout_words(Layout l, const std::vector<glm::vec3>& n)
{
    const std::size_t N = n.size();
    std::vector<float> w(N * in_bytes(l) / 4, 0.0f);
    for (std::size_t i = 0; i < N; ++i)
        for (int c = 0; c < 3; ++c) {
            if (l == Layout::vec4) w[4 * i + c] = n[i][c];
            else if (l == Layout::soa) w[c * N + i] = n[i][c];
            else w[3 * i + c] = n[i][c];
        }
    return w;
}

// Native memcpy on `threads` threads, each its slice, moving what the copy
// kernel moves: `in_bytes` read from one buffer, twice as many written to
// another (each input slice copied to both halves of its output slice), so
// the bytes and the footprint match. Median/min/max seconds over `reps`
// after one warm-up.
Stats memcpy_seconds(std::size_t in_bytes, unsigned threads, int reps)
{
    std::vector<char> src(in_bytes, 1), dst(2 * in_bytes, 0);
    std::vector<double> s;
    for (int r = -1; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < threads; ++t)
            pool.emplace_back([&, t] {
                const std::size_t lo = in_bytes * t / threads, hi = in_bytes * (t + 1) / threads;
                std::memcpy(dst.data() + 2 * lo, src.data() + lo, hi - lo);
                std::memcpy(dst.data() + lo + hi, src.data() + lo, hi - lo);
            });
        for (auto& p : pool) p.join();
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (r >= 0) s.push_back(dt);
    }
    return stats(s);
}

std::string shell_quote(const std::string& s)
{
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// One tools/cpubench binary: Google Benchmark JSON folded into per-method
// ns per frame (median, min, max over repetitions) per thread count.
json run_cpubench(const std::filesystem::path& exe, std::size_t count, std::uint32_t seed, int reps, bool quick,
                  std::ostream& log)
{
    const auto out = std::filesystem::temp_directory_path() /
                      ("onb-cpubench-" + std::to_string(::getpid()) + "-" + exe.filename().string() + ".json");
    const std::string cmd = shell_quote(exe.string()) + " --n=" + std::to_string(count) +
                            " --seed=" + std::to_string(seed) + " --benchmark_repetitions=" + std::to_string(reps) +
                            " --benchmark_min_time=" + (quick ? "0.005" : "0.2") +
                            " --benchmark_enable_random_interleaving=true --benchmark_format=json"
                            " --benchmark_out_format=json --benchmark_out=" +
                            shell_quote(out.string()) + " >/dev/null";
    log << "  " << exe.string() << "\n" << std::flush;
    const int rc = std::system(cmd.c_str());
    json result;
    std::ifstream in(out);
    if (rc != 0 || !in) {
        std::filesystem::remove(out);
        return {{"error", "exit status " + std::to_string(rc) + " from " + exe.string()}};
    }
    const json gb = json::parse(in, nullptr, false);
    in.close();
    std::filesystem::remove(out);
    if (gb.is_discarded()) return {{"error", "unreadable JSON from " + exe.string()}};
    // Names are frames/<method>/real_time/threads:<t>; keep the single runs
    // (run_type iteration), not Google Benchmark's aggregates.
    std::map<std::string, std::map<std::string, std::vector<double>>> ns; // threads -> method -> ns/frame
    for (const auto& b : gb.value("benchmarks", json::array())) {
        if (b.value("run_type", "") != "iteration" || !b.contains("items_per_second")) continue;
        const std::string full = b.value("run_name", b.value("name", ""));
        const auto p1 = full.find('/'), p2 = full.find('/', p1 + 1);
        if (p1 == std::string::npos || p2 == std::string::npos) continue;
        const std::string method = full.substr(p1 + 1, p2 - p1 - 1);
        const std::string threads = std::to_string(b.value("threads", 1));
        ns[threads][method].push_back(1e9 / b["items_per_second"].get<double>());
    }
    const json& ctx = gb.value("context", json::object());
    result["compiler"] = ctx.value("compiler", "");
    result["flags"] = ctx.value("flags", "");
    result["host_name"] = ctx.value("host_name", "");
    result["num_cpus"] = ctx.value("num_cpus", 0);
    result["mhz_per_cpu"] = ctx.value("mhz_per_cpu", 0);
    for (const auto& [threads, methods] : ns)
        for (const auto& [method, v] : methods) {
            const Stats s = stats(v);
            result["threads"][threads][method] = {
                {"ns_per_frame", s.median}, {"min", s.min}, {"max", s.max}, {"reps", v.size()}};
        }
    return result;
}

} // namespace

json run(const Options& o, std::ostream& log)
{
    const bool quick = o.quick;
    const int reps = o.reps > 0 ? o.reps : quick ? 3 : 10;
    std::size_t N = o.count ? o.count : quick ? (std::size_t(1) << 16) : (std::size_t(1) << 24);

    auto device = gpu::Device::open({o.device, false});
    const auto& info = device->info();
    // Buffers hold at most `chunk` elements, so the largest (vec4 frames,
    // 32 B each) fits one binding and one allocation (lavapipe: 128 MiB); N
    // elements are then several buffer pairs, each its own dispatches.
    const std::uint64_t limit = std::min(info.max_storage_buffer_range, info.max_allocation_size);
    std::size_t chunk = std::size_t(std::min<std::uint64_t>(limit / 32, N));
    chunk -= chunk % 4096; // whole packed4 groups at any local size
    if (chunk == 0) throw gpu::Error("device '" + info.name + "' allows no storage buffer big enough to benchmark");
    N -= N % chunk;
    const std::size_t chunks = N / chunk;

    json j;
    j["device"] = info.name;
    j["driver"] = info.driver;
    j["device_type"] = info.type;
    j["api_version"] = info.api_version;
    j["subgroup_size"] = info.subgroup_size;
    j["timestamp_period_ns"] = info.timestamp_period_ns;
    if (const char* t = std::getenv("LP_NUM_THREADS")) j["lp_num_threads"] = t;
    j["host_threads"] = std::thread::hardware_concurrency();
    j["n"] = N;
    j["buffer_elements"] = chunk;
    j["reps"] = reps;
    j["seed"] = o.seed;
    j["quick"] = quick;
    // The sweep's workgroup sizes this device takes (Vulkan promises 128), and
    // the default shape's size, lowered to fit where it must.
    std::vector<std::uint32_t> sizes;
    for (std::uint32_t l : local_sizes)
        if (l <= info.max_local_size_x) sizes.push_back(l);
    const std::uint32_t local_default = default_local_size <= info.max_local_size_x ? default_local_size : sizes.back();
    j["max_local_size"] = info.max_local_size_x;

    log << "onb bench on '" << info.name << "': " << N << " normals, " << reps << " repetitions\n" << std::flush;
    std::vector<glm::vec3> normals(N);
    for (std::size_t i = 0; i < N; ++i) normals[i] = glm::vec3(uniform_direction(o.seed, std::uint32_t(i)));

    // One input per format (packed4 and packed8 read the packed one), loaded once, so
    // the sweep can interleave every layout in each round; one shared output.
    std::map<Layout, std::vector<std::unique_ptr<gpu::Buffer>>> ins;
    std::vector<std::unique_ptr<gpu::Buffer>> outs;
    for (std::size_t c = 0; c < chunks; ++c) outs.push_back(device->make_buffer(chunk * 32));
    for (Layout l : {Layout::packed, Layout::vec4, Layout::soa})
        for (std::size_t c = 0; c < chunks; ++c) {
            const std::vector<glm::vec3> part(normals.begin() + c * chunk, normals.begin() + (c + 1) * chunk);
            const auto words = layout_words(l, part);
            ins[l].push_back(device->make_buffer(words.size() * 4));
            ins[l].back()->write(words.data(), words.size() * 4);
        }
    auto input = [&](Layout l, std::size_t c) { return ins[l == Layout::packed4 || l == Layout::packed8 ? Layout::packed : l][c].get(); };
    std::map<std::tuple<int, int, int, std::uint32_t>, std::unique_ptr<gpu::Kernel>> kernels;
    // method -1 is the copy kernel
    auto stream_kernel = [&](Layout l, int method, std::uint32_t local) -> const gpu::Kernel& {
        auto& k = kernels[{0, int(l), method, local}];
        if (!k) {
            const gpu::SpecConstant c[] = {{0, local},
                                           {1, std::uint32_t(std::max(method, 0))},
                                           {2, std::uint32_t(l)},
                                           {3, std::uint32_t(method < 0)}};
            k = device->make_kernel(spirv::onb_bench_stream_comp, 2, 2 * sizeof(std::uint32_t), c);
        }
        return *k;
    };
    auto stream_dispatches = [&](Layout l, int method, std::uint32_t local, gpu::Buffer* src, gpu::Buffer* dst,
                                 std::size_t count) {
        return dispatches(*device, stream_kernel(l, method, local), {src, dst}, count / per_invocation(l), local,
                          std::uint32_t(count));
    };
    // All N elements: every chunk's dispatches, timed as one kernel.
    auto stream_all = [&](Layout l, int method, std::uint32_t local) {
        std::vector<gpu::Dispatch> all;
        for (std::size_t c = 0; c < chunks; ++c) {
            auto d = stream_dispatches(l, method, local, input(l, c), outs[c].get(), chunk);
            all.insert(all.end(), d.begin(), d.end());
        }
        return all;
    };

    // A fast wrong kernel proves nothing: run one shape, read back the first
    // buffer and compare with the GLM reference under onb check's rule (bit
    // for bit where the driver must match it, else the Vulkan bound), or the
    // copy with its input.
    json verified;
    auto verify = [&](Layout l, int m, std::uint32_t local) {
        // Poisoned first, so a kernel that writes nothing cannot pass on what
        // the one before it left.
        const std::vector<std::uint32_t> poison(chunk * 8, poison_word);
        outs[0]->write(poison.data(), poison.size() * 4);
        device->run(stream_all(l, m, local), false);
        std::vector<float> got(chunk * 8);
        outs[0]->read(got.data(), chunk * out_bytes(l));
        auto component = [&](std::size_t i, std::size_t c) {
            return l == Layout::vec4  ? got[8 * i + c + (c >= 3)]
                   : l == Layout::soa ? got[c * chunk + i]
                                      : got[6 * i + c];
        };
        std::size_t bad = 0;
        bool exact = true;
        if (m < 0) { // the copy kernel stores n as b1 and b2
            for (std::size_t i = 0; i < chunk; ++i)
                for (std::size_t c = 0; c < 6; ++c) {
                    const float g = component(i, c);
                    if (std::memcmp(&g, &normals[i][c % 3], 4) != 0) {
                        ++bad;
                        break;
                    }
                }
        } else { // the frames against the reference, with onb check's tolerance
            Frames frames(chunk);
            for (std::size_t i = 0; i < chunk; ++i)
                for (std::size_t c = 0; c < 6; ++c) (&frames[i].b1.x)[c] = component(i, c);
            const Normals head(normals.begin(), normals.begin() + std::ptrdiff_t(chunk));
            const ToleranceMode mode = tolerance_mode(info);
            const Agreement a = compare(Method(m), head, frames, mode);
            exact = bit_exact_required(mode, Method(m));
            // Where bit-exactness is required any differing component counts.
            bad = exact ? a.differing : a.beyond_tolerance;
        }
        const std::string what = m < 0 ? std::string("copy") : std::string(name(Method(m)));
        verified[std::string(name(l)) + "/" + std::to_string(local) + "/" + what] = {
            {"checked", chunk}, {"differing", bad}, {"bit_exact", exact}};
        if (bad) log << "warning: " << what << " (" << name(l) << ", local size " << local << "): " << bad
                     << (exact ? " components" : " frames") << " of " << chunk
                     << " frames differ from the reference\n";
    };
    for (Layout l : all_layouts)
        for (int m : {-1, int(Method::branchless)}) verify(l, m, 32); // 32: the most dispatches
    for (int m = -1; m < int(all_methods.size()); ++m) verify(default_layout, m, local_default);

    // --- Layout x workgroup size: copy and branchless, all interleaved in
    // each round, so load that changes over time hits every shape alike.
    log << "layout sweep\n" << std::flush;
    json sweep = json::array();
    {
        std::vector<std::vector<gpu::Dispatch>> ks;
        for (Layout l : all_layouts)
            for (std::uint32_t local : sizes)
                for (int m : {-1, int(Method::branchless)}) ks.push_back(stream_all(l, m, local));
        const auto ns = time_interleaved(*device, ks, reps);
        std::size_t k = 0;
        double best = 0;
        for (Layout l : all_layouts)
            for (std::uint32_t local : sizes) {
                const std::size_t b = in_bytes(l) + out_bytes(l);
                json row = {{"layout", name(l)}, {"local_size", local}, {"per_invocation", per_invocation(l)},
                            {"bytes_per_frame", b}};
                row["copy"] = frame_json(ns[k++], N, b);
                row["branchless"] = frame_json(ns[k++], N, b);
                const double t = row["branchless"]["ns_per_frame"];
                if (best == 0 || t < best) {
                    best = t;
                    j["sweep_fastest"] = {{"layout", name(l)}, {"local_size", local}, {"ns_per_frame", t}};
                }
                sweep.push_back(row);
            }
    }
    j["layouts"] = sweep;
    j["verified"] = verified;

    // --- Streaming: every method and the copy kernel at the default shape.
    const Layout L = default_layout;
    const std::uint32_t local = local_default;
    const std::size_t bpf = in_bytes(L) + out_bytes(L);
    log << "streaming (" << name(L) << ", local size " << local << ")\n" << std::flush;
    {
        std::vector<std::vector<gpu::Dispatch>> ks{stream_all(L, -1, local)};
        for (Method m : all_methods) ks.push_back(stream_all(L, int(m), local));
        const auto ns = time_interleaved(*device, ks, reps);
        json s;
        s["layout"] = name(L);
        s["local_size"] = local;
        s["bytes_per_frame"] = bpf;
        s["copy"] = frame_json(ns[0], N, bpf);
        for (std::size_t m = 0; m < all_methods.size(); ++m)
            s[std::string(name(all_methods[m]))] = frame_json(ns[m + 1], N, bpf);
        j["streaming"] = s;
    }

    // --- Native memcpy of the same bytes as the copy kernel (12 B read and
    // 24 B written per frame, same footprint), GB/s counted the same way.
    {
        const std::size_t bytes = N * in_bytes(Layout::packed);
        const unsigned all = std::max(1u, std::thread::hardware_concurrency());
        json m;
        m["bytes_read"] = bytes;
        m["bytes_written"] = 2 * bytes;
        for (unsigned t : {1u, all}) {
            const Stats s = memcpy_seconds(bytes, t, reps);
            m[t == 1 ? "one_thread" : "all_threads"] = {{"threads", t},
                                                        {"gb_per_s", 3.0 * double(bytes) / s.median / 1e9},
                                                        {"ns_per_frame", s.median * 1e9 / double(N)},
                                                        {"seconds", s.median}, {"min", s.min}, {"max", s.max}};
            if (all == 1) break;
        }
        if (!m.contains("all_threads")) m["all_threads"] = m["one_thread"];
        j["memcpy"] = m;
    }

    // --- Scene-sized: 1920 x 1080 shading normals, default method and shape.
    {
        const std::size_t S = 1920 * 1080;
        std::vector<glm::vec3> scene(normals.begin(), normals.begin() + std::min(S, N));
        for (std::size_t i = scene.size(); i < S; ++i) scene.push_back(normals[i % N]);
        auto sin = device->make_buffer(S * in_bytes(L));
        auto sout = device->make_buffer(S * out_bytes(L));
        const auto words = layout_words(L, scene);
        sin->write(words.data(), words.size() * 4);
        const auto ns = time_interleaved(
            *device, {stream_dispatches(L, int(Method::branchless), local, sin.get(), sout.get(), S)},
            std::max(reps, 10));
        const Stats s = stats(ns[0]);
        j["scene_ms"] = s.median / 1e6;
        j["scene"] = {{"width", 1920}, {"height", 1080}, {"method", "branchless"}, {"layout", name(L)},
                      {"ms", s.median / 1e6}, {"min", s.min / 1e6}, {"max", s.max / 1e6}};
    }

    // --- ALU-bound: normals made in registers, frames folded into one vec4
    // per invocation; net = paired (same round) difference to the null kernel.
    log << "alu\n" << std::flush;
    {
        const std::uint32_t iters = 64, alu_local = 64;
        const std::size_t invocations = quick ? (std::size_t(1) << 14) : (std::size_t(1) << 19);
        const double frames = double(invocations) * iters;
        auto sums = device->make_buffer(invocations * 16);
        std::vector<std::unique_ptr<gpu::Kernel>> ak;
        std::vector<std::vector<gpu::Dispatch>> ks;
        for (int m = -1; m < int(all_methods.size()); ++m) {
            const gpu::SpecConstant c[] = {
                {0, alu_local}, {1, std::uint32_t(std::max(m, 0))}, {2, std::uint32_t(m < 0)}, {3, iters}};
            ak.push_back(device->make_kernel(spirv::onb_bench_alu_comp, 1, sizeof(std::uint32_t), c));
            ks.push_back({{ak.back().get(), {sums.get()}, {o.seed}, std::uint32_t(invocations / alu_local)}});
        }
        // The nets are a few tenths of a ns over a null kernel that costs
        // more: 4x the rounds (40 by default) to bring their medians out of
        // the noise, which costs seconds.
        const int alu_rounds = quick ? reps : 4 * std::max(reps, 10);
        const auto ns = time_interleaved(*device, ks, alu_rounds);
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
        // How far a ratio of medians moves within this run: the ratio per
        // block of 10 rounds (one block when there are fewer than 20).
        const auto net_of = [&](Method m, std::size_t r) {
            const auto k = std::size_t(std::find(all_methods.begin(), all_methods.end(), m) - all_methods.begin());
            return ns[k + 1][r] - ns[0][r];
        };
        const std::size_t rounds = ns[0].size(), block = rounds < 20 ? rounds : 10;
        const auto blocks = [&](Method num, Method den) {
            std::vector<double> ratios;
            for (std::size_t b0 = 0; b0 + block <= rounds; b0 += block) {
                std::vector<double> n1, n2;
                for (std::size_t r = b0; r < b0 + block; ++r) {
                    n1.push_back(net_of(num, r));
                    n2.push_back(net_of(den, r));
                }
                ratios.push_back(stats(n1).median / stats(n2).median);
            }
            const Stats st = stats(ratios);
            return json{{"median", st.median}, {"min", st.min}, {"max", st.max}, {"blocks", ratios.size()},
                        {"rounds_per_block", block}};
        };
        a["net_ratio_by_block"] = {{"continuous/branchless", blocks(Method::continuous, Method::branchless)},
                                   {"branchless/frisvad", blocks(Method::branchless, Method::frisvad)}};
        j["alu"] = a;
    }

    // --- CPU: the GLM reference over the same normals (same seed and count),
    // g++ and clang, scalar and vectorised, one thread and all.
    json cpu = json::object();
    if (o.cpu) {
        log << "cpu\n" << std::flush;
        std::string dir = o.cpubench_dir;
        if (dir.empty())
            if (const char* e = std::getenv("ONB_CPUBENCH_DIR")) dir = e;
        if (dir.empty()) dir = ONB_CPUBENCH_DIR;
        for (const char* compiler : {"gcc", "clang"})
            for (const char* variant : {"scalar", "vec"}) {
                const auto exe = std::filesystem::path(dir) / compiler / (std::string("cpubench_") + variant);
                const std::string key = std::string(compiler == std::string("gcc") ? "g++" : "clang") + " " + variant;
                if (!std::filesystem::exists(exe)) {
                    cpu[key] = {{"error", "not built: " + exe.string()}};
                    continue;
                }
                cpu[key] = run_cpubench(exe, N, o.seed, quick ? 2 : 5, quick, log);
            }
    } else {
        cpu["skipped"] = "--no-cpu";
    }
    j["cpu"] = cpu;

    {
        const Stats c = stats(timestamp_coverage);
        j["timestamp_coverage"] = {{"median", c.median}, {"min", c.min}, {"max", c.max},
                                   {"what", "sum of GPU timestamp intervals over host wall time, per submission"}};
        timestamp_coverage.clear();
    }

    // --- The targets, as ratios from this run.
    json r;
    const json& s = j["streaming"];
    r["branchless_vs_copy_throughput"] =
        s["copy"]["ns_per_frame"].get<double>() / s["branchless"]["ns_per_frame"].get<double>();
    r["branchless_vs_frisvad_alu_net"] =
        j["alu"]["branchless"]["net_ns_per_frame"].get<double>() / j["alu"]["frisvad"]["net_ns_per_frame"].get<double>();
    r["continuous_vs_branchless_alu_net"] = j["alu"]["continuous"]["net_ns_per_frame"].get<double>() /
                                            j["alu"]["branchless"]["net_ns_per_frame"].get<double>();
    r["continuous_vs_branchless_streaming"] =
        s["continuous"]["ns_per_frame"].get<double>() / s["branchless"]["ns_per_frame"].get<double>();
    r["copy_kernel_vs_memcpy_all_threads"] =
        s["copy"]["gb_per_s"].get<double>() / j["memcpy"]["all_threads"]["gb_per_s"].get<double>();
    // > 1: the device's streaming loop is faster than one CPU thread.
    for (const char* key : {"g++ vec", "g++ scalar", "clang vec", "clang scalar"})
        if (cpu.contains(key) && cpu[key].contains("threads") && cpu[key]["threads"].contains("1") &&
            cpu[key]["threads"]["1"].contains("branchless"))
            r[std::string("branchless_streaming_speedup_over_") + key + " 1 thread"] =
                cpu[key]["threads"]["1"]["branchless"]["ns_per_frame"].get<double>() /
                s["branchless"]["ns_per_frame"].get<double>();
    j["ratios"] = r;
    return j;
}

} // namespace onb::bench
