// bench_cpu.cpp — `onb bench`'s CPU sections: native memcpy of the copy
// kernel's bytes (the memory limit), and the GLM reference built by g++ and
// clang (tools/cpubench, run as subprocesses).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include <unistd.h>

#include "study/bench_common.hpp"

#ifndef ONB_CPUBENCH_DIR
#define ONB_CPUBENCH_DIR ""
#endif

namespace onb::study {

namespace {

// Native memcpy on `threads` threads, each its slice, moving what the copy
// kernel moves: `bytes` read from one buffer, twice as many written to
// another (each input slice copied to both halves of its output slice), so
// the bytes and the footprint match. Median/min/max seconds over `reps`
// after one warm-up.
Stats memcpy_seconds(std::size_t bytes, unsigned threads, int reps)
{
    std::vector<char> src(bytes, 1), dst(2 * bytes, 0);
    std::vector<double> s;
    for (int r = -1; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < threads; ++t)
            pool.emplace_back([&, t] {
                const std::size_t lo = bytes * t / threads, hi = bytes * (t + 1) / threads;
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

// Native memcpy of the same bytes as the copy kernel (12 B read and 24 B
// written per frame, same footprint), GB/s counted the same way.
json memcpy_section(std::size_t n, int reps)
{
    const std::size_t bytes = n * in_bytes(BufferLayout::packed);
    const unsigned all = std::max(1u, std::thread::hardware_concurrency());
    json m;
    m["bytes_read"] = bytes;
    m["bytes_written"] = 2 * bytes;
    for (unsigned t : {1u, all}) {
        const Stats s = memcpy_seconds(bytes, t, reps);
        m[t == 1 ? "one_thread" : "all_threads"] = {{"threads", t},
                                                    {"gb_per_s", 3.0 * double(bytes) / s.median / 1e9},
                                                    {"ns_per_frame", s.median * 1e9 / double(n)},
                                                    {"seconds", s.median},
                                                    {"min", s.min},
                                                    {"max", s.max}};
        if (all == 1) break;
    }
    if (!m.contains("all_threads")) m["all_threads"] = m["one_thread"];
    return m;
}

// The GLM reference over the same normals (same seed and count), g++ and
// clang, scalar and vectorised, one thread and all.
json cpu_section(const BenchOptions& o, std::size_t n, std::ostream& log)
{
    json cpu = json::object();
    if (!o.cpu) {
        cpu["skipped"] = "--no-cpu";
        return cpu;
    }
    log << "cpu\n" << std::flush;
    std::string dir = o.cpubench_dir;
    if (dir.empty())
        if (const char* e = std::getenv("ONB_CPUBENCH_DIR")) dir = e;
    if (dir.empty()) dir = ONB_CPUBENCH_DIR;
    int missing = 0, total = 0;
    for (const char* compiler : {"gcc", "clang"})
        for (const char* variant : {"scalar", "vec"}) {
            const auto exe = std::filesystem::path(dir) / compiler / (std::string("cpubench_") + variant);
            const std::string key = std::string(compiler == std::string("gcc") ? "g++" : "clang") + " " + variant;
            ++total;
            if (!std::filesystem::exists(exe)) {
                cpu[key] = {{"error", "not built: " + exe.string()}};
                ++missing;
                continue;
            }
            cpu[key] = run_cpubench(exe, n, o.seed, o.quick ? 2 : 5, o.quick, log);
        }
    // Said on stderr too: an installed onb has no build folder, and a JSON
    // entry alone goes unnoticed.
    if (missing) {
        // In onb's own build tree the fix is one build command; elsewhere
        // the benchmarks are in some build tree or nowhere.
        const std::string fix = dir == ONB_CPUBENCH_DIR
                                    ? "build them: cmake --build " + std::filesystem::path(dir).parent_path().string() +
                                          " --target cpubench"
                                    : "build them in onb's build tree (cmake --build BUILD --target cpubench) and "
                                      "pass --cpubench BUILD/cpubench";
        std::cerr << "onb bench: " << missing << " of " << total << " CPU benchmarks not built in " << dir
                  << " (their JSON entries say 'not built'; " << fix << "; or --no-cpu)\n";
    }
    return cpu;
}

} // namespace onb::study
