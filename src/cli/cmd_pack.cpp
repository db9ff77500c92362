// `onb pack`, `onb unpack`, `onb pack-accuracy`: packed tangent frames
// (shaders/onb_tangent.glsl) on the device, and how well they come back.
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "gpu/device.hpp"
#include "gpu/tangent_runner.hpp"
#include "io/output.hpp"
#include "io/text.hpp"
#include "onb/tangent.hpp"
#include "study/pack_accuracy.hpp"
#include "study/pack_peers.hpp"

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

TangentLayout layout_of(int bits) { return bits == 64 ? tangent_layout64 : tangent_layout32; }

std::string layout_name(int bits)
{
    const TangentLayout l = layout_of(bits);
    return std::to_string(l.normal_bits) + ":" + std::to_string(l.normal_bits) + ":" + std::to_string(l.angle_bits) +
           ":1";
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
    sub->add_option("--input", f->input, "text file: one frame per line, nx ny nz tx ty tz w")->required();
    sub->add_option("--output", f->output, "text file: one word per line, 0x%08x (0x%016x for 64)")->required();
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const Method reference = method_from("--reference", f->reference);
        const int bits = f->layout;
        refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        VectorReader reader(f->input); // opens (or fails) before the device starts
        auto device = gpu::Device::open({f->device, false});
        gpu::TangentRunner runner(*device);
        AtomicOutput out(f->output);
        std::vector<TangentFrame> chunk;
        char line[24];
        while (reader.next_frames(chunk, chunk_frames))
            for (const std::uint64_t w : runner.pack(reference, bits, chunk)) {
                if (bits == 64) std::snprintf(line, sizeof line, "0x%016" PRIx64 "\n", w);
                else std::snprintf(line, sizeof line, "0x%08" PRIx32 "\n", std::uint32_t(w));
                out.stream() << line;
            }
        out.commit();
        return 0;
    };
}

Action register_unpack(CLI::App& app)
{
    struct Flags {
        std::string reference = std::string(name(default_tangent_reference)), input, output, device;
        int layout = 32;
    };
    auto f = std::make_shared<Flags>();
    auto* sub = app.add_subcommand("unpack", "unpack tangent frames on the device (onb_unpack_tangent_frame)");
    add_reference_option(sub, f->reference);
    add_layout(sub, f->layout, false, "32 or 64 bits");
    sub->add_option("--input", f->input, "text file: one word per line (0x... hex or decimal)")->required();
    sub->add_option("--output", f->output, "text file: nx ny nz tx ty tz w per line, %.9g")->required();
    add_device_option(sub, f->device);
    return [sub, f] {
        if (!*sub) return -1;
        const Method reference = method_from("--reference", f->reference);
        const int bits = f->layout;
        refuse_overwrite({{"--input", f->input}}, {{"--output", f->output}});
        VectorReader reader(f->input);
        auto device = gpu::Device::open({f->device, false});
        gpu::TangentRunner runner(*device);
        AtomicOutput out(f->output);
        std::vector<std::uint64_t> chunk;
        std::string line;
        while (reader.next_words(chunk, chunk_frames, bits))
            for (const TangentFrame& frame : runner.unpack(reference, bits, chunk)) {
                line = format_floats(&frame.n.x, 7);
                line += '\n';
                out.stream() << line;
            }
        out.commit();
        return 0;
    };
}

namespace {

nlohmann::json to_json(const study::PackStats& s)
{
    return {{"frames", s.frames},
            {"normal_rms_deg", s.normal_rms},
            {"normal_max_deg", s.normal_max},
            {"tangent_rms_deg", s.tangent_rms},
            {"tangent_max_deg", s.tangent_max},
            {"rotation_rms_deg", s.rotation_rms},
            {"rotation_max_deg", s.rotation_max},
            {"over_one_degree", s.over_one_degree},
            {"handedness_errors", s.handedness_errors},
            {"naive_failures", s.naive_failures},
            {"perturbed_flips", s.perturbed_flips},
            {"perturbed_flips_absolute", s.perturbed_flips_absolute}};
}

void print_header(std::ostream& out)
{
    out << "layout      reference      set                   frames  normal rms / max deg   tangent rms / max deg  "
           "rotation rms / max deg  >1deg  hand  naive  flips  flips-abs\n";
}

void print_row(std::ostream& out, int bits, Method m, const std::string& set, const study::PackStats& s)
{
    char line[320];
    std::snprintf(line, sizeof line,
                  "%-11s %-14s %-19s %8zu  %9.3e %9.3e    %9.3e %9.3e    %9.3e %9.3e    %5zu %5zu %6zu %6zu %9zu\n",
                  layout_name(bits).c_str(), std::string(name(m)).c_str(), set.c_str(), s.frames, s.normal_rms,
                  s.normal_max, s.tangent_rms, s.tangent_max, s.rotation_rms, s.rotation_max, s.over_one_degree,
                  s.handedness_errors, s.naive_failures, s.perturbed_flips, s.perturbed_flips_absolute);
    out << line;
}

nlohmann::json run_peers(std::size_t samples, std::uint32_t seed)
{
    const auto peers = study::measure_peers(study::random_frames(samples, seed));
    std::printf("\npeers at their own bits per vertex, %zu random frames (degrees)\n", samples);
    std::printf("%-22s %4s  %10s %10s  %10s %10s  %s\n", "scheme", "bits", "normal rms", "max", "frame rms", "max",
                "hand");
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& p : peers) {
        std::printf("%-22s %4d  %10.3e %10.3e  %10.3e %10.3e  %zu\n", p.name.c_str(), p.bits, p.normal_rms, p.normal_max,
                    p.rotation_rms, p.rotation_max, p.handedness_errors);
        rows.push_back({{"name", p.name}, {"bits", p.bits}, {"source", p.source}, {"frames", p.frames},
                        {"normal_rms_deg", p.normal_rms}, {"normal_max_deg", p.normal_max},
                        {"rotation_rms_deg", p.rotation_rms}, {"rotation_max_deg", p.rotation_max},
                        {"handedness_errors", p.handedness_errors}});
    }
    return rows;
}

