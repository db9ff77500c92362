// `onb pack`, `onb unpack`, `onb pack-accuracy`: packed tangent frames
// (shaders/onb_tangent.glsl) on the device, and how well they come back.
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "gpu/device.hpp"
#include "gpu/tangent_runner.hpp"
#include "io/gltf.hpp"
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
    return add_choice(
        sub, "--layout", bits, choices, [](const std::string& s) { return "'" + s + "' is not a layout (32 or 64)"; },
        help);
}

void add_reference_option(CLI::App* sub, std::string& reference)
{
    sub->add_option("--reference", reference,
                    "the reference basis the angle is measured in (a method; the GLSL's ONB_TANGENT_REFERENCE)")
        ->capture_default_str();
}

struct PackFlags {
    std::string reference = std::string(name(default_tangent_reference)), input, output, device;
    int layout = 32;
    bool drop_float = false;
};

// Packs `frames` on the device in chunks, measuring what it packed.
std::vector<std::uint64_t> pack_all(gpu::TangentRunner& runner, Method reference, int bits,
                                    const std::vector<TangentFrame>& frames, study::PackReport& report)
{
    std::vector<std::uint64_t> words;
    for (std::size_t at = 0; at < frames.size(); at += chunk_frames) {
        const std::vector<TangentFrame> chunk(frames.begin() + long(at),
                                              frames.begin() + long(std::min(frames.size(), at + chunk_frames)));
        const auto packed = runner.pack(reference, bits, chunk);
        words.insert(words.end(), packed.begin(), packed.end());
        report.add(reference, study::tangent_bits(bits), chunk);
    }
    return words;
}

// `first_replaced` names the first stand-in's frame ("frame 9" by default).
void print_packed(const PackFlags& f, const study::PackReport& report, const std::string& first_replaced = "")
{
    std::cout << "onb pack: " << f.output << ", " << study::tangent_bits_name(f.layout) << " with the " << f.reference
              << " reference\n";
    study::print_pack_report(std::cout, report);
    if (report.replaced)
        std::fprintf(stderr,
                     "onb: warning: %s: %" PRIu64 " frames got a stand-in (a zero or non-finite normal, or "
                     "a tangent zero, non-finite or parallel to the normal), the first is %s\n",
                     f.input.c_str(), report.replaced,
                     first_replaced.empty() ? ("frame " + std::to_string(report.first_replaced)).c_str()
                                            : first_replaced.c_str());
}

// glTF in: its frames packed into words, or into the asset as _TANGENT_FRAME.
int pack_gltf(const PackFlags& f, Method reference)
{
    io::GltfAsset asset(f.input);
    const std::vector<TangentFrame> frames = asset.frames(); // fails before the device starts
    const io::TangentRecord record{f.layout, f.reference};
    const bool into_asset = io::is_gltf(f.output);
    if (!into_asset && f.drop_float) throw UsageError("--drop-float: only with a glTF --output");
    const std::vector<std::string> morphed = asset.morphed();
    if (f.drop_float && !morphed.empty())
        throw UsageError("--drop-float: " + morphed[0] + ", which would have no NORMAL or TANGENT left to move");
    for (const std::string& m : morphed)
        std::fprintf(stderr, "onb: warning: %s; the packed frames are of the base mesh only\n", m.c_str());
    auto device = gpu::Device::open(gpu::DeviceOptions{f.device, false});
    gpu::TangentRunner runner(*device);
    study::PackReport report;
    const std::vector<std::uint64_t> words = pack_all(runner, reference, f.layout, frames, report);
    const std::string first_replaced = report.replaced ? asset.frame_name(std::size_t(report.first_replaced) - 1) : "";
    io::AtomicOutput out(f.output);
    if (into_asset) {
        asset.set_words(words, record, f.drop_float);
        asset.write(out.stream(), f.output.ends_with(".glb"));
    } else {
        io::WordWriter writer(out.stream(), io::word_format_of(f.output), record);
        writer.write(words);
        writer.finish();
    }
    out.commit();
    print_packed(f, report, first_replaced);
    return 0;
}

int pack_file(const PackFlags& f, Method reference)
{
    if (io::is_gltf(f.output))
        throw UsageError("--output " + f.output + ": words go into a glTF asset only from a glTF --input");
    if (f.drop_float) throw UsageError("--drop-float: only with a glTF --input and --output");
    io::PackFrameReader reader(f.input, io::word_format_of(f.input)); // fails before the device starts
    auto device = gpu::Device::open(gpu::DeviceOptions{f.device, false});
    gpu::TangentRunner runner(*device);
    io::AtomicOutput out(f.output);
    io::WordWriter writer(out.stream(), io::word_format_of(f.output), {f.layout, f.reference});
    std::vector<TangentFrame> chunk;
    study::PackReport report;
    while (reader.next(chunk, chunk_frames)) {
        writer.write(runner.pack(reference, f.layout, chunk));
        report.add(reference, study::tangent_bits(f.layout), chunk);
    }
    writer.finish();
    out.commit();
    print_packed(f, report);
    return 0;
}

} // namespace

