// `onb pack`, `onb unpack`, `onb pack-accuracy`: packed tangent frames
// (shaders/onb_tangent.glsl) on the device, and how well they come back.
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "gpu/device.hpp"
#include "gpu/tangent_runner.hpp"
#include "io/output.hpp"
#include "io/text.hpp"
#include "io/words.hpp"
#include "onb/tangent.hpp"
#include "study/pack_accuracy.hpp"

namespace onb::cli {

namespace {

constexpr std::size_t chunk_frames = std::size_t(1) << 20;

// --layout: 32 or 64 bits, and 0 for all where `all_allowed`.
CLI::Option* add_layout(CLI::App* sub, int& bits, bool all_allowed, const std::string& help)
{
    std::vector<std::pair<std::string, int>> choices{{"32", 32}, {"64", 64}};
    if (all_allowed) choices.emplace_back("all", 0);
    return add_choice(sub, "--layout", bits, choices,
                      [](const std::string& s) { return "'" + s + "' is not a layout (32 or 64)"; }, help);
}

void add_reference_option(CLI::App* sub, std::string& reference)
{
    sub->add_option("--reference", reference,
                    "the reference basis the angle is measured in (a method; the GLSL's ONB_TANGENT_REFERENCE)")
        ->capture_default_str();
}

} // namespace

Action register_pack(CLI::App& app)
{
    struct Flags {
        std::string reference = std::string(name(default_tangent_reference)), input, output, device;
        int layout = 32;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("pack", "pack tangent frames on the device (onb_pack_tangent_frame)");
    add_reference_option(sub, f->reference);
    add_layout(sub, f->layout, false, "32 (10:10:11:1) or 64 (21:21:21:1) bits");
    sub->add_option("--input", f->input, "frames: text, one per line, nx ny nz tx ty tz w; or float32 (N, 7) .npy")
        ->required();
    sub->add_option("--output", f->output,
                    "words: text (a record line, then 0x%08x or 0x%016x per line), uint32 .npy ((N,), or (N, 2) "
                    "for 64: low, high) or .bin (raw little-endian words)")
        ->required();
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const Method reference = method_from("--reference", f->reference);
        const int bits = f->layout;
        io::refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        io::PackFrameReader reader(f->input, io::word_format_of(f->input)); // fails before the device starts
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::TangentRunner runner(*device);
        io::AtomicOutput out(f->output);
        io::WordWriter writer(out.stream(), io::word_format_of(f->output), {bits, f->reference});
        std::vector<TangentFrame> chunk;
        study::PackReport report;
        while (reader.next(chunk, chunk_frames)) {
            writer.write(runner.pack(reference, bits, chunk));
            report.add(reference, study::tangent_bits(bits), chunk);
        }
        writer.finish();
        out.commit();
        std::cout << "onb pack: " << f->output << ", " << study::tangent_bits_name(bits) << " with the "
                  << f->reference << " reference\n";
        study::print_pack_report(std::cout, report);
        if (report.replaced)
            std::fprintf(stderr, "onb: warning: %s: %" PRIu64 " frames got a stand-in (a zero or non-finite normal, or "
                                 "a tangent zero, non-finite or parallel to the normal), the first is frame %" PRIu64 "\n",
                         f->input.c_str(), report.replaced, report.first_replaced);
        return 0;
    };
}

namespace {

// unpack's --layout and --reference against the record of a text file of
// words: taken from it where not given, refused where they contradict it.
void match_record(const CLI::App& sub, const std::string& input, int& layout, std::string& reference)
{
    const auto record = io::read_record(input);
    if (!record) return;
    const auto given = [&](const char* flag) { return sub.get_option(flag)->count() > 0; };
    if (given("--layout") && layout != record->layout)
        throw UsageError("--layout " + std::to_string(layout) + ": " + input + " records layout=" +
                         std::to_string(record->layout));
    if (given("--reference") && reference != record->reference)
        throw UsageError("--reference " + reference + ": " + input + " records reference=" + record->reference);
    layout = record->layout;
    reference = record->reference;
}

} // namespace

Action register_unpack(CLI::App& app)
{
    struct Flags {
        std::string reference = std::string(name(default_tangent_reference)), input, output, device;
        int layout = 32;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("unpack", "unpack tangent frames on the device (onb_unpack_tangent_frame)");
    add_reference_option(sub, f->reference);
    add_layout(sub, f->layout, false, "32 or 64 bits (a text file's record line gives it)");
    sub->add_option("--input", f->input, "words: text (0x... hex or decimal), uint32 .npy or .bin, as pack writes them")
        ->required();
    sub->add_option("--output", f->output, "frames: text, nx ny nz tx ty tz w per line (%.9g); or float32 (N, 7) .npy")
        ->required();
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        io::refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        match_record(*sub, f->input, f->layout, f->reference);
        const Method reference = method_from("--reference", f->reference);
        const int bits = f->layout;
        io::WordReader reader(f->input, io::word_format_of(f->input), bits);
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::TangentRunner runner(*device);
        io::AtomicOutput out(f->output);
        std::unique_ptr<io::NpyWriter> npy;
        if (io::word_format_of(f->output) == io::WordFormat::npy)
            npy = std::make_unique<io::NpyWriter>(out.stream(), io::NpyType::float32, std::vector<std::size_t>{7});
        std::vector<std::uint64_t> chunk;
        std::string text;
        while (reader.next(chunk, chunk_frames)) {
            const auto frames = runner.unpack(reference, bits, chunk);
            static_assert(sizeof(TangentFrame) == 7 * sizeof(float), "a frame is seven floats");
            if (npy) npy->write(frames.data(), frames.size());
            else
                for (const TangentFrame& frame : frames) out.stream() << io::format_floats(&frame.n.x, 7) << '\n';
        }
        if (npy) npy->finish();
        out.commit();
        return 0;
    };
}

Action register_pack_accuracy(CLI::App& app)
{
    struct Flags {
        std::size_t samples = 1000000;
        std::string reference = "all", json, device;
        int layout = 0; // all
        std::uint32_t seed = 1, stride = 1;
        bool exhaustive = false, peers = false;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("pack-accuracy", "errors of packed tangent frames, per layout and reference");
    // The random frames and their decodings stay in memory, about 55 B a
    // sample (552 MB measured at 1e7 with --peers): 1e7 keeps it under 1 GB.
    sub->add_option("--samples", f->samples, "random frames per layout and reference (at most 1e7, ~55 B each in memory)")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(1), std::size_t(10000000)));
    add_layout(sub, f->layout, true, "32, 64 or all");
    sub->add_option("--reference", f->reference, "a method or all")->capture_default_str();
    sub->add_option("--seed", f->seed, "seed of the random frames")->capture_default_str();
    sub->add_flag("--exhaustive", f->exhaustive, "also decode all 2^32 words of the 32-bit layout on the device");
    sub->add_option("--stride", f->stride, "with --exhaustive: every stride-th word only (CI)")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(1u, 1u << 31));
    sub->add_flag("--peers", f->peers, "also measure the peers (QTangent, Godot 4, DOOM Eternal, vierkant, ...)");
    sub->add_option("--json", f->json, "also write the results as JSON to this file");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        study::PackAccuracyOptions options{f->samples, f->seed};
        if (f->layout != 0) options.layouts = {f->layout};
        if (f->reference != "all") options.references = {method_from("--reference", f->reference)};
        options.peers = f->peers;
        std::unique_ptr<io::AtomicOutput> json;
        if (!f->json.empty()) json = std::make_unique<io::AtomicOutput>(f->json); // fail before the run
        study::PackAccuracyReport report = study::run_pack_accuracy(options, std::cout);
        if (f->exhaustive) {
            auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
            gpu::TangentRunner runner(*device, 256);
            study::run_exhaustive_decode(runner, device->info().name, f->stride, report, std::cout);
        }
        if (json) {
            json->stream() << study::pack_accuracy_json(report);
            json->commit();
        }
        return study::pack_accuracy_pass(report) ? 0 : exit_mismatch;
    };
}

} // namespace onb::cli