// Every 32-bit word (or every stride-th) decoded on the device; false when
// one is not finite, has w != +-1, or deviates from orthonormal by more than
// 1e-5 (float's rounding is ~6e-7 here; a broken reference is far above).
bool run_exhaustive(const std::string& selector, const std::vector<Method>& refs, std::uint32_t stride,
                    nlohmann::json& out)
{
    auto device = gpu::Device::open({selector, false});
    gpu::TangentRunner runner(*device, 256);
    const std::uint64_t count = ((std::uint64_t(1) << 32) + stride - 1) / stride;
    bool ok = true;
    const std::string which = stride == 1 ? "every word" : "every " + std::to_string(stride) + "th word";
    std::printf("\ndecode of %" PRIu64 " words (%s) on %s\n", count, which.c_str(), device->info().name.c_str());
    for (const Method m : refs) {
        const gpu::UnpackAllResult r = runner.unpack_all(m, 0, stride, count);
        const bool pass = r.nonfinite == 0 && r.bad_handedness == 0 && r.largest_deviation <= 1e-5f;
        ok = ok && pass;
        std::printf("%-14s non-finite %" PRIu64 ", w not +-1 %" PRIu64 ", largest deviation from orthonormal %.3e  %s\n",
                    std::string(name(m)).c_str(), r.nonfinite, r.bad_handedness, double(r.largest_deviation),
                    pass ? "ok" : "FAIL");
        std::fflush(stdout); // minutes per reference: show each as it ends
        out.push_back({{"reference", name(m)}, {"words", r.words}, {"stride", stride}, {"nonfinite", r.nonfinite},
                       {"bad_handedness", r.bad_handedness}, {"largest_deviation", r.largest_deviation},
                       {"device", device->info().name}, {"pass", pass}});
    }
    return ok;
}

} // namespace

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
    sub->add_option("--samples", f->samples, "random frames per layout and reference")
        ->capture_default_str()
        ->transform(count_notation())
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 30));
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
        std::vector<int> layouts = f->layout == 0 ? std::vector<int>{32, 64} : std::vector<int>{f->layout};
        std::vector<Method> refs{all_methods.begin(), all_methods.end()};
        if (f->reference != "all") refs = {method_from("--reference", f->reference)};
        std::unique_ptr<AtomicOutput> json;
        if (!f->json.empty()) json = std::make_unique<AtomicOutput>(f->json); // fail before the run
        nlohmann::json doc{{"samples", f->samples}, {"seed", f->seed}, {"rows", nlohmann::json::array()}};
        std::vector<study::FrameSet> sets{{"random", "uniform normal, uniform angle, random w",
                                           study::random_frames(f->samples, f->seed)}};
        for (auto& s : study::stress_frame_sets(f->seed)) sets.push_back(std::move(s));
        std::printf("onb pack-accuracy: errors in degrees of the frame unpacked from pack (C++ twin = device bits on "
                    "lavapipe)\n");
        print_header(std::cout);
        for (const int bits : layouts)
            for (const Method m : refs)
                for (const auto& set : sets) {
                    const study::PackStats s = study::measure_pack(m, layout_of(bits), set.frames);
                    print_row(std::cout, bits, m, set.name, s);
                    nlohmann::json row = to_json(s);
                    row["layout"] = layout_name(bits);
                    row["bits"] = bits;
                    row["reference"] = name(m);
                    row["set"] = set.name;
                    doc["rows"].push_back(row);
                }
        std::cout.flush();
        if (f->peers) doc["peers"] = run_peers(f->samples, f->seed);
        bool ok = true;
        if (f->exhaustive) {
            doc["exhaustive"] = nlohmann::json::array();
            ok = run_exhaustive(f->device, refs, f->stride, doc["exhaustive"]);
        }
        if (json) {
            json->stream() << doc.dump(1) << '\n';
            json->commit();
        }
        return ok ? 0 : exit_mismatch;
    };
}

} // namespace onb::cli
