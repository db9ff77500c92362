// `onb devices`, `onb frames`, `onb check`: the device list and the frames
// kernel over a file (frames) or the built-in sets (check).
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "study/check.hpp"
#include "cli/commands.hpp"
#include "gpu/device.hpp"
#include "io/npy.hpp"
#include "io/output.hpp"
#include "gpu/frames_kernel.hpp"
#include "vectors/sets.hpp"
#include "io/text.hpp"

namespace onb::cli {

namespace {
// `--language glsl|hlsl|slang`, and `all` (every language this build has,
// GLSL first) where `all_allowed`: the value is an index into all_languages,
// or -1 for all.
CLI::Option* add_language(CLI::App* sub, int& language, bool all_allowed, const std::string& help)
{
    std::vector<std::pair<std::string, int>> choices;
    for (std::size_t i = 0; i < gpu::all_languages.size(); ++i)
        choices.emplace_back(name(gpu::all_languages[i]), int(i));
    if (all_allowed) choices.emplace_back("all", -1);
    const std::string known = all_allowed ? "glsl, hlsl, slang, all" : "glsl, hlsl, slang";
    return add_choice(
        sub, "--language", language, choices,
        [known](const std::string& s) { return "unknown language '" + s + "' (known: " + known + ")"; }, help);
}

std::vector<gpu::Language> languages_of(int language)
{
    std::vector<gpu::Language> out;
    if (language < 0) {
        for (gpu::Language l : gpu::all_languages)
            if (gpu::built(l)) out.push_back(l);
        return out;
    }
    const gpu::Language l = gpu::all_languages[std::size_t(language)];
    if (!gpu::built(l))
        throw UsageError("--language " + std::string(name(l)) +
                         ": this onb was built without slangc (tools/bootstrap.sh test pins slangtorch's in .venv; "
                         "then reconfigure and rebuild)");
    return {l};
}
} // namespace

Action register_devices(CLI::App& app)
{
    auto* sub = app.add_subcommand("devices", "list the Vulkan devices");
    return [sub] {
        if (!*sub) return -1;
        for (const auto& d : gpu::list_devices()) {
            const std::string alias = d.alias().empty() ? "" : "  (--device " + d.alias() + ")";
            std::printf("%u: %s%s\n", d.index, d.name.c_str(), alias.c_str());
            std::printf("   driver: %s\n   type: %s, Vulkan %s\n", d.driver.c_str(), d.type.c_str(),
                        d.api_version.c_str());
            std::printf("   subgroup size: %u, shaderFloat64: %s, shaderInt64: %s\n", d.subgroup_size,
                        d.float64 ? "yes" : "no", d.int64 ? "yes" : "no");
            std::printf("   shaderRoundingModeRTEFloat32: %s\n", d.rounding_rte_float32 ? "yes" : "no");
            std::printf("   timestampPeriod: %g ns, timestampValidBits: %u\n", d.timestamp_period_ns,
                        d.timestamp_valid_bits);
            std::printf("   workgroup size up to %u (x), %u groups (x)\n", d.max_local_size_x, d.max_group_count_x);
        }
        return 0;
    };
}

namespace {

enum class FileFormat { by_extension, text, npy };

// --format, or else the file's extension: ".npy" is NumPy, anything else text.
FileFormat format_of(const std::string& path, FileFormat forced)
{
    if (forced != FileFormat::by_extension) return forced;
    return path.size() >= 4 && path.compare(path.size() - 4, 4, ".npy") == 0 ? FileFormat::npy : FileFormat::text;
}

// Vectors from a text file or a float32 (N, 3) .npy file, in chunks.
class FrameInput {
public:
    FrameInput(const std::string& path, FileFormat format)
    {
        if (format == FileFormat::npy)
            npy_ = std::make_unique<io::NpyReader>(path, io::NpyType::float32, std::vector<std::size_t>{3});
        else
            text_ = std::make_unique<io::VectorReader>(path);
    }
    // The row count when the file says so up front (.npy).
    std::size_t rows() const { return npy_ ? npy_->rows() : io::NpyWriter::unknown; }
    bool next(Normals& out, std::size_t max_count)
    {
        if (text_) return text_->next(out, max_count);
        out.resize(std::min(max_count, npy_->rows()));
        out.resize(npy_->read_rows(out.data(), max_count));
        return !out.empty();
    }

private:
    std::unique_ptr<io::VectorReader> text_;
    std::unique_ptr<io::NpyReader> npy_;
};

static_assert(sizeof(Basis<float>) == 6 * sizeof(float), "frames are written as six floats each");

// Inputs whose length is off 1 by more than `slack` (40 times float's
// rounding of a normalised vector): the methods assume unit input, so such
// frames are not orthonormal. Counted and said once, at the end; the frames
// are computed as given, and the exit status stays 0.
struct OffUnitInputs {
    static constexpr double slack = 1e-5;
    std::uint64_t seen = 0, off = 0, first = 0;
    void add(const Normals& chunk)
    {
        for (const auto& n : chunk) {
            const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
            if (!(std::abs(len - 1.0) <= slack) && off++ == 0) first = seen + 1;
            seen++;
        }
    }
    void report(const std::string& input) const
    {
        if (off == 0) return;
        std::fprintf(stderr,
                     "onb: warning: %s: %" PRIu64 " of %" PRIu64 " vectors are not unit length (|length - 1| > %g), "
                     "the first is vector %" PRIu64 "; their frames are not orthonormal\n",
                     input.c_str(), off, seen, slack, first);
    }
};

} // namespace

Action register_frames(CLI::App& app)
{
    struct Flags {
        std::string method = "branchless", input, output, device;
        int language = 0; // glsl
        FileFormat format = FileFormat::by_extension;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("frames", "compute frames on the device for a file of vectors");
    sub->add_option("--method", f->method, method_names())->capture_default_str();
    add_language(sub, f->language, false, "kernel: glsl (onb.glsl), hlsl (onb.hlsl) or slang (import onb)");
    sub->add_option("--input", f->input, "vectors: text, one per line, three numbers; or float32 (N, 3) .npy")
        ->required();
    sub->add_option("--output", f->output, "frames: text, six numbers per line (b1, b2); or float32 (N, 2, 3) .npy")
        ->required();
    add_choice(
        sub, "--format", f->format, {{"text", FileFormat::text}, {"npy", FileFormat::npy}},
        [](const std::string& s) { return "unknown format '" + s + "' (text, npy)"; },
        "text or npy for both files (default: .npy files are npy, others text)", false);
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const Method method = method_from("--method", f->method);
        const gpu::Language language = languages_of(f->language).front();
        const FileFormat out_format = format_of(f->output, f->format);
        io::refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        FrameInput input(f->input, format_of(f->input, f->format)); // opens (or fails) before the device starts
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::FramesKernel runner(*device, {}, language);
        io::AtomicOutput out(f->output);
        std::unique_ptr<io::NpyWriter> npy;
        if (out_format == FileFormat::npy)
            npy = std::make_unique<io::NpyWriter>(out.stream(), io::NpyType::float32, std::vector<std::size_t>{2, 3},
                                                  input.rows());
        Normals chunk;
        gpu::Frames frames;
        std::string text;
        OffUnitInputs off_unit;
        while (input.next(chunk, std::size_t(1) << 20)) {
            off_unit.add(chunk);
            runner.compute(method, chunk, frames);
            if (npy) {
                npy->write(frames.data(), frames.size());
                continue;
            }
            // In blocks, so the text buffer stays ~10 MB whatever the chunk.
            constexpr std::size_t block = std::size_t(1) << 17;
            for (std::size_t first = 0; first < frames.size(); first += block) {
                text.clear();
                io::format_rows(&frames[first].b1.x, std::min(block, frames.size() - first), 6, text);
                out.stream().write(text.data(), std::streamsize(text.size()));
            }
        }
        if (npy) npy->finish();
        out.commit();
        off_unit.report(f->input);
        return 0;
    };
}

Action register_check(CLI::App& app)
{
    struct Flags {
        std::string device;
        int language = -1; // all
        std::size_t count = std::size_t(1) << 20;
        std::uint32_t seed = 1;
        bool validation = false;
        std::string method = "all";
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("check", "every method over every built-in set, device against reference");
    sub->add_option("--count", f->count, "uniform directions in the random set")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 30));
    sub->add_option("--seed", f->seed, "seed of the random set")->capture_default_str();
    sub->add_option("--method", f->method, method_names() + ", or all")->capture_default_str();
    add_language(sub, f->language, true,
                 "kernels to check: glsl (onb.glsl), hlsl (onb.hlsl), slang (import onb) or all (those built)");
    sub->add_flag("--validation", f->validation, "run with the Vulkan validation layer; any message fails");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const auto languages = languages_of(f->language);
        study::CheckOptions options;
        if (f->method != "all") options.methods = {method_from("--method", f->method)};
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, f->validation});
        options.uniform_count = f->count;
        options.seed = f->seed;
        std::vector<study::CheckRow> rows;
        for (gpu::Language language : languages) {
            gpu::FramesKernel runner(*device, {}, language);
            const auto some = study::run_check(runner, device->info(), options);
            rows.insert(rows.end(), some.begin(), some.end());
        }
        study::print_check(std::cout, device->info(), study::tolerance_mode(device->info()), rows);
        // tests/test_check.cpp runs this verdict on a device that disagrees.
        static_assert(exit_mismatch == 1);
        return study::print_verdict(std::cout, rows, f->validation ? device->validation_messages() : 0);
    };
}

} // namespace onb::cli
