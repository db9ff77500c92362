// `onb accuracy`: the paper's error columns on the device.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "study/accuracy.hpp"
#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "io/output.hpp"
#include "io/text.hpp"

namespace onb::cli {

using study::Reduction;

namespace {

// "1000000000", "1e9", "2^30": a positive whole number of samples.
std::uint64_t parse_count(const std::string& flag, const std::string& s)
{
    std::uint64_t v = 0;
    std::size_t used = 0;
    try {
        if (auto caret = s.find('^'); caret != std::string::npos) {
            const unsigned long base = std::stoul(s.substr(0, caret), &used);
            if (used != caret || base != 2) throw std::invalid_argument(s);
            const unsigned long e = std::stoul(s.substr(caret + 1), &used);
            if (used != s.size() - caret - 1 || e > 40) throw std::invalid_argument(s);
            v = std::uint64_t(1) << e;
        } else {
            const double d = std::stod(s, &used);
            if (used != s.size() || !(d >= 1) || d > 0x1p40 || d != std::floor(d)) throw std::invalid_argument(s);
            v = std::uint64_t(d);
        }
    } catch (const std::logic_error&) {
        throw UsageError(flag + ": '" + s + "' is not a whole number of samples between 1 and 2^40");
    }
    return v;
}

std::vector<Method> methods_from(const std::string& s)
{
    if (s == "all") return {all_methods.begin(), all_methods.end()};
    if (s == "paper") return {paper_methods.begin(), paper_methods.end()};
    return {method_from("--method", s)};
}

// A bar on stderr, shown only on a terminal and only once a run has taken
// more than a second.
class Progress {
public:
    Progress() : start_(std::chrono::steady_clock::now()), tty_(isatty(STDERR_FILENO)) {}
    void update(double fraction)
    {
        if (!tty_) return;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        if (elapsed < 1.0) return;
        const int width = 40, filled = int(fraction * width);
        std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  %.0f s", filled,
                     "========================================", width - filled, "", 100 * fraction, elapsed);
        shown_ = true;
    }
    // Ends the bar's line, so that what is printed next starts on its own.
    void finish()
    {
        if (shown_) std::fputc('\n', stderr);
        shown_ = false;
    }
    ~Progress() { finish(); }

private:
    std::chrono::steady_clock::time_point start_;
    bool tty_;
    bool shown_ = false;
};

void print_table(std::ostream& out, const study::AccuracyResult& r, const study::AccuracyOptions& o)
{
    char line[256];
    std::snprintf(line, sizeof line,
                  "onb accuracy on %s: %" PRIu64 " samples per method, generator %s (seed %u), scored %s\n",
                  r.device.c_str(), o.samples, std::string(name(o.generator)).c_str(), o.seed,
                  r.reduction == Reduction::device      ? "on the device in double"
                  : o.reduction == Reduction::automatic ? "on the CPU in double (the device has no shaderFloat64)"
                                                        : "on the CPU in double");
    out << line;
    // In one pass every method's time is the pass's: it is printed once, below.
    std::snprintf(line, sizeof line, "%-16s %10s %13s %8s %9s  %-44s %8s\n", "method", "RMS error", "largest error",
                  "neg det", "nonfinite", "worst input", r.one_pass ? "" : "time");
    out << line;
    for (const auto& m : r.methods) {
        const std::string worst = "(" + io::format_floats(&m.worst_input.x, 3) + ")";
        char time[32] = "";
        if (!r.one_pass) std::snprintf(time, sizeof time, "%7.2fs", m.seconds);
        std::snprintf(line, sizeof line, "%-16s %10.3e %13.3e %8" PRIu64 " %9" PRIu64 "  %-44s %8s\n",
                      std::string(name(m.method)).c_str(), m.rms, m.max_error, m.negative_det, m.nonfinite,
                      worst.c_str(), time);
        out << line;
    }
    if (r.one_pass && !r.methods.empty()) {
        std::snprintf(line, sizeof line, "time: %.2f s for %zu method%s in one pass (each vector made once)\n",
                      r.methods.front().seconds, r.methods.size(), r.methods.size() == 1 ? "" : "s");
        out << line;
    }
}

void add_generator(CLI::App* sub, Generator& generator)
{
    std::vector<std::pair<std::string, Generator>> generators;
    for (Generator g : {Generator::double_rounded, Generator::float_angles, Generator::gaussian})
        generators.emplace_back(name(g), g);
    add_choice(
        sub, "--generator", generator, generators,
        [](const std::string& s) { return "unknown generator '" + s + "' (double, float-angles, gaussian)"; },
        "double (drawn in double, rounded), float-angles (z and phi in float), gaussian (normalised "
        "float Gaussian)");
}

void add_reduction(CLI::App* sub, Reduction& reduction)
{
    add_choice(
        sub, "--reduction", reduction,
        {{"auto", Reduction::automatic}, {"device", Reduction::device}, {"cpu", Reduction::cpu}},
        [](const std::string& s) { return "unknown '" + s + "' (auto, device, cpu)"; },
        "auto, device (needs shaderFloat64) or cpu");
}

} // namespace

Action register_accuracy(CLI::App& app)
{
    struct Flags {
        std::string samples = "1e9", method = "paper", json, device;
        Generator generator = Generator::double_rounded;
        Reduction reduction = Reduction::automatic;
        std::uint32_t seed = 1;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("accuracy", "the paper's RMS and largest error over N random unit vectors");
    sub->add_option("--samples", f->samples, "unit vectors per method (1e9, 2^24, 1000)")->capture_default_str();
    sub->add_option("--method", f->method, method_names() + "; 'paper' (the rows of Table 1) or 'all'")
        ->capture_default_str();
    add_generator(sub, f->generator);
    sub->add_option("--seed", f->seed, "generator seed")->capture_default_str();
    add_reduction(sub, f->reduction);
    sub->add_option("--json", f->json, "also write the results as JSON to this file");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        study::AccuracyOptions o;
        o.samples = parse_count("--samples", f->samples);
        o.methods = methods_from(f->method);
        o.seed = f->seed;
        o.generator = f->generator;
        o.reduction = f->reduction;
        // Ctrl-C from here on stops the run between batches (unless the
        // process was started with it ignored). Its handler is in place
        // before the output's temporary file exists, so no signal can land
        // between the two: tests/signal_test.sh signals as soon as the file
        // appears.
        const StopRequest stop({SIGINT});
        o.stop = stop.flag();
        std::unique_ptr<io::AtomicOutput> json;
        if (!f->json.empty()) json = std::make_unique<io::AtomicOutput>(f->json); // fail before the run
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});

        Progress progress;
        o.progress = [&progress](double x) { progress.update(x); };
        const study::AccuracyResult r = study::run_accuracy(*device, o);
        progress.finish();
        if (r.interrupted) {
            std::fprintf(stderr, "onb: accuracy interrupted; no results written\n");
            return exit_interrupted;
        }
        print_table(std::cout, r, o);
        if (json) {
            json->stream() << to_json(r, o);
            json->commit();
        }
        return 0;
    };
}

} // namespace onb::cli
