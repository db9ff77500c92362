// `onb bench`: timings on the device and the CPU, as JSON (see bench.hpp).
#include <fstream>
#include <iostream>
#include <memory>

#include "study/bench.hpp"
#include "cli/commands.hpp"
#include "io/output.hpp"
#include "io/text.hpp"

namespace onb::cli {

namespace {

// `--check FILE`: the guard bench::run applies to its own figures.
int check_file(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw io::InputError(path + ": cannot read");
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw io::InputError(path + ": not a JSON object");
    try {
        study::refuse_implausible(j);
    } catch (const nlohmann::json::exception& e) {
        throw io::InputError(path + ": not an onb bench document (" + e.what() + ")");
    }
    std::cout << path << ": no physically impossible figure\n";
    return 0;
}

} // namespace

Action register_bench(CLI::App& app)
{
    struct Flags {
        std::string json, device, cpubench, check;
        bool quick = false, no_cpu = false, no_alu = false;
        std::size_t count = 0;
        int reps = 0;
        std::uint32_t seed = 1;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("bench", "time every method on the device (streaming, ALU-bound, scene-sized, "
                                            "layout sweep) and on the CPU (tools/cpubench)");
    sub->add_option("--json", f->json, "write the results here as JSON (default: standard output)");
    sub->add_flag("--quick", f->quick, "small sizes and few repetitions, for CI (seconds)");
    sub->add_option("--count", f->count, "streaming normals (default 2^24, --quick 2^16), ~190 B each resident")
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(4096), std::size_t(1) << 28));
    sub->add_option("--reps", f->reps, "timed repetitions (default 10, --quick 3)")
        ->transform(count_notation())
        ->check(CLI::Range(1, 1000));
    sub->add_option("--seed", f->seed, "seed of the normals (device and CPU get the same)")->capture_default_str();
    sub->add_flag("--no-cpu", f->no_cpu, "skip the CPU benchmark (e.g. to sweep LP_NUM_THREADS)");
    sub->add_flag("--no-alu", f->no_alu,
                  "skip the ALU-bound section (where the methods cost less than the device's noise: SwiftShader)");
    sub->add_option("--cpubench", f->cpubench, "folder of the cpubench builds (default: this build's)");
    sub->add_option("--check", f->check,
                    "only check a saved bench JSON for physically impossible figures (exit 4 naming them)");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        if (!f->check.empty()) return check_file(f->check);
        // Open the output first: an unwritable path fails before minutes of work.
        std::unique_ptr<io::AtomicOutput> out;
        if (!f->json.empty()) out = std::make_unique<io::AtomicOutput>(f->json);
        study::BenchOptions o;
        o.device = f->device;
        o.quick = f->quick;
        o.count = f->count;
        o.reps = f->reps;
        o.seed = f->seed;
        o.cpu = !f->no_cpu;
        o.alu = !f->no_alu;
        o.cpubench_dir = f->cpubench;
        std::ostream& log = out ? std::cout : std::cerr;
        const auto j = study::run_bench(o, log);
        study::print_bench_table(log, j);
        if (out) {
            out->stream() << j.dump(2) << '\n';
            out->commit();
        } else {
            std::cout << j.dump(2) << '\n';
        }
        return 0;
    };
}

} // namespace onb::cli
