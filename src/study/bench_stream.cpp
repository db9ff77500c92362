// bench_stream.cpp — `onb bench`'s streaming sections: the layout x
// workgroup-size sweep, every method at the default shape, a scene-sized
// dispatch; and the timing and statistics every section uses.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <span>

#include "gpu/frames_kernel.hpp"
#include "gpu/kernels.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"
#include "study/check.hpp"
#include "vectors/random.hpp"

namespace onb::bench {

namespace {
constexpr Layout all_layouts[] = {Layout::packed, Layout::vec4, Layout::packed4, Layout::packed8, Layout::soa};
} // namespace

std::size_t in_bytes(Layout l) { return l == Layout::vec4 ? 16 : 12; }
std::size_t out_bytes(Layout l) { return l == Layout::vec4 ? 32 : 24; }
std::uint32_t per_invocation(Layout l) { return l == Layout::packed4 ? 4 : l == Layout::packed8 ? 8 : 1; }

Stats stats(std::vector<double> v)
{
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {med, v.front(), v.back()};
}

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

namespace {
double since_ns(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

// A submission that does nothing (zero workgroups of a real kernel, same
// bindings): what every submission costs besides its work.
double Timer::empty_submission_ns(const gpu::Dispatch& like)
{
    gpu::Dispatch none = like;
    none.groups = 0;
    const auto t0 = std::chrono::steady_clock::now();
    device_.run(std::span<const gpu::Dispatch>(&none, 1), false);
    return since_ns(t0);
}

// One kernel alone: its timestamps over its wall time less the overhead.
double Timer::kernel_coverage(const std::vector<gpu::Dispatch>& kernel, double overhead)
{
    const auto t0 = std::chrono::steady_clock::now();
    const auto t = device_.run(kernel, true);
    const double wall = since_ns(t0) - overhead;
    double gpu = 0;
    for (double x : t) gpu += x;
    return wall > 0 ? gpu / wall : 0;
}

std::vector<std::vector<double>> Timer::wall(const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps)
{
    std::vector<std::vector<double>> ns(kernels.size());
    std::vector<double> overheads;
    for (int r = -1; r < reps; ++r) {
        overheads.push_back(empty_submission_ns(kernels[0][0]));
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            device_.run(kernels[k], false);
            const double dt = since_ns(t0);
            if (r >= 0) ns[k].push_back(dt);
        }
    }
    // The median overhead, one empty submission per round: on a busy machine
    // a single one can lose the CPU for milliseconds, more than a kernel.
    const Stats o = stats(overheads);
    for (auto& k : ns)
        for (double& t : k) t -= o.median;
    clock_["used"] = "wall";
    clock_["submission_overhead_ns"] = {{"median", o.median}, {"min", o.min}, {"max", o.max}};
    return ns;
}

std::vector<std::vector<double>> Timer::interleaved(const std::vector<std::vector<gpu::Dispatch>>& kernels, int reps)
{
    std::vector<gpu::Dispatch> round;
    for (const auto& k : kernels) round.insert(round.end(), k.begin(), k.end());
    std::vector<std::vector<double>> ns(kernels.size());
    std::vector<double> cover;
    for (int r = -1; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto t = device_.run(round, true);
        const double wall_ns = since_ns(t0);
        if (r < 0) continue; // warm-up: first touch of pages, caches, thread pool
        double gpu = 0;
        for (double x : t) gpu += x;
        cover.push_back(gpu / wall_ns);
        std::size_t d = 0;
        for (std::size_t k = 0; k < kernels.size(); ++k) {
            double sum = 0;
            for (std::size_t j = 0; j < kernels[k].size(); ++j) sum += t[d++];
            ns[k].push_back(sum);
        }
    }
    coverage_.insert(coverage_.end(), cover.begin(), cover.end());
    const double overhead = empty_submission_ns(kernels[0][0]);
    std::vector<double> per_kernel;
    // One try more where a kernel falls short: on a busy machine a single
    // submission can lose the CPU between its timestamps' neighbours.
    for (const auto& k : kernels) {
        const double c = kernel_coverage(k, overhead);
        per_kernel.push_back(c >= min_coverage ? c : std::max(c, kernel_coverage(k, overhead)));
    }
    const Stats c = stats(cover), pk = stats(per_kernel);
    json check = {{"median", c.median}, {"min", c.min}, {"max", c.max}, {"kernel_min", pk.min},
                  {"kernel_max", pk.max}, {"what", "GPU timestamp intervals over host wall time: per round, "
                                                   "and per kernel alone less an empty submission"}};
    clock_ = json::object();
    if (c.median >= min_coverage && pk.min >= min_coverage) {
        clock_ = {{"used", "timestamps"}, {"timestamp_coverage", check}};
        return ns;
    }
    auto w = wall(kernels, reps);
    clock_["timestamp_coverage"] = check;
    clock_["why"] = "timestamps covered less than " + std::to_string(min_coverage).substr(0, 3) +
                    " of the wall time";
    return w;
}

json Timer::coverage_json() const
{
    const Stats c = stats(coverage_);
    return {{"median", c.median}, {"min", c.min}, {"max", c.max},
            {"what", "sum of GPU timestamp intervals over host wall time, per submission"}};
}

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

StreamRig::StreamRig(gpu::Device& device, std::size_t n, std::uint32_t seed) : device_(device)
{
    const auto& info = device.info();
    // Buffers hold at most `chunk` elements, so the largest (vec4 frames,
    // 32 B each) fits one binding and one allocation (lavapipe: 128 MiB); N
    // elements are then several buffer pairs, each its own dispatches.
    const std::uint64_t limit = std::min(info.max_storage_buffer_range, info.max_allocation_size);
    chunk_ = std::size_t(std::min<std::uint64_t>(limit / 32, n));
    chunk_ -= chunk_ % 4096; // whole packed4 groups at any local size
    if (chunk_ == 0) throw gpu::Error("device '" + info.name + "' allows no storage buffer big enough to benchmark");
    n_ = n - n % chunk_;
    chunks_ = n_ / chunk_;

    normals_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) normals_[i] = glm::vec3(uniform_direction(seed, std::uint32_t(i)));
    // One input per format (packed4 and packed8 read the packed one), loaded
    // once, so the sweep can interleave every layout in each round.
    for (std::size_t c = 0; c < chunks_; ++c) outs_.push_back(device.make_buffer(chunk_ * 32));
    for (Layout l : {Layout::packed, Layout::vec4, Layout::soa})
        for (std::size_t c = 0; c < chunks_; ++c) {
            const std::vector<glm::vec3> part(normals_.begin() + c * chunk_, normals_.begin() + (c + 1) * chunk_);
            const auto words = layout_words(l, part);
            ins_[l].push_back(device.make_buffer(words.size() * 4));
            ins_[l].back()->write(words.data(), words.size() * 4);
        }
}

gpu::Buffer* StreamRig::input(Layout l, std::size_t c)
{
    return ins_[l == Layout::packed4 || l == Layout::packed8 ? Layout::packed : l][c].get();
}

const gpu::BenchStreamKernel& StreamRig::kernel(Layout l, int method, std::uint32_t local)
{
    auto& k = kernels_[{int(l), method, local}];
    if (!k) {
        const gpu::SpecConstant c[] = {{0, local},
                                       {1, std::uint32_t(std::max(method, 0))},
                                       {2, std::uint32_t(l)},
                                       {3, std::uint32_t(method < 0)}};
        k = std::make_unique<gpu::BenchStreamKernel>(device_, c);
    }
    return *k;
}

// Push words: first invocation, count; split where the device's group-count
// limit requires.
std::vector<gpu::Dispatch> StreamRig::dispatches(Layout l, int method, std::uint32_t local, gpu::Buffer* src,
                                                 gpu::Buffer* dst, std::size_t count)
{
    return kernel(l, method, local).split({src, dst}, count / per_invocation(l), local,
                                          device_.info().max_group_count_x, {0, std::uint32_t(count)});
}

std::vector<gpu::Dispatch> StreamRig::all(Layout l, int method, std::uint32_t local)
{
    std::vector<gpu::Dispatch> all;
    for (std::size_t c = 0; c < chunks_; ++c) {
        auto d = dispatches(l, method, local, input(l, c), outs_[c].get(), chunk_);
        all.insert(all.end(), d.begin(), d.end());
    }
    return all;
}

namespace {
// Components of frame i in a layout's output words.
float output_component(Layout l, const std::vector<float>& got, std::size_t chunk, std::size_t i, std::size_t c)
{
    return l == Layout::vec4  ? got[8 * i + c + (c >= 3)]
           : l == Layout::soa ? got[c * chunk + i]
                              : got[6 * i + c];
}
} // namespace

// A fast wrong kernel proves nothing: this runs one shape, reads back the
// first buffer and compares it with the GLM reference under onb check's rule
// (bit for bit where the driver must match it, else the Vulkan bound), or
// the copy with its input.
void StreamRig::verify(Layout l, int m, std::uint32_t local, json& verified, std::ostream& log)
{
    // Poisoned first, so a kernel that writes nothing cannot pass on what the
    // one before it left.
    const std::vector<std::uint32_t> poison(chunk_ * 8, gpu::poison_word);
    outs_[0]->write(poison.data(), poison.size() * 4);
    device_.run(all(l, m, local), false);
    std::vector<float> got(chunk_ * 8);
    outs_[0]->read(got.data(), chunk_ * out_bytes(l));
    std::size_t bad = 0;
    bool exact = true;
    if (m < 0) { // the copy kernel stores n as b1 and b2
        for (std::size_t i = 0; i < chunk_; ++i)
            for (std::size_t c = 0; c < 6; ++c) {
                const float g = output_component(l, got, chunk_, i, c);
                if (std::memcmp(&g, &normals_[i][c % 3], 4) != 0) {
                    ++bad;
                    break;
                }
            }
    } else { // the frames against the reference, with onb check's tolerance
        gpu::Frames frames(chunk_);
        for (std::size_t i = 0; i < chunk_; ++i)
            for (std::size_t c = 0; c < 6; ++c) (&frames[i].b1.x)[c] = output_component(l, got, chunk_, i, c);
        const Normals head(normals_.begin(), normals_.begin() + std::ptrdiff_t(chunk_));
        const ToleranceMode mode = tolerance_mode(device_.info());
        const Agreement a = compare(Method(m), head, frames, mode);
        exact = bit_exact_required(mode, Method(m));
        // Where bit-exactness is required any differing component counts.
        bad = exact ? a.differing : a.beyond_tolerance;
    }
    const std::string what = m < 0 ? std::string("copy") : std::string(name(Method(m)));
    verified[std::string(name(l)) + "/" + std::to_string(local) + "/" + what] = {
        {"checked", chunk_}, {"differing", bad}, {"bit_exact", exact}};
    if (bad)
        log << "warning: " << what << " (" << name(l) << ", local size " << local << "): " << bad
            << (exact ? " components" : " frames") << " of " << chunk_ << " frames differ from the reference\n";
}

// Layout x workgroup size: copy and branchless, all interleaved in each
// round, so load that changes over time hits every shape alike.
json sweep_section(StreamRig& rig, Timer& timer, const std::vector<std::uint32_t>& sizes, int reps, json& fastest,
                   json& clock)
{
    std::vector<std::vector<gpu::Dispatch>> ks;
    for (Layout l : all_layouts)
        for (std::uint32_t local : sizes)
            for (int m : {-1, int(Method::branchless)}) ks.push_back(rig.all(l, m, local));
    const auto ns = timer.interleaved(ks, reps);
    clock = timer.clock_json();
    json sweep = json::array();
    std::size_t k = 0;
    double best = 0;
    for (Layout l : all_layouts)
        for (std::uint32_t local : sizes) {
            const std::size_t b = in_bytes(l) + out_bytes(l);
            json row = {{"layout", name(l)}, {"local_size", local}, {"per_invocation", per_invocation(l)},
                        {"bytes_per_frame", b}};
            row["copy"] = frame_json(ns[k++], rig.count(), b);
            row["branchless"] = frame_json(ns[k++], rig.count(), b);
            const double t = row["branchless"]["ns_per_frame"];
            if (best == 0 || t < best) {
                best = t;
                fastest = {{"layout", name(l)}, {"local_size", local}, {"ns_per_frame", t}};
            }
            sweep.push_back(row);
        }
    return sweep;
}

// Every method and the copy kernel at one shape.
json streaming_section(StreamRig& rig, Timer& timer, Shape shape, int reps)
{
    const std::size_t bpf = in_bytes(shape.layout) + out_bytes(shape.layout);
    std::vector<std::vector<gpu::Dispatch>> ks{rig.all(shape.layout, -1, shape.local)};
    for (Method m : all_methods) ks.push_back(rig.all(shape.layout, int(m), shape.local));
    const auto ns = timer.interleaved(ks, reps);
    json s;
    s["clock"] = timer.clock_json();
    s["layout"] = name(shape.layout);
    s["local_size"] = shape.local;
    s["bytes_per_frame"] = bpf;
    s["copy"] = frame_json(ns[0], rig.count(), bpf);
    for (std::size_t m = 0; m < all_methods.size(); ++m)
        s[std::string(name(all_methods[m]))] = frame_json(ns[m + 1], rig.count(), bpf);
    return s;
}

// Scene-sized: 1920 x 1080 shading normals, branchless at one shape.
json scene_section(gpu::Device& device, StreamRig& rig, Timer& timer, Shape shape, int reps)
{
    const std::size_t S = 1920 * 1080, N = rig.count();
    const auto& normals = rig.normals();
    std::vector<glm::vec3> scene(normals.begin(), normals.begin() + std::min(S, N));
    for (std::size_t i = scene.size(); i < S; ++i) scene.push_back(normals[i % N]);
    auto sin = device.make_buffer(S * in_bytes(shape.layout));
    auto sout = device.make_buffer(S * out_bytes(shape.layout));
    const auto words = layout_words(shape.layout, scene);
    sin->write(words.data(), words.size() * 4);
    const auto ns = timer.interleaved(
        {rig.dispatches(shape.layout, int(Method::branchless), shape.local, sin.get(), sout.get(), S)},
        std::max(reps, 10));
    const Stats s = stats(ns[0]);
    return {{"clock", timer.clock_json()}, {"width", 1920}, {"height", 1080}, {"method", "branchless"},
            {"layout", name(shape.layout)}, {"ms", s.median / 1e6}, {"min", s.min / 1e6}, {"max", s.max / 1e6}};
}

} // namespace onb::bench