Action register_pack(CLI::App& app)
{
    auto f = std::make_shared<PackFlags>();
    auto* sub = app.add_subcommand("pack", "pack tangent frames on the device (onb_pack_tangent_frame)");
    add_reference_option(sub, f->reference);
    add_layout(sub, f->layout, false, "32 (10:10:11:1) or 64 (21:21:21:1) bits");
    sub->add_option("--input", f->input,
                    "frames: text, one per line, nx ny nz tx ty tz w; float32 (N, 7) .npy; or a glTF asset (.gltf, "
                    ".glb) whose every primitive has NORMAL and TANGENT")
        ->required();
    sub->add_option("--output", f->output,
                    "words: text (a record line, then 0x%08x or 0x%016x per line), uint32 .npy ((N,), or (N, 2) "
                    "for 64: low, high), .bin (raw little-endian words); or, from a glTF input, the asset with a "
                    "_TANGENT_FRAME attribute (.gltf or .glb, buffers embedded)")
        ->required();
    sub->add_flag("--drop-float", f->drop_float, "glTF: remove NORMAL and TANGENT where _TANGENT_FRAME replaces them");
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const Method reference = method_from("--reference", f->reference);
        io::refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        return io::is_gltf(f->input) ? pack_gltf(*f, reference) : pack_file(*f, reference);
    };
}

namespace {

// unpack's --layout and --reference against the record of its input: taken
// from it where not given, refused where they contradict it.
void match_record(const CLI::App& sub, const std::string& input, const std::optional<io::TangentRecord>& record,
                  int& layout, std::string& reference)
{
    if (!record) return;
    const auto given = [&](const char* flag) { return sub.get_option(flag)->count() > 0; };
    if (given("--layout") && layout != record->layout)
        throw UsageError("--layout " + std::to_string(layout) + ": " + input +
                         " records layout=" + std::to_string(record->layout));
    if (given("--reference") && reference != record->reference)
        throw UsageError("--reference " + reference + ": " + input + " records reference=" + record->reference);
    layout = record->layout;
    reference = record->reference;
}

// The words of unpack's input, a chunk at a time, whatever its format.
class WordSource {
public:
    WordSource(const CLI::App& sub, const std::string& input, int& layout, std::string& reference)
    {
        if (io::is_gltf(input)) {
            io::TangentRecord record;
            words_ = io::GltfAsset(input).words(record);
            match_record(sub, input, record, layout, reference);
            return;
        }
        match_record(sub, input, io::read_record(input), layout, reference);
        reader_ = std::make_unique<io::WordReader>(input, io::word_format_of(input), layout);
    }
    bool next(std::vector<std::uint64_t>& out)
    {
        if (reader_) return reader_->next(out, chunk_frames);
        const std::size_t n = std::min(chunk_frames, words_.size() - done_);
        out.assign(words_.begin() + long(done_), words_.begin() + long(done_ + n));
        done_ += n;
        return n > 0;
    }

private:
    std::unique_ptr<io::WordReader> reader_;
    std::vector<std::uint64_t> words_;
    std::size_t done_ = 0;
};

} // namespace

Action register_unpack(CLI::App& app)
{
    auto f = std::make_shared<PackFlags>();
    auto* sub = app.add_subcommand("unpack", "unpack tangent frames on the device (onb_unpack_tangent_frame)");
    add_reference_option(sub, f->reference);
    add_layout(sub, f->layout, false, "32 or 64 bits (the input's record gives it)");
    sub->add_option("--input", f->input,
                    "words: text (0x... hex or decimal), uint32 .npy or .bin, as pack writes them; or a glTF asset "
                    "with _TANGENT_FRAME")
        ->required();
    sub->add_option("--output", f->output, "frames: text, nx ny nz tx ty tz w per line (%.9g); or float32 (N, 7) .npy")
        ->required();
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        io::refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        if (io::is_gltf(f->output)) throw UsageError("--output " + f->output + ": frames go to text or .npy");
        WordSource source(*sub, f->input, f->layout, f->reference);
        const Method reference = method_from("--reference", f->reference);
        auto device = gpu::Device::open(gpu::DeviceOptions{f->device, false});
        gpu::TangentRunner runner(*device);
        io::AtomicOutput out(f->output);
        std::unique_ptr<io::NpyWriter> npy;
        if (io::word_format_of(f->output) == io::WordFormat::npy)
            npy = std::make_unique<io::NpyWriter>(out.stream(), io::NpyType::float32, std::vector<std::size_t>{7});
        std::vector<std::uint64_t> chunk;
        while (source.next(chunk)) {
            const auto frames = runner.unpack(reference, f->layout, chunk);
            static_assert(sizeof(TangentFrame) == 7 * sizeof(float), "a frame is seven floats");
            if (npy)
                npy->write(frames.data(), frames.size());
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
    sub->add_option("--samples", f->samples,
                    "random frames per layout and reference (at most 1e7, ~55 B each in memory)")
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
