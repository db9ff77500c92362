// render.cpp — `onb render`'s scene (render.hpp): one sphere per method and
// view, its frames checked against the C++ twin, its tangent field measured.
#include "study/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <ostream>

#include <glm/glm.hpp>

#include "gpu/kernels.hpp"
#include "io/output.hpp"

namespace onb::study {
namespace {

constexpr std::uint32_t record_floats = 9; // n, b1, b2 per pixel (onb_render.frag)
constexpr std::uint32_t segments = sphere_segments, rings = sphere_rings;
constexpr std::uint32_t vertex_count = segments * rings * 6;
constexpr std::size_t grid_points = std::size_t(rings + 1) * segments;
constexpr std::uint32_t decoded_floats = 7; // n, t, w per grid point (onb_render.vert)
constexpr std::array<std::uint8_t, 3> background = {38, 40, 46};

struct Camera {
    glm::vec3 right, up, forward;
};

Camera camera(View v)
{
    // right = forward x up, so the image is not mirrored.
    if (v == View::side) return {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}};
    return {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}

// The push constants of onb_render_view.glsl. The light sits up and to the
// right of the camera, so the highlight lies right of centre and its streak
// (along b1) crosses the centre row.
gpu::RenderPush push_words(View v, std::uint32_t width)
{
    const Camera c = camera(v);
    const glm::vec3 light = glm::normalize(0.62f * c.right + 0.30f * c.up - 0.72f * c.forward);
    return {{c.right.x, c.right.y, c.right.z, float(sphere_fraction)},
            {c.up.x, c.up.y, c.up.z, 0.0f},
            {c.forward.x, c.forward.y, c.forward.z, 0.0f},
            {light.x, light.y, light.z, 6.0f},
            width};
}

io::RgbImage composite(const std::vector<std::uint8_t>& rgba, std::uint32_t size)
{
    io::RgbImage img{size, size, std::vector<std::uint8_t>(std::size_t(size) * size * 3)};
    for (std::size_t p = 0; p < std::size_t(size) * size; ++p)
        for (int c = 0; c < 3; ++c) img.rgb[3 * p + c] = rgba[4 * p + 3] ? rgba[4 * p + c] : background[c];
    return img;
}

} // namespace

Seam seam_measure(const std::vector<std::uint8_t>& rgba, std::uint32_t width, std::uint32_t height)
{
    Seam s;
    const double cx = width / 2.0, cy = height / 2.0;
    const double r = seam_interior * sphere_fraction * std::min(cx, cy);
    const auto inside = [&](std::uint32_t x, std::uint32_t y) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        return rgba[4 * (std::size_t(y) * width + x) + 3] != 0 && dx * dx + dy * dy <= r * r;
    };
    const std::uint32_t centre_row = height / 2 - 1; // the pair (h/2 - 1, h/2) straddles the centre line
    for (std::uint32_t y = 0; y + 1 < height; ++y)
        for (std::uint32_t x = 0; x < width; ++x) {
            if (!inside(x, y) || !inside(x, y + 1)) continue;
            const std::uint8_t* a = &rgba[4 * (std::size_t(y) * width + x)];
            const std::uint8_t* b = a + 4 * std::size_t(width);
            int jump = 0;
            for (int c = 0; c < 3; ++c) jump = std::max(jump, std::abs(int(a[c]) - int(b[c])));
            const double j = jump / 255.0;
            if (y == centre_row) {
                if (j > s.centre) s.centre = j, s.centre_x = x;
            } else if (j > s.elsewhere) {
                s.elsewhere = j, s.elsewhere_x = x, s.elsewhere_y = y;
            }
        }
    return s;
}

Renderer::Renderer(gpu::Device& device, std::uint32_t size, FrameSource frames)
    : device_(device), size_(size), frames_(frames), target_(gpu::Offscreen::create(device, size, size, 2)),
      pipelines_(all_methods.size())
{
    const std::size_t pixels = std::size_t(size) * size;
    records_ = device.make_buffer(pixels * record_floats * 4);
    counts_ = device.make_buffer(pixels * 4);
    // Per pixel, the vertex stage reads and writes neither: small stand-ins
    // keep every binding valid.
    const bool packed = frames == FrameSource::packed;
    words_ = device.make_buffer(packed ? grid_points * 4 : 16);
    decoded_ = device.make_buffer(packed ? grid_points * decoded_floats * 4 : 16);
}

Renderer::~Renderer() = default;

const gpu::RenderPipeline& Renderer::pipeline(Method method)
{
    auto& p = pipelines_[std::size_t(method)];
    if (!p) {
        const gpu::SpecConstant constants[] = {
            {1, std::uint32_t(method)}, {2, segments}, {3, rings}, {4, std::uint32_t(frames_ == FrameSource::packed)}};
        p.emplace(*target_, constants);
    }
    return *p;
}

