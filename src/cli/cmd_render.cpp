// `onb render`: one lit sphere per method through a vertex + fragment
// pipeline, offscreen; images, frame checks and seam figures (study/render.hpp).
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "cli/commands.hpp"
#include "cli/interrupt.hpp"
#include "gpu/graphics.hpp"
#include "io/output.hpp"
#include "study/render.hpp"

namespace onb::cli {
namespace {

// --view: one view or both.
enum class Views { side, below, both };

std::vector<study::View> views_of(Views v)
{
    if (v == Views::both) return {study::View::side, study::View::below};
    return {v == Views::side ? study::View::side : study::View::below};
}

// --out's images appear together or not at all: they are written into a
// staging folder beside it (made before any work, so a bad path fails
// first), then moved into place by commit(). Without commit (an error, a
// signal) the staging folder goes, and nothing else is left.
class OutputFolder {
public:
    explicit OutputFolder(std::string dir) : dir_(std::move(dir)), staging_(dir_ + ".onb-partial")
    {
        std::error_code ec;
        if (std::filesystem::exists(dir_, ec) && !std::filesystem::is_directory(dir_, ec))
            throw UsageError("--out " + dir_ + ": cannot make this folder (a file of that name exists)");
        std::filesystem::remove_all(staging_, ec); // a killed run's
        std::filesystem::create_directories(staging_, ec);
        if (ec || !std::filesystem::is_directory(staging_))
            throw UsageError("--out " + dir_ + ": cannot make this folder (" +
                             (ec ? ec.message() : std::string("a file of that name exists")) + ")");
    }
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;
    ~OutputFolder()
    {
        std::error_code ec;
        std::filesystem::remove_all(staging_, ec);
    }
    const std::string& staging() const { return staging_; }
    // A new --out is the staging folder renamed; into an existing one each
    // file moves, replacing its namesake.
    void commit(const std::vector<std::string>& files) const
    {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (!fs::exists(dir_, ec))
            fs::rename(staging_, dir_, ec);
        else
            for (const auto& f : files)
                if (fs::rename(fs::path(staging_) / f, fs::path(dir_) / f, ec); ec) break;
        if (ec) throw io::OutputError(dir_ + ": cannot move the images into place (" + ec.message() + ")");
    }

private:
    std::string dir_, staging_;
};

struct RenderFlags {
    std::string method = "all", frames = "per-pixel", device, out, json;
    Views view = Views::both;
    std::uint32_t size = 512;
    bool validation = false;
};

// The action of `onb render` once its flags are parsed.
int run_render(const RenderFlags& f)
{
    study::RenderOptions o;
    if (f.method != "all") o.methods = {method_from("--method", f.method)};
    o.views = views_of(f.view);
    o.frames = f.frames == "packed" ? study::FrameSource::packed : study::FrameSource::per_pixel;
    if (f.size % 2) throw UsageError("--size " + std::to_string(f.size) + ": must be even");
    o.size = f.size;
    // A signal from here on asks the render to stop (unless ignored at
    // start); the run then removes what it wrote and exits 128 + signal.
    const StopRequest stop({SIGINT, SIGTERM, SIGHUP});
    o.stop = stop.flag();
    std::unique_ptr<io::AtomicOutput> json;
    if (!f.json.empty()) json = std::make_unique<io::AtomicOutput>(f.json);
    const OutputFolder out(f.out);

    auto device = gpu::Device::open(gpu::DeviceOptions{f.device, f.validation, gpu::Offscreen::needs, {}});
    const auto results = study::render_all(*device, o);
    std::vector<std::string> files;
    if (!stop.requested()) files = study::write_images(results, out.staging());
    if (stop.requested()) {
        std::fprintf(stderr, "onb: render interrupted; no images written\n");
        return stop.exit_code();
    }
    out.commit(files);
    study::print_render(std::cout, device->info(), results);
    std::size_t failed = 0;
    for (const auto& r : results) failed += !r.check.pass;
    if (json) {
        auto j = study::to_json(device->info(), o, results, files);
        j["validation_messages"] = device->validation_messages();
        json->stream() << j.dump(2) << '\n';
        json->commit();
    }
    std::cout << files.size() << " images in " << f.out << "\n";
    if (f.validation && device->validation_messages()) {
        std::cout << "validation layer: " << device->validation_messages() << " messages\n";
        return exit_mismatch;
    }
    if (failed) std::cout << failed << " of " << results.size() << " renders disagree with the reference\n";
    return failed ? exit_mismatch : 0;
}

} // namespace

Action register_render(CLI::App& app)
{
    auto f = std::make_shared<RenderFlags>();
    auto* sub = app.add_subcommand("render", "one lit sphere per method through a vertex + fragment pipeline "
                                             "(offscreen): shaded and tangent-field PNGs, a contact sheet, "
                                             "frames checked against the reference, seam figures");
    sub->add_option("--method", f->method, method_names() + ", or all")->capture_default_str();
    add_choice(
        sub, "--view", f->view, {{"side", Views::side}, {"below", Views::below}, {"both", Views::both}},
        [](const std::string& s) { return "unknown view '" + s + "' (known: side, below, both)"; },
        "side (along y, z up), below (from -z), or both");
    sub->add_option("--frames", f->frames,
                    "per-pixel (built in the fragment shader from the interpolated normal) or packed (32 bits per "
                    "vertex, onb_tangent.glsl, decoded in the vertex shader; the method is the reference basis)")
        ->capture_default_str()
        ->check(CLI::IsMember({"per-pixel", "packed"}));
    sub->add_option("--size", f->size, "image width and height in pixels (even)")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(16u, 2048u));
    sub->add_option("--out", f->out, "folder for the PNGs (made if missing)")->required();
    sub->add_option("--json", f->json, "also write the checks and seam figures here as JSON");
    sub->add_flag("--validation", f->validation, "run with the Vulkan validation layer; any message fails");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        return run_render(*f);
    };
}

} // namespace onb::cli
