// main.cpp — the `onb` command line. Each subcommand is a thin layer over the
// modules: the device layer, the vector sets, the runner and the reports.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "check.hpp"
#include "device.hpp"
#include "runner.hpp"
#include "vectors.hpp"

namespace {

// Exit codes: 0 fine, 1 the device disagreed with the reference (check
// failed), 2 a user error (flag, file), 3 the device or driver failed.
constexpr int exit_mismatch = 1;
constexpr int exit_usage = 2;
constexpr int exit_device = 3;

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

onb::Method method_from(const std::string& s)
{
    if (auto m = onb::parse_method(s)) return *m;
    std::string known;
    for (auto m : onb::all_methods) known += (known.empty() ? "" : ", ") + std::string(onb::name(m));
    throw UsageError("--method: unknown method '" + s + "' (known: " + known + ")");
}

int cmd_devices()
{
    for (const auto& d : onb::gpu::list_devices()) {
        std::printf("%u: %s\n", d.index, d.name.c_str());
        std::printf("   driver: %s\n   type: %s, Vulkan %s\n", d.driver.c_str(), d.type.c_str(),
                    d.api_version.c_str());
        std::printf("   subgroup size: %u, shaderFloat64: %s, shaderInt64: %s\n", d.subgroup_size,
                    d.float64 ? "yes" : "no", d.int64 ? "yes" : "no");
        std::printf("   timestampPeriod: %g ns, timestampValidBits: %u\n", d.timestamp_period_ns,
                    d.timestamp_valid_bits);
    }
    return 0;
}

// Writes to `path` through a temporary file beside it, renamed when complete,
// so a failure leaves no partial output.
class AtomicOutput {
public:
    explicit AtomicOutput(std::string path) : path_(std::move(path)), tmp_(path_ + ".onb-partial")
    {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (fs::is_directory(path_, ec)) throw UsageError(path_ + ": is a directory, cannot write output there");
        out_.open(tmp_, std::ios::binary | std::ios::trunc);
        if (!out_) throw UsageError(path_ + ": cannot write output (" + std::strerror(errno) + ")");
    }
    ~AtomicOutput()
    {
        if (!committed_) {
            out_.close();
            std::remove(tmp_.c_str());
        }
    }
    std::ostream& stream() { return out_; }
    void commit()
    {
        out_.close();
        if (!out_ || std::rename(tmp_.c_str(), path_.c_str()) != 0)
            throw UsageError(path_ + ": cannot write output (" + std::strerror(errno) + ")");
        committed_ = true;
    }

private:
    std::string path_, tmp_;
    std::ofstream out_;
    bool committed_ = false;
};

int cmd_frames(const std::string& method_name, const std::string& input, const std::string& output,
               const std::string& device_selector)
{
    const onb::Method method = method_from(method_name);
    onb::VectorReader reader(input); // opens (or fails) before the device starts
    auto device = onb::gpu::Device::open({device_selector, false});
    onb::FrameRunner runner(*device);
    AtomicOutput out(output);
    onb::Normals chunk;
    std::string line;
    while (reader.next(chunk, std::size_t(1) << 20)) {
        const onb::Frames frames = runner.compute(method, chunk);
        for (const auto& f : frames) {
            line = onb::format_floats(&f.b1.x, 6);
            line += '\n';
            out.stream() << line;
        }
    }
    out.commit();
    return 0;
}

int cmd_check(const std::string& device_selector, std::size_t count, std::uint32_t seed, bool validation)
{
    auto device = onb::gpu::Device::open({device_selector, validation});
    onb::FrameRunner runner(*device);
    onb::CheckOptions options;
    options.uniform_count = count;
    options.seed = seed;
    const auto rows = onb::run_check(runner, device->info(), options);
    onb::print_check(std::cout, device->info(), onb::tolerance_mode(device->info()), rows);
    std::size_t failed = 0;
    for (const auto& r : rows) failed += !r.pass;
    if (validation && device->validation_messages()) {
        std::cout << "validation layer: " << device->validation_messages() << " messages\n";
        return exit_mismatch;
    }
    std::cout << (failed ? std::to_string(failed) + " of " + std::to_string(rows.size()) +
                               " method/set pairs disagree with the reference beyond tolerance\n"
                         : "all " + std::to_string(rows.size()) +
                               " method/set pairs agree with the reference within tolerance\n");
    return failed ? exit_mismatch : 0;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"onb: orthonormal bases from one unit vector, on a Vulkan device, checked against a CPU reference"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(ONB_VERSION));

    std::string device_selector;
    auto add_device = [&](CLI::App* sub) {
        sub->add_option("--device", device_selector,
                        "device index or name substring (default: lavapipe; see 'onb devices')");
    };

    auto* devices = app.add_subcommand("devices", "list the Vulkan devices");

    std::string method = "branchless", input, output;
    auto* frames = app.add_subcommand("frames", "compute frames on the device for a file of vectors");
    frames->add_option("--method", method, "branchless, revised, frisvad, hughes-moller, frisvad-max, stark, continuous")
        ->capture_default_str();
    frames->add_option("--input", input, "text file: one vector per line, three numbers")->required();
    frames->add_option("--output", output, "text file: six numbers per line (b1, b2)")->required();
    add_device(frames);

    std::size_t count = std::size_t(1) << 20;
    std::uint32_t seed = 1;
    bool validation = false;
    auto* check = app.add_subcommand("check", "every method over every built-in set, device against reference");
    check->add_option("--count", count, "uniform directions in the random set")
        ->capture_default_str()
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 30));
    check->add_option("--seed", seed, "seed of the random set")->capture_default_str();
    check->add_flag("--validation", validation, "run with the Vulkan validation layer; any message fails");
    add_device(check);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string what = e.what();
        std::fprintf(stderr, "onb: %s (see 'onb --help')\n", what.c_str());
        return exit_usage;
    }

    try {
        if (*devices) return cmd_devices();
        if (*frames) return cmd_frames(method, input, output, device_selector);
        if (*check) return cmd_check(device_selector, count, seed, validation);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "onb: %s\n", e.what());
        return exit_usage;
    } catch (const onb::InputError& e) {
        std::fprintf(stderr, "onb: %s\n", e.what());
        return exit_usage;
    } catch (const onb::gpu::Error& e) {
        std::fprintf(stderr, "onb: %s\n", e.what());
        return exit_device;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "onb: out of memory\n");
        return exit_device;
    }
    return exit_usage;
}
