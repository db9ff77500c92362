// cpubench — every method of the GLM reference (src/onb/onb.hpp) in a plain
// loop over N normals, frames stored to memory, timed with Google Benchmark
// on one thread and on all cores (each thread its own slice). The normals are
// the ones `onb bench` gives the device: uniform_direction(seed, i), float.
//   cpubench_<scalar|vec> --n=N --seed=S [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "onb/method.hpp"
#include "vectors/random.hpp"

namespace {

std::vector<glm::vec3> normals;
std::vector<onb::Basis<float>> frames;

// The method is a template argument, so the table's formula pointer is a
// constant and the loop body is the method alone, as in the paper's timing loop.
template <onb::Method M>
void loop(std::size_t lo, std::size_t hi)
{
    constexpr onb::Formula<float> formula = onb::info(M).f32;
    const glm::vec3* n = normals.data();
    onb::Basis<float>* f = frames.data();
    for (std::size_t i = lo; i < hi; ++i) formula(n[i], f[i].b1, f[i].b2);
}

using Loop = void (*)(std::size_t, std::size_t);

template <std::size_t... I>
Loop loop_for(onb::Method m, std::index_sequence<I...>)
{
    Loop r = nullptr;
    ((m == onb::all_methods[I] ? (r = loop<onb::all_methods[I]>) : r), ...);
    return r;
}

Loop loop_for(onb::Method m)
{
    return loop_for(m, std::make_index_sequence<onb::all_methods.size()>{});
}

void frames_bench(benchmark::State& state, Loop body)
{
    const std::size_t n = normals.size(), t = std::size_t(state.threads()), k = std::size_t(state.thread_index());
    const std::size_t lo = n * k / t, hi = n * (k + 1) / t;
    for (auto _ : state) {
        body(lo, hi);
        benchmark::ClobberMemory();
    }
    // Summed over threads and divided by wall time: frames per second overall.
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(hi - lo));
}

bool take(const char* arg, const char* flag, unsigned long long& value)
{
    const std::size_t len = std::strlen(flag);
    if (std::strncmp(arg, flag, len) != 0) return false;
    char* end = nullptr;
    value = std::strtoull(arg + len, &end, 10);
    if (end == arg + len || *end) {
        std::fprintf(stderr, "cpubench: bad %s\n", arg);
        std::exit(2);
    }
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    unsigned long long n = 1 << 24, seed = 1;
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i)
        if (!take(argv[i], "--n=", n) && !take(argv[i], "--seed=", seed)) rest.push_back(argv[i]);
    int rest_argc = int(rest.size());
    benchmark::Initialize(&rest_argc, rest.data());
    if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 2;

    normals.resize(n);
    frames.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        normals[i] = glm::vec3(onb::uniform_direction(std::uint32_t(seed), std::uint32_t(i)));

    benchmark::AddCustomContext("compiler", ONB_CPUBENCH_COMPILER);
    benchmark::AddCustomContext("flags", ONB_CPUBENCH_FLAGS);
    benchmark::AddCustomContext("n", std::to_string(n));
    const int all = int(std::max(1u, std::thread::hardware_concurrency()));
    for (onb::Method m : onb::all_methods) {
        auto* b =
            benchmark::RegisterBenchmark(("frames/" + std::string(onb::name(m))).c_str(), frames_bench, loop_for(m));
        b->UseRealTime()->Unit(benchmark::kMillisecond)->Threads(1);
        if (all > 1) b->Threads(all);
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