// Compares each covered pixel's stored frame with the C++ twin's from its
// stored normal, and checks that covered pixels were shaded exactly once and
// uncovered ones never.
static FrameCheck check_frames(Method method, const gpu::DeviceInfo& info, const std::vector<std::uint8_t>& rgba,
                               const std::vector<float>& records, const std::vector<std::uint32_t>& counts)
{
    FrameCheck fc;
    Normals normals;
    gpu::Frames frames;
    for (std::size_t p = 0; p < counts.size(); ++p) {
        const bool covered = rgba[4 * p + 3] == 255;
        fc.covered += covered;
        if (counts[p] != (covered ? 1u : 0u)) ++fc.miscounted;
        if (!covered || counts[p] == 0) continue;
        const float* r = &records[record_floats * p];
        normals.emplace_back(r[0], r[1], r[2]);
        frames.push_back({{r[3], r[4], r[5]}, {r[6], r[7], r[8]}});
    }
    const ToleranceMode mode = tolerance_mode(info);
    fc.exact_required = bit_exact_required(mode);
    fc.agreement = compare(method, normals, frames, mode);
    fc.pass = fc.covered > 0 && fc.miscounted == 0 && fc.agreement.beyond_tolerance == 0 &&
              (!fc.exact_required || fc.agreement.differing == 0);
    return fc;
}

RenderResult Renderer::render(Method method, View view)
{
    const std::size_t pixels = std::size_t(size_) * size_;
    // Poison the records (a NaN no arithmetic makes) and zero the counts, so
    // a pixel the shader missed or hit twice shows.
    std::vector<std::uint32_t> fill(pixels * record_floats, gpu::poison_word);
    records_->write(fill.data(), fill.size() * 4);
    fill.assign(pixels, 0);
    counts_->write(fill.data(), fill.size() * 4);

    std::vector<std::uint32_t> words;
    if (frames_ == FrameSource::packed) {
        words = pack_sphere_frames(method);
        words_->write(words.data(), words.size() * 4);
        fill.assign(grid_points * decoded_floats, gpu::poison_word);
        decoded_->write(fill.data(), fill.size() * 4);
    }
    const gpu::Draw draw = pipeline(method).draw({records_.get(), counts_.get(), words_.get(), decoded_.get()},
                                                 push_words(view, size_), vertex_count);
    target_->run({&draw, 1});
    const auto shaded = target_->read_colour(0);
    const auto tangent = target_->read_colour(1);
    std::vector<float> records(pixels * record_floats);
    records_->read(records.data(), records.size() * 4);
    std::vector<std::uint32_t> counts(pixels);
    counts_->read(counts.data(), counts.size() * 4);

    RenderResult r{method, view, composite(shaded, size_), composite(tangent, size_), {}, {}, {}};
    r.check = check_frames(method, device_.info(), tangent, records, counts);
    if (frames_ == FrameSource::packed) {
        // The pixels' frames are the interpolated tangents, not a method's:
        // what is checked is the vertex stage's decoding, and the coverage.
        std::vector<float> decoded(grid_points * decoded_floats);
        decoded_->read(decoded.data(), decoded.size() * 4);
        r.vertex = check_decoded(method, words, decoded, device_.info().is_exact_cpu_driver());
        r.check.agreement = {};
        r.check.exact_required = false;
        // Every covered pixel once on both drivers, as per pixel: the
        // geometry is the exact sphere (onb_render.vert says why).
        r.check.pass = r.check.covered > 0 && r.check.miscounted == 0 && r.vertex.pass;
    }
    r.seam = seam_measure(tangent, size_, size_);
    return r;
}

std::vector<RenderResult> render_all(gpu::Device& device, const RenderOptions& options)
{
    Renderer renderer(device, options.size, options.frames);
    std::vector<RenderResult> results;
    for (View v : options.views)
        for (Method m : options.methods) {
            if (options.stop && options.stop->load()) return results;
            results.push_back(renderer.render(m, v));
        }
    return results;
}

std::vector<std::string> write_images(const std::vector<RenderResult>& results, const std::string& dir)
{
    std::vector<std::string> files;
    const auto write = [&](const std::string& file, const io::RgbImage& image) {
        const auto bytes = io::encode_png(image);
        io::AtomicOutput out((std::filesystem::path(dir) / file).string());
        out.stream().write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        out.commit();
        files.push_back(file);
    };
    for (const auto& r : results) {
        const std::string stem = std::string(name(r.method)) + "_" + std::string(name(r.view));
        write(stem + ".png", r.shaded);
        write(stem + "_b1.png", r.tangent);
    }
    write("sheet.png", contact_sheet(results));
    return files;
}

