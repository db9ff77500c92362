#include "study/accuracy.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

#include "study/compare.hpp"
#include "onb/metrics.hpp"
#include "gpu/frames_kernel.hpp"
#include "io/text.hpp"
#include "gpu/kernels.hpp"

namespace onb::study {
namespace {

// Mirrors of the kernel's std430 structs.
struct Partial {
    double sum_squared;
    double max_error;
    std::uint32_t worst_lo, worst_hi, negative_det, nonfinite;
    float worst_input[4];
};
static_assert(sizeof(Partial) == 48);
struct Dump {
    float n[4];
    float b1[4]; // [3]: index_lo bits
    float b2[4]; // [3]: index_hi bits
};
static_assert(sizeof(Dump) == 48);

constexpr std::uint32_t local_size = 64;
constexpr std::uint32_t items = 256;
static_assert(items % 32 == 0 && items <= 256, "onb_accuracy.comp marks an invocation's samples in 8 words of 32 bits");
constexpr std::uint32_t dump_stride = 1u << 16;
constexpr std::uint32_t groups_per_dispatch = 512;
constexpr std::uint32_t dispatches_per_batch = 8;
constexpr std::uint64_t samples_per_dispatch = std::uint64_t(groups_per_dispatch) * local_size * items;
// The kernel takes a dispatch's high index word as uniform: no dispatch may
// cross a multiple of 2^32 samples, so all but the last are this size and
// this size divides 2^32.
static_assert((std::uint64_t(1) << 32) % samples_per_dispatch == 0);

// Running totals; merged in index order so results do not depend on timing.
struct Totals {
    double sum_squared = 0;
    double max_error = -1;
    std::uint64_t worst_index = 0;
    glm::vec3 worst_input{0.0f};
    std::uint64_t negative_det = 0, nonfinite = 0, count = 0;

