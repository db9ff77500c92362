// `onb disc`, `onb seams`, `onb bad-inputs`: where each method fails,
// measured on the device and checked against the CPU (src/study/{disc,seams,bad_inputs}.hpp).
// Each prints a table, writes its files only when complete (AtomicOutput),
// and exits 1 when the device disagrees with the CPU or a stated law fails.
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli/commands.hpp"
#include "gpu/device.hpp"
#include "io/output.hpp"
#include "gpu/frames_kernel.hpp"
#include "io/npy.hpp"
#include "study/float_ops.hpp"
#include "study/bad_inputs.hpp"
#include "study/disc.hpp"
#include "study/seams.hpp"

namespace onb::cli {

namespace {

std::vector<Method> methods_from(const std::string& s)
{
    if (s == "all") return {all_methods.begin(), all_methods.end()};
    return {method_from("--method", s)};
}

void add_method_option(CLI::App* sub, std::string& method)
{
    sub->add_option("--method", method, method_names() + ", or all")->capture_default_str();
}

// Opened before the device work, so a bad path fails fast and leaves nothing.
std::optional<io::AtomicOutput> open_output(const std::string& path)
{
    if (path.empty()) return std::nullopt;
    return std::optional<io::AtomicOutput>(std::in_place, path);
}

} // namespace

Action register_disc(CLI::App& app)
{
    struct Flags {
        std::string method = "all", device, json, grid;
        std::size_t side = 512, figure2_points = 2000;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("disc", "footnote-1 error over the paper's Figure 1 disc, and Figure 2's data");
    add_method_option(sub, f->method);
    sub->add_option("--side", f->side, "grid points along each side of the disc")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(2), std::size_t(4096))); // 4096: ~1 GB of frames and errors
    sub->add_option("--figure2-points", f->figure2_points, "values of z for Figure 2")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(2), std::size_t(1) << 20));
    sub->add_option("--json", f->json, "summary and Figure 2 data (JSON)");
    sub->add_option("--grid", f->grid, "per-point errors, float32 .npy of shape (methods, side, side)");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const auto methods = methods_from(f->method);
        io::refuse_overwrite({}, {{"--json", f->json}, {"--grid", f->grid}});
        auto json = open_output(f->json);
        auto grid = open_output(f->grid);
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::FramesKernel runner(*device);
        const auto disc = study::run_disc(runner, device->info(), methods, f->side);
        const auto fig2 = study::run_figure2(*device, f->figure2_points);
        study::print_disc(std::cout, disc, fig2);
        if (json) {
            json->stream() << study::disc_json(device->info(), disc, fig2);
            json->commit();
        }
        if (grid) {
            std::vector<float> all;
            for (const auto& d : disc.methods) all.insert(all.end(), d.error.begin(), d.error.end());
            grid->stream() << io::npy_float32({disc.methods.size(), disc.side, disc.side}, all);
            grid->commit();
        }
        bool pass = fig2.device_matches_cpu;
        for (const auto& d : disc.methods) pass = pass && d.pass;
        return pass ? 0 : exit_mismatch;
    };
}

Action register_seams(CLI::App& app)
{
    struct Flags {
        std::string method = "all", device, json, map;
        study::SeamOptions options;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("seams", "how far each frame turns between neighbours delta apart, whole sphere");
    add_method_option(sub, f->method);
    sub->add_option("--delta", f->options.delta, "angle between n and its neighbours (radians)")
        ->capture_default_str()
        ->check(CLI::Range(1e-6, 0.1));
    sub->add_option("--width", f->options.width, "longitudes of the equirectangular grid")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(4), std::size_t(2880))); // 2880 x 1441: ~1.5 GB of frames
    sub->add_option("--height", f->options.height, "latitudes, poles included; odd puts a row on the equator")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(3), std::size_t(1441)));
    sub->add_option("--cap", f->options.cap_degrees, "cap or band left out around singular points and seams (deg)")
        ->capture_default_str()
        ->check(CLI::Range(0.01, 45.0));
    sub->add_option("--json", f->json, "per-method summary (JSON)");
    sub->add_option("--map", f->map,
                    "seam maps (rad), float32 .npy of shape (methods, 2, height, width): [0] the largest turn to the "
                    "neighbours delta away, [1] to the adjacent grid cells");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const auto methods = methods_from(f->method);
        io::refuse_overwrite({}, {{"--json", f->json}, {"--map", f->map}});
        auto json = open_output(f->json);
        auto map = open_output(f->map);
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::FramesKernel runner(*device);
        const auto seams = study::run_seams(runner, device->info(), methods, f->options);
        study::print_seams(std::cout, seams);
        if (json) {
            json->stream() << study::seams_json(device->info(), seams);
            json->commit();
        }
        if (map) {
            std::vector<float> all;
            for (const auto& s : seams.methods) {
                all.insert(all.end(), s.turn.begin(), s.turn.end());
                all.insert(all.end(), s.adjacent_turn.begin(), s.adjacent_turn.end());
            }
            map->stream() << io::npy_float32({seams.methods.size(), 2, f->options.height, f->options.width}, all);
            map->commit();
        }
        bool pass = true;
        for (const auto& s : seams.methods) pass = pass && s.pass;
        return pass ? 0 : exit_mismatch;
    };
}

Action register_bad_inputs(CLI::App& app)
{
    struct Flags {
        std::string method = "all", device, json, markdown;
        std::size_t unit_count = std::size_t(1) << 20;
    };
    auto f = std::make_shared<Flags>();
    auto* sub =
        app.add_subcommand("bad-inputs", "what each method returns for non-unit, zero, NaN, Inf, denormal input");
    add_method_option(sub, f->method);
    sub->add_option("--unit-count", f->unit_count, "random unit inputs checked for finite frames, per method")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 28));
    sub->add_option("--json", f->json, "every row (JSON)");
    sub->add_option("--markdown", f->markdown, "the table (markdown)");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const auto methods = methods_from(f->method);
        io::refuse_overwrite({}, {{"--json", f->json}, {"--markdown", f->markdown}});
        auto json = open_output(f->json);
        auto md = open_output(f->markdown);
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::FramesKernel runner(*device);
        const auto report = study::run_bad_inputs(runner, *device, methods, f->unit_count);
        study::print_bad_inputs(std::cout, report);
        if (json) {
            json->stream() << study::bad_inputs_json(device->info(), report);
            json->commit();
        }
        if (md) {
            md->stream() << study::bad_inputs_markdown(device->info(), report);
            md->commit();
        }
        return report.pass ? 0 : exit_mismatch;
    };
}

} // namespace onb::cli