void print_render(std::ostream& out, const gpu::DeviceInfo& info, const std::vector<RenderResult>& results)
{
    const bool packed = !results.empty() && results.front().vertex.points > 0;
    out << "onb render on device " << info.index << ": " << info.name << "\n";
    if (packed)
        out << "frames packed per vertex (32 bits, onb_tangent.glsl, the method as reference basis), decoded in the "
               "vertex shader and compared with the C++ decoder "
            << (info.is_exact_cpu_driver() ? "bit for bit" : "within 16 ULP of 1") << "\n";
    else
        out << "frames per pixel in the fragment shader, from the interpolated normal; compared with the C++ twin "
            << (tolerance_mode(info) == ToleranceMode::bit_exact ? "bit for bit where exact"
                                                                 : "within the Vulkan bound")
            << "\n";
    out << "seam: largest colour jump of 0.5 + 0.5 b1 between vertically adjacent pixels, across the centre row "
           "(side: the equator; below: through -z) and anywhere else\n";
    out << std::left << std::setw(15) << "method" << std::setw(7) << "view" << std::right << std::setw(8) << "pixels"
        << std::setw(8) << "differ" << std::setw(8) << "max ulp" << std::setw(8) << "beyond" << std::setw(10)
        << "miscount" << std::setw(8) << "frames" << std::setw(9) << "centre" << std::setw(11) << "elsewhere"
        << "\n";
    for (const auto& r : results) {
        const auto& a = r.check.agreement;
        out << std::left << std::setw(15) << name(r.method) << std::setw(7) << name(r.view) << std::right
            << std::setw(8) << r.check.covered;
        // Packed: the pixels' frames are not a method's, so not compared.
        if (packed)
            out << std::setw(8) << "-" << std::setw(8) << "-" << std::setw(8) << "-";
        else
            out << std::setw(8) << a.differing << std::setw(8) << a.max_ulp << std::setw(8) << a.beyond_tolerance;
        out << std::setw(10) << r.check.miscounted << std::setw(8) << (r.check.pass ? "ok" : "FAIL") << std::fixed
            << std::setprecision(3) << std::setw(9) << r.seam.centre << std::setw(11) << r.seam.elsewhere << "\n";
        if (packed)
            out << "    vertex stage: " << r.vertex.points << " grid points, " << r.vertex.unwritten << " unwritten, "
                << r.vertex.differing << " components differ (largest " << std::scientific << std::setprecision(2)
                << r.vertex.max_abs << ")\n";
        out.unsetf(std::ios::floatfield);
    }
}

nlohmann::json to_json(const gpu::DeviceInfo& info, const RenderOptions& options,
                       const std::vector<RenderResult>& results, const std::vector<std::string>& files)
{
    nlohmann::json j;
    j["device"] = {{"index", info.index}, {"name", info.name}, {"driver", info.driver}};
    j["size"] = options.size;
    j["frames"] = name(options.frames);
    j["tolerance"] = tolerance_mode(info) == ToleranceMode::bit_exact ? "bit-exact where possible" : "vulkan rules";
    j["seam_what"] = "largest |channel difference|/255 of the tangent-field image (0.5 + 0.5 b1) between "
                     "vertically adjacent pixels within 0.95 of the sphere's radius: centre = the pair of rows "
                     "straddling the image centre (side: the equator z = 0; below: through -z), elsewhere = all "
                     "other pairs";
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
        const auto& r = results[i];
        const auto& a = r.check.agreement;
        nlohmann::json row = {{"method", name(r.method)},
                              {"view", name(r.view)},
                              {"frames",
                               {{"pixels", r.check.covered},
                                {"differing_components", a.differing},
                                {"max_ulp", a.max_ulp},
                                {"beyond_tolerance", a.beyond_tolerance},
                                {"miscounted_pixels", r.check.miscounted},
                                {"bit_exact_required", r.check.exact_required},
                                {"pass", r.check.pass}}},
                              {"seam",
                               {{"centre", r.seam.centre},
                                {"centre_x", r.seam.centre_x},
                                {"elsewhere", r.seam.elsewhere},
                                {"elsewhere_x", r.seam.elsewhere_x},
                                {"elsewhere_y", r.seam.elsewhere_y}}}};
        if (options.frames == FrameSource::packed)
            row["vertex_frames"] = {{"points", r.vertex.points},
                                    {"unwritten", r.vertex.unwritten},
                                    {"differing_components", r.vertex.differing},
                                    {"max_abs", r.vertex.max_abs},
                                    {"bit_exact_required", r.vertex.exact_required},
                                    {"pass", r.vertex.pass}};
        if (2 * i + 1 < files.size()) row["files"] = {files[2 * i], files[2 * i + 1]};
        rows.push_back(row);
    }
    j["results"] = rows;
    if (!files.empty()) j["sheet"] = files.back();
    return j;
}

} // namespace onb::study
