// `onb devices`, `onb frames`, `onb check`.
#include <cstdio>
#include <iostream>
#include <memory>

#include "study/check.hpp"
#include "cli/commands.hpp"
#include "gpu/device.hpp"
#include "io/output.hpp"
#include "gpu/runner.hpp"
#include "vectors/sets.hpp"
#include "io/text.hpp"

namespace onb::cli {

Action register_devices(CLI::App& app)
{
    auto* sub = app.add_subcommand("devices", "list the Vulkan devices");
    return [sub] {
        if (!*sub) return -1;
        for (const auto& d : gpu::list_devices()) {
            std::printf("%u: %s\n", d.index, d.name.c_str());
            std::printf("   driver: %s\n   type: %s, Vulkan %s\n", d.driver.c_str(), d.type.c_str(),
                        d.api_version.c_str());
            std::printf("   subgroup size: %u, shaderFloat64: %s, shaderInt64: %s\n", d.subgroup_size,
                        d.float64 ? "yes" : "no", d.int64 ? "yes" : "no");
            std::printf("   timestampPeriod: %g ns, timestampValidBits: %u\n", d.timestamp_period_ns,
                        d.timestamp_valid_bits);
            std::printf("   workgroup size up to %u (x), %u groups (x)\n", d.max_local_size_x, d.max_group_count_x);
        }
        return 0;
    };
}

Action register_frames(CLI::App& app)
{
    struct Flags {
        std::string method = "branchless", input, output, device;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("frames", "compute frames on the device for a file of vectors");
    sub->add_option("--method", f->method, "branchless, revised, frisvad, hughes-moller, frisvad-max, stark, continuous")
        ->capture_default_str();
    sub->add_option("--input", f->input, "text file: one vector per line, three numbers")->required();
    sub->add_option("--output", f->output, "text file: six numbers per line (b1, b2)")->required();
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const Method method = method_from("--method", f->method);
        VectorReader reader(f->input); // opens (or fails) before the device starts
        auto device = gpu::Device::open({f->device, false});
        FrameRunner runner(*device);
        AtomicOutput out(f->output);
        Normals chunk;
        std::string line;
        while (reader.next(chunk, std::size_t(1) << 20)) {
            for (const auto& frame : runner.compute(method, chunk)) {
                line = format_floats(&frame.b1.x, 6);
                line += '\n';
                out.stream() << line;
            }
        }
        out.commit();
        return 0;
    };
}

Action register_check(CLI::App& app)
{
    struct Flags {
        std::string device;
        std::size_t count = std::size_t(1) << 20;
        std::uint32_t seed = 1;
        bool validation = false;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("check", "every method over every built-in set, device against reference");
    sub->add_option("--count", f->count, "uniform directions in the random set")
        ->capture_default_str()
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 30));
    sub->add_option("--seed", f->seed, "seed of the random set")->capture_default_str();
    sub->add_flag("--validation", f->validation, "run with the Vulkan validation layer; any message fails");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        auto device = gpu::Device::open({f->device, f->validation});
        FrameRunner runner(*device);
        CheckOptions options;
        options.uniform_count = f->count;
        options.seed = f->seed;
        const auto rows = run_check(runner, device->info(), options);
        print_check(std::cout, device->info(), tolerance_mode(device->info()), rows);
        std::size_t failed = 0;
        for (const auto& r : rows) failed += !r.pass;
        if (f->validation && device->validation_messages()) {
            std::cout << "validation layer: " << device->validation_messages() << " messages\n";
            return exit_mismatch;
        }
        std::cout << (failed ? std::to_string(failed) + " of " + std::to_string(rows.size()) +
                                   " method/set pairs disagree with the reference beyond tolerance\n"
                             : "all " + std::to_string(rows.size()) +
                                   " method/set pairs agree with the reference within tolerance\n");
        return failed ? exit_mismatch : 0;
    };
}

} // namespace onb::cli
