// bench_stream.cpp — `onb bench`'s streaming sections: the layout x
// workgroup-size sweep, every method at the default shape, a scene-sized
// dispatch.
#include <algorithm>
#include <cstring>

#include "gpu/frames_kernel.hpp"
#include "gpu/kernels.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"
#include "study/compare.hpp"
#include "vectors/random.hpp"

namespace onb::study {

namespace {
constexpr BufferLayout all_buffer_layouts[] = {BufferLayout::packed, BufferLayout::vec4, BufferLayout::packed4,
                                               BufferLayout::packed8, BufferLayout::soa};
} // namespace

std::size_t in_bytes(BufferLayout l)
{
    return l == BufferLayout::vec4 ? 16 : 12;
}
std::size_t out_bytes(BufferLayout l)
{
    return l == BufferLayout::vec4 ? 32 : 24;
}
std::uint32_t per_invocation(BufferLayout l)
{
    return l == BufferLayout::packed4 ? 4 : l == BufferLayout::packed8 ? 8 : 1;
}

std::vector<float> buffer_words(BufferLayout l, const std::vector<glm::vec3>& n)
{
    const std::size_t N = n.size();
    std::vector<float> w(N * in_bytes(l) / 4, 0.0f);
    for (std::size_t i = 0; i < N; ++i)
        for (int c = 0; c < 3; ++c) {
            if (l == BufferLayout::vec4)
                w[4 * i + c] = n[i][c];
            else if (l == BufferLayout::soa)
                w[c * N + i] = n[i][c];
            else
                w[3 * i + c] = n[i][c];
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
    for (BufferLayout l : {BufferLayout::packed, BufferLayout::vec4, BufferLayout::soa})
        for (std::size_t c = 0; c < chunks_; ++c) {
            const std::vector<glm::vec3> part(normals_.begin() + c * chunk_, normals_.begin() + (c + 1) * chunk_);
            const auto words = buffer_words(l, part);
            ins_[l].push_back(device.make_buffer(words.size() * 4));
            ins_[l].back()->write(words.data(), words.size() * 4);
        }
}

gpu::Buffer* StreamRig::input(BufferLayout l, std::size_t c)
{
    return ins_[l == BufferLayout::packed4 || l == BufferLayout::packed8 ? BufferLayout::packed : l][c].get();
}

const gpu::BenchStreamKernel& StreamRig::kernel(BufferLayout l, int method, std::uint32_t local)
{
    const std::tuple key{int(l), method, local};
    if (const auto it = kernels_.find(key); it != kernels_.end()) return it->second;
    const gpu::SpecConstant c[] = {
        {0, local}, {1, std::uint32_t(std::max(method, 0))}, {2, std::uint32_t(l)}, {3, std::uint32_t(method < 0)}};
    return kernels_.try_emplace(key, device_, c).first->second;
}

// Push words: first invocation, count; split where the device's group-count
// limit requires.
std::vector<gpu::Dispatch> StreamRig::dispatches(BufferLayout l, int method, std::uint32_t local, gpu::Buffer* src,
                                                 gpu::Buffer* dst, std::size_t count)
{
    return kernel(l, method, local)
        .split({src, dst}, count / per_invocation(l), local, device_.info().max_group_count_x,
               {0, std::uint32_t(count)});
}

std::vector<gpu::Dispatch> StreamRig::all(BufferLayout l, int method, std::uint32_t local)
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
float output_component(BufferLayout l, const std::vector<float>& got, std::size_t chunk, std::size_t i, std::size_t c)
{
    return l == BufferLayout::vec4  ? got[8 * i + c + (c >= 3)]
           : l == BufferLayout::soa ? got[c * chunk + i]
                                    : got[6 * i + c];
}
} // namespace

// A fast wrong kernel proves nothing: this runs one shape, reads back the
// first buffer and compares it with the GLM reference under onb check's rule
// (bit for bit where the driver must match it, else the Vulkan bound), or
// the copy with its input.
void StreamRig::verify(BufferLayout l, int m, std::uint32_t local, json& verified, std::ostream& log)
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
        exact = bit_exact_required(mode);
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

// BufferLayout x workgroup size: copy and branchless, all interleaved in each
// round, so load that changes over time hits every shape alike.
json sweep_section(StreamRig& rig, Timer& timer, const std::vector<std::uint32_t>& sizes, int reps, json& fastest,
                   json& clock)
{
    std::vector<std::vector<gpu::Dispatch>> ks;
    for (BufferLayout l : all_buffer_layouts)
        for (std::uint32_t local : sizes)
            for (int m : {-1, int(Method::branchless)}) ks.push_back(rig.all(l, m, local));
    const auto ns = timer.interleaved(ks, reps);
    clock = timer.clock_json();
    json sweep = json::array();
    std::size_t k = 0;
    double best = 0;
    for (BufferLayout l : all_buffer_layouts)
        for (std::uint32_t local : sizes) {
            const std::size_t b = in_bytes(l) + out_bytes(l);
            json row = {{"layout", name(l)},
                        {"local_size", local},
                        {"per_invocation", per_invocation(l)},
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
    const auto words = buffer_words(shape.layout, scene);
    sin->write(words.data(), words.size() * 4);
    const auto ns = timer.interleaved(
        {rig.dispatches(shape.layout, int(Method::branchless), shape.local, sin.get(), sout.get(), S)},
        std::max(reps, 10));
    const Stats s = stats(ns[0]);
    return {{"clock", timer.clock_json()},  {"width", 1920},        {"height", 1080},     {"method", "branchless"},
            {"layout", name(shape.layout)}, {"ms", s.median / 1e6}, {"min", s.min / 1e6}, {"max", s.max / 1e6}};
}

} // namespace onb::study
