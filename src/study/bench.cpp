// bench.cpp — `onb bench`: runs the sections (bench_stream.cpp, bench_alu.cpp,
// bench_cpu.cpp) in order and folds them, with the device and the targets'
// ratios, into one JSON document.
#include "study/bench.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "gpu/graphics.hpp"
#include "onb/method.hpp"
#include "study/bench_common.hpp"
#include "study/bench_fragment.hpp"

namespace onb::study {

const char* name(BufferLayout l)
{
    switch (l) {
    case BufferLayout::packed: return "packed";
    case BufferLayout::vec4: return "vec4";
    case BufferLayout::packed4: return "packed4";
    case BufferLayout::soa: return "soa";
    case BufferLayout::packed8: return "packed8";
    }
    return "?";
}

namespace {

constexpr std::uint32_t local_sizes[] = {32, 64, 128, 256, 512, 1024};

json device_header(const gpu::DeviceInfo& info)
{
    json j;
    j["device"] = info.name;
    j["driver"] = info.driver;
    j["device_type"] = info.type;
    j["api_version"] = info.api_version;
    j["subgroup_size"] = info.subgroup_size;
    j["timestamp_period_ns"] = info.timestamp_period_ns;
    if (const char* t = std::getenv("LP_NUM_THREADS")) j["lp_num_threads"] = t;
    j["host_threads"] = std::thread::hardware_concurrency();
    j["max_local_size"] = info.max_local_size_x;
    return j;
}

// The targets, as ratios from this run.
json target_ratios(const json& j)
{
    json r;
    const json& s = j["streaming"];
    const json& alu = j["alu"];
    const json& cpu = j["cpu"];
    const bool alu_ran = !alu.contains("skipped");
    const auto ns = [](const json& row) { return row["ns_per_frame"].get<double>(); };
    const auto net = [](const json& row) { return row["net_ns_per_frame"].get<double>(); };
    r["branchless_vs_copy_throughput"] = ns(s["copy"]) / ns(s["branchless"]);
    if (alu_ran) {
        r["branchless_vs_frisvad_alu_net"] = net(alu["branchless"]) / net(alu["frisvad"]);
        r["continuous_vs_branchless_alu_net"] = net(alu["continuous"]) / net(alu["branchless"]);
    }
    r["continuous_vs_branchless_streaming"] = ns(s["continuous"]) / ns(s["branchless"]);
    r["copy_kernel_vs_memcpy_all_threads"] =
        s["copy"]["gb_per_s"].get<double>() / j["memcpy"]["all_threads"]["gb_per_s"].get<double>();
    // > 1: the device's streaming loop is faster than one CPU thread.
    for (const char* key : {"g++ vec", "g++ scalar", "clang vec", "clang scalar"})
        if (cpu.contains(key) && cpu[key].contains("threads") && cpu[key]["threads"].contains("1") &&
            cpu[key]["threads"]["1"].contains("branchless"))
            r[std::string("branchless_streaming_speedup_over_") + key + " 1 thread"] =
                ns(cpu[key]["threads"]["1"]["branchless"]) / ns(s["branchless"]);
    return r;
}

// Which clock timed each section (the detail is in each section's "clock").
json clocks(const json& j)
{
    json c;
    c["layouts"] = j["layouts_clock"].value("used", "?");
    for (const char* s : {"streaming", "streaming_bda", "scene", "alu"})
        if (j[s].contains("clock")) c[s] = j[s]["clock"].value("used", "?");
    c["tangent"] = j["tangent"].value("clock", json::object()).value("used", "?");
    return c;
}

// Before timing: copy and branchless in every layout at local size 32 (the
// most dispatches), and every method in the timed shape, against the reference.
json verify_kernels(StreamRig& rig, const Shape& shape, std::ostream& log)
{
    json verified;
    for (BufferLayout l :
         {BufferLayout::packed, BufferLayout::vec4, BufferLayout::packed4, BufferLayout::packed8, BufferLayout::soa})
        for (int m : {-1, int(Method::branchless)}) rig.verify(l, m, 32, verified, log);
    for (int m = -1; m < int(all_methods.size()); ++m) rig.verify(shape.layout, m, shape.local, verified, log);
    return verified;
}

// Half the device's largest heap; for a CPU device, whose "heap" is host
// memory it does not enforce (lavapipe reports 2 GiB whatever the machine
// has), half the memory the kernel reports available.
std::uint64_t memory_budget(const gpu::DeviceInfo& info)
{
    if (info.type != "cpu") return info.largest_device_heap / 2;
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    while (meminfo >> key >> kib)
        if (key == "MemAvailable:")
            return kib * 1024 / 2;
        else
            meminfo.ignore(256, '\n');
    return info.largest_device_heap / 2; // no /proc: the heap is all there is to go by
}

void refuse_what_cannot_fit(std::size_t count, const gpu::DeviceInfo& info)
{
    const std::uint64_t budget = memory_budget(info);
    if (std::uint64_t(count) * bench_bytes_per_normal <= budget) return;
    const std::uint64_t fits = budget / bench_bytes_per_normal;
    throw CountTooLarge(
        "--count " + std::to_string(count) + ": onb bench keeps about " + std::to_string(bench_bytes_per_normal) +
        " B a normal resident, " + std::to_string(std::uint64_t(count) * bench_bytes_per_normal >> 20) +
        " MiB, over the " + std::to_string(budget >> 20) + " MiB it may take on '" + info.name + "' (" +
        (info.type == "cpu" ? "half the memory the kernel reports available" : "half its largest heap") +
        "); at most " + std::to_string(fits) + " normals fit");
}

} // namespace

json run_bench(const BenchOptions& o, std::ostream& log)
{
    const bool quick = o.quick;
    const int reps = o.reps > 0 ? o.reps : quick ? 3 : 10;
    const std::size_t asked = o.count ? o.count : quick ? (std::size_t(1) << 16) : (std::size_t(1) << 24);

    auto device = gpu::Device::open(gpu::DeviceOptions{o.device, false});
    const auto& info = device->info();
    refuse_what_cannot_fit(asked, info);
    StreamRig rig(*device, asked, o.seed);
    Timer timer(*device);
    const std::size_t N = rig.count();
    json j = device_header(info);
    j["machine"] = machine_json(info);
    j["n"] = N;
    j["buffer_elements"] = rig.chunk();
    j["reps"] = reps;
    j["seed"] = o.seed;
    j["quick"] = quick;
    // The sweep's workgroup sizes this device takes (Vulkan promises 128), and
    // the default shape's size, lowered to fit where it must.
    std::vector<std::uint32_t> sizes;
    for (std::uint32_t l : local_sizes)
        if (l <= info.max_local_size_x) sizes.push_back(l);
    const Shape shape{default_buffer_layout,
                      default_local_size <= info.max_local_size_x ? default_local_size : sizes.back()};
    log << "onb bench on '" << info.name << "': " << N << " normals, " << reps << " repetitions\n" << std::flush;

    json verified = verify_kernels(rig, shape, log);
    log << "layout sweep\n" << std::flush;
    j["layouts"] = sweep_section(rig, timer, sizes, reps, j["sweep_fastest"], j["layouts_clock"]);
    j["verified"] = verified;
    log << "streaming (" << name(shape.layout) << ", local size " << shape.local << ")\n" << std::flush;
    j["streaming"] = streaming_section(rig, timer, shape, reps);
    j["memcpy"] = memcpy_section(N, reps);
    j["streaming_bda"] = bda_section(*device, rig, timer, shape, reps, j["memcpy"], j["verified"], log);
    j["scene"] = scene_section(*device, rig, timer, shape, reps);
    j["scene_ms"] = j["scene"]["ms"];
    if (o.alu) {
        log << "alu\n" << std::flush;
        j["alu"] = alu_section(*device, timer, o.seed, quick, reps);
    } else {
        j["alu"] = {{"skipped", "--no-alu"}};
    }
    log << "tangent frames (packed 4 B vs float 28 B)\n" << std::flush;
    j["tangent"] = tangent_section(*device, timer, o.seed, quick, reps, log);
    // On a device of its own, and last: once a render pass has bound a
    // framebuffer, llvmpipe bins every later timestamp into its tiles and
    // writes it only at the next flush, after the dispatch it should precede
    // (docs/bench.md), so compute timed on the same device afterwards would
    // measure nothing.
    log << "scene fragment pass\n" << std::flush;
    j["scene"]["fragment_pass"] = fragment_section(
        *gpu::Device::open(gpu::DeviceOptions{o.device, false, gpu::Offscreen::needs, {}}), std::max(reps, 10));
    j["cpu"] = cpu_section(o, N, log);
    j["timestamp_coverage"] = timer.coverage_json();
    j["ratios"] = target_ratios(j);
    j["clocks"] = clocks(j);
    j["machine"]["load_average_at_end"] = load_average();
    refuse_implausible(j);
    return j;
}

} // namespace onb::study