    void add(double sum, double max, std::uint64_t worst, glm::vec3 input, std::uint64_t neg, std::uint64_t nonfin)
    {
        sum_squared += sum;
        if (max > max_error) {
            max_error = max;
            worst_index = worst;
            worst_input = input;
        }
        negative_det += neg;
        nonfinite += nonfin;
    }
};

void finish(MethodAccuracy& m, const Totals& t, std::uint64_t samples)
{
    m.samples = samples;
    const std::uint64_t finite = samples - t.nonfinite;
    m.rms = finite ? std::sqrt(t.sum_squared / double(finite)) : 0.0;
    m.max_error = std::max(0.0, t.max_error);
    m.worst_index = t.worst_index;
    m.worst_input = t.worst_input;
    m.negative_det = t.negative_det;
    m.nonfinite = t.nonfinite;
}

bool same_bits(const float* a, const float* b, int n)
{
    return std::memcmp(a, b, sizeof(float) * std::size_t(n)) == 0;
}

// The device's dumped samples against the CPU: the generator must give the
// same vector (bit for bit on lavapipe, within 8 float ulps elsewhere, where
// sqrt and division may be approximate), and the frame of that vector must
// agree with the reference under the check's tolerance.
std::uint64_t verify_dumps(const std::vector<Dump>& dumps, std::size_t used, const gpu::DeviceInfo& info, Method method,
                           const AccuracyOptions& o)
{
    const ToleranceMode mode = tolerance_mode(info);
    Normals normals;
    gpu::Frames frames;
    std::vector<std::uint64_t> indices; // the sample each dump holds
    for (std::size_t i = 0; i < used; ++i) {
        const Dump& d = dumps[i];
        std::uint32_t lo, hi;
        std::memcpy(&lo, &d.b1[3], 4);
        std::memcpy(&hi, &d.b2[3], 4);
        const std::uint64_t index = (std::uint64_t(hi) << 32) | lo;
        const glm::vec3 cpu = generate(o.generator, o.seed, index);
        const glm::vec3 dev(d.n[0], d.n[1], d.n[2]);
        const bool same = info.is_exact_cpu_driver()
                              ? same_bits(&cpu.x, d.n, 3)
                              : glm::all(glm::lessThanEqual(glm::abs(cpu - dev), glm::vec3(8 * 0x1p-24f)));
        if (!same)
            throw gpu::Error("accuracy: the device generated (" + io::format_floats(d.n, 3) + ") for sample " +
                             std::to_string(index) + ", the CPU (" + io::format_floats(&cpu.x, 3) + ")");
        normals.push_back(dev);
        indices.push_back(index);
        frames.push_back({{d.b1[0], d.b1[1], d.b1[2]}, {d.b2[0], d.b2[1], d.b2[2]}});
    }
    const Agreement a = compare(method, normals, frames, mode);
    if (a.beyond_tolerance)
        throw gpu::Error("accuracy: device frame of sample " + std::to_string(indices[a.first_beyond]) + " (" +
                         std::string(name(method)) + ") disagrees with the CPU reference");
    return used;
}

bool stopped(const AccuracyOptions& o)
{
    return o.stop && o.stop->load();
}

// The methods' ids as the kernel's METHOD_MASK, and each method's slot (its
// rank in the mask) in the kernel's per-invocation partials and dumps.
std::uint32_t method_mask(const std::vector<Method>& methods)
{
    std::uint32_t mask = 0;
    for (Method m : methods) mask |= 1u << std::uint32_t(m);
    return mask;
}

std::uint32_t method_rank(std::uint32_t mask, Method m)
{
    return std::uint32_t(std::popcount(mask & ((1u << std::uint32_t(m)) - 1u)));
}

// Adds the partials of the method of rank `rank` (of `methods`) from one
// batch to its totals, in index order.
void fold_partials(const std::vector<Partial>& partials, const std::vector<gpu::Dispatch>& batch, std::size_t methods,
                   std::uint32_t rank, Totals& t)
{
    for (std::size_t d = 0; d < batch.size(); ++d) {
        for (std::uint32_t g = 0; g < batch[d].groups * local_size; ++g) {
            const std::size_t invocation = std::size_t(d) * groups_per_dispatch * local_size + g;
            const Partial& p = partials[invocation * methods + rank];
            const std::uint64_t worst = (std::uint64_t(p.worst_hi) << 32) | p.worst_lo;
            t.add(p.sum_squared, p.max_error, worst, {p.worst_input[0], p.worst_input[1], p.worst_input[2]},
                  p.negative_det, p.nonfinite);
        }
    }
}

// All methods in one pass over the samples: each vector is made once and
// scored by every method (the generator is half the kernel's time).
void run_on_device(gpu::Device& device, const AccuracyOptions& o, std::vector<MethodAccuracy>& out, bool& interrupted)
{
    const std::uint32_t mask = method_mask(o.methods);
    const auto methods = std::size_t(std::popcount(mask));
    // Where the device rounds as the CPU does, the kernel takes the shortcuts
    // EXACT_DRIVER names; one of them leaves the worst samples' inputs to the
    // host, whose generator is the device's there, bit for bit (verify_dumps
    // checks it).
    const bool exact = o.exact_driver_shortcuts && device.info().is_exact_cpu_driver();
    const gpu::SpecConstant constants[] = {{0, local_size}, {2, std::uint32_t(o.generator)},
                                           {3, items},      {4, dump_stride},
                                           {5, mask},       {6, exact ? 1u : 0u}};
    const gpu::AccuracyKernel kernel(device, constants);
    const std::size_t invocation_slots = std::size_t(groups_per_dispatch) * local_size * dispatches_per_batch;
    const std::size_t dump_points = (samples_per_dispatch / dump_stride + 1) * dispatches_per_batch;
    auto partials = device.make_buffer(invocation_slots * methods * sizeof(Partial));
    auto dumps = device.make_buffer(dump_points * methods * sizeof(Dump));
    std::vector<Partial> host_partials(invocation_slots * methods);
    std::vector<Dump> host_dumps(dump_points * methods), method_dumps;
    std::vector<Totals> totals(out.size());
    std::uint64_t next = 0;
    while (next < o.samples) {
        if (stopped(o)) {
            interrupted = true;
            return;
        }
        std::vector<gpu::Dispatch> batch;
        std::size_t dump_used = 0;
        for (std::uint32_t d = 0; d < dispatches_per_batch && next < o.samples; ++d) {
            const std::uint64_t count = std::min(samples_per_dispatch, o.samples - next);
            const auto groups = std::uint32_t((count + local_size * items - 1) / (local_size * items));
            batch.push_back(
                kernel.dispatch({partials.get(), dumps.get()},
                                {o.seed, std::uint32_t(next), std::uint32_t(next >> 32), std::uint32_t(count),
                                 d * groups_per_dispatch * local_size, std::uint32_t(dump_used)},
                                groups));
            dump_used += (count + dump_stride - 1) / dump_stride;
            next += count;
        }
        device.run(batch);
        partials->read(host_partials.data(), host_partials.size() * sizeof(Partial));
        dumps->read(host_dumps.data(), dump_used * methods * sizeof(Dump));
        for (std::size_t i = 0; i < out.size(); ++i) {
            const std::uint32_t rank = method_rank(mask, out[i].method);
            fold_partials(host_partials, batch, methods, rank, totals[i]);
            method_dumps.clear();
            for (std::size_t k = 0; k < dump_used; ++k) method_dumps.push_back(host_dumps[k * methods + rank]);
            out[i].verified += verify_dumps(method_dumps, dump_used, device.info(), out[i].method, o);
        }
        if (o.progress) o.progress(double(next) / double(o.samples));
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (exact && totals[i].nonfinite < o.samples)
            totals[i].worst_input = generate(o.generator, o.seed, totals[i].worst_index);
        finish(out[i], totals[i], o.samples);
    }
}

void run_with_cpu_scoring(gpu::Device& device, const AccuracyOptions& o, MethodAccuracy& out, double done_before,
                          double total, bool& interrupted)
{
    gpu::FramesKernel runner(device);
    const std::uint64_t chunk = std::uint64_t(1) << 20;
    Totals totals;
    Normals normals;
    for (std::uint64_t next = 0; next < o.samples; next += chunk) {
        if (stopped(o)) {
            interrupted = true;
            return;
        }
        const std::uint64_t count = std::min(chunk, o.samples - next);
        normals.resize(count);
        for (std::uint64_t i = 0; i < count; ++i) normals[i] = generate(o.generator, o.seed, next + i);
        const gpu::Frames frames = runner.compute(out.method, normals);
        ErrorStats s;
        for (std::uint64_t i = 0; i < count; ++i) s.add(normals[i], frames[i].b1, frames[i].b2);
        totals.add(s.sum_squared, s.count > s.nonfinite ? s.max_error : -1, next + s.worst, normals[s.worst],
                   s.negative_det, s.nonfinite);
        // The frames are the device's; the first of each chunk is checked
        // against the reference like the fused kernel's dumps.
        const Agreement a =
            compare(out.method, Normals{normals[0]}, gpu::Frames{frames[0]}, tolerance_mode(device.info()));
        if (a.beyond_tolerance) throw gpu::Error("accuracy: device frame disagrees with the CPU reference");
        out.verified++;
        if (o.progress) o.progress((done_before + double(next + count)) / total);
    }
    finish(out, totals, o.samples);
}

} // namespace

AccuracyResult run_accuracy(gpu::Device& device, const AccuracyOptions& o)
{
    AccuracyResult r;
    r.device = device.info().name;
    r.reduction = o.reduction;
    if (r.reduction == Reduction::automatic) r.reduction = device.info().float64 ? Reduction::device : Reduction::cpu;
    if (r.reduction == Reduction::device && !device.info().float64)
        throw gpu::Error("Vulkan device '" + device.info().name +
                         "' has no shaderFloat64, needed to score on the device (use --reduction cpu)");
    std::vector<MethodAccuracy> methods;
    for (Method m : o.methods) {
        if (std::find_if(methods.begin(), methods.end(), [m](const auto& x) { return x.method == m; }) == methods.end())
            methods.push_back({.method = m});
    }
    const auto start = std::chrono::steady_clock::now();
    if (r.reduction == Reduction::device) {
        // One pass for all methods: each method's time is the pass's.
        run_on_device(device, o, methods, r.interrupted);
        if (r.interrupted) return r;
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        for (auto& m : methods) m.seconds = seconds;
        r.methods = methods;
        r.one_pass = true;
        return r;
    }
    const double total = double(o.samples) * double(methods.size());
    double done = 0;
    for (auto& out : methods) {
        const auto method_start = std::chrono::steady_clock::now();
        run_with_cpu_scoring(device, o, out, done, total, r.interrupted);
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - method_start).count();
        if (r.interrupted) break;
        r.methods.push_back(out);
        done += double(o.samples);
    }
    return r;
}

std::string to_json(const AccuracyResult& r, const AccuracyOptions& o)
{
    nlohmann::ordered_json j;
    j["device"] = r.device;
    j["samples"] = o.samples;
    j["generator"] = std::string(name(o.generator));
    j["seed"] = o.seed;
    j["reduction"] = r.reduction == Reduction::device ? "device-fp64" : "cpu";
    j["one_pass"] = r.one_pass; // then each method's "seconds" is the whole pass's
    auto& methods = j["methods"];
    methods = nlohmann::ordered_json::object();
    for (const auto& m : r.methods) {
        methods[std::string(name(m.method))] = {
            {"rms", m.rms},
            {"max", m.max_error},
            {"negative_det", m.negative_det},
            {"nonfinite", m.nonfinite},
            {"worst_input", {m.worst_input.x, m.worst_input.y, m.worst_input.z}},
            {"worst_index", m.worst_index},
            {"verified_samples", m.verified},
            {"seconds", m.seconds},
        };
    }
    return j.dump(2) + "\n";
}

} // namespace onb::study
