// render.hpp — `onb render`: one lit sphere per method through a real vertex +
// fragment pipeline, offscreen (gpu/graphics.hpp). The fragment stage builds
// the frame from the interpolated, renormalised normal and stores normal and
// frame per pixel; the host recomputes each frame with the C++ twin and
// compares (bit for bit where check.hpp requires it). Images: the shaded
// sphere (anisotropic GGX, stretched along b1) and the tangent field
// 0.5 + 0.5 b1; the seam measure reads the latter.
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/device.hpp"
#include "gpu/graphics.hpp"
#include "gpu/kernels.hpp"
#include "io/png.hpp"
#include "onb/method.hpp"
#include "study/compare.hpp"

namespace onb::study {

// `side` looks along +y with z up: the equator z = 0 is the horizontal line
// through the image centre. `below` looks up from -z with y up: -z is at the
// centre.
enum class View { side, below };
constexpr std::string_view name(View v)
{
    return v == View::side ? "side" : "below";
}

// The sphere's latitude-longitude grid (onb_render.vert): quads around z and
// from pole to pole; grid points (rings + 1) x segments.
inline constexpr std::uint32_t sphere_segments = 512, sphere_rings = 256;

// The sphere's radius as a fraction of half the image.
inline constexpr double sphere_fraction = 0.9;
// The seam measure only looks at pixels within this fraction of the sphere's
// radius, where the normal faces the camera by more than cos 72 deg: at the
// silhouette neighbouring pixels are far apart on the sphere.
inline constexpr double seam_interior = 0.95;

// The largest colour jump (largest |channel difference| / 255, so 0..1)
// between vertically adjacent tangent-field pixels: across the centre pair
// of rows (side: the equator; below: through -z) against every other pair.
struct Seam {
    double centre = 0, elsewhere = 0;
    std::uint32_t centre_x = 0;                     // column of the centre's largest jump
    std::uint32_t elsewhere_x = 0, elsewhere_y = 0; // upper pixel of the other largest
};

// The seam measure of an RGBA8 tangent-field image (alpha 0: not sphere).
Seam seam_measure(const std::vector<std::uint8_t>& rgba, std::uint32_t width, std::uint32_t height);

// Where the frame comes from: built per pixel in the fragment shader from
// the interpolated normal, or packed per vertex in 32 bits
// (onb_tangent.glsl, tangent d/dphi, the method as its reference basis) and
// decoded in the vertex shader.
enum class FrameSource { per_pixel, packed };
constexpr std::string_view name(FrameSource f)
{
    return f == FrameSource::per_pixel ? "per-pixel" : "packed";
}

// With packed frames: the vertex stage's decoded frames (n, t, w) against
// the C++ decoder (onb/tangent.hpp) on the same words.
struct VertexCheck {
    std::uint64_t points = 0;    // grid points
    std::uint64_t unwritten = 0; // points no vertex invocation stored
    std::uint64_t differing = 0; // components not bit-identical
    double max_abs = 0;          // largest |device - reference| component
    bool exact_required = false; // bit for bit (lavapipe)
    bool pass = false;
};

struct FrameCheck {
    std::uint64_t covered = 0;    // pixels the sphere covers (alpha 255)
    std::uint64_t miscounted = 0; // pixels shaded other than exactly once (or covered but unshaded)
    Agreement agreement;          // the stored frames against the C++ twin from the stored normals
    bool exact_required = false;  // bit for bit (check.hpp's rule for this method and device)
    bool pass = false;
};

struct RenderResult {
    Method method;
    View view;
    io::RgbImage shaded, tangent; // composited over the background
    FrameCheck check;             // per-pixel frames (not compared with packed ones)
    VertexCheck vertex;           // packed frames only
    Seam seam;
};

// The pipelines and images for one size, reused across methods and views.
class Renderer {
public:
    Renderer(gpu::Device& device, std::uint32_t size, FrameSource frames = FrameSource::per_pixel);
    ~Renderer();
    RenderResult render(Method method, View view);

private:
    const gpu::RenderPipeline& pipeline(Method method);

    gpu::Device& device_;
    std::uint32_t size_;
    FrameSource frames_;
    std::unique_ptr<gpu::Offscreen> target_;
    std::vector<std::optional<gpu::RenderPipeline>> pipelines_; // by method id, made when first used
    std::unique_ptr<gpu::Buffer> records_, counts_, words_, decoded_;
};

struct RenderOptions {
    std::vector<Method> methods{all_methods.begin(), all_methods.end()};
    std::vector<View> views{View::side, View::below};
    std::uint32_t size = 512; // even, so a pair of rows straddles the centre line
    FrameSource frames = FrameSource::per_pixel;
    // Set (by a signal handler) to stop between renders.
    const std::atomic<bool>* stop = nullptr;
};

// Every method in every view, on one Renderer; fewer when options.stop was
// set.
std::vector<RenderResult> render_all(gpu::Device& device, const RenderOptions& options);

// Writes <method>_<view>.png (shaded), <method>_<view>_b1.png (tangent field)
// and sheet.png (contact_sheet) into `dir`, each whole or not at all
// (io/output.hpp). Returns the file names, in that order per result, then
// the sheet. Throws OutputError naming the file. `onb render` writes them
// into a staging folder and moves them into place once all are written.
std::vector<std::string> write_images(const std::vector<RenderResult>& results, const std::string& dir);

// The table `onb render` prints, and its JSON (with the files written).
void print_render(std::ostream& out, const gpu::DeviceInfo& info, const std::vector<RenderResult>& results);
nlohmann::json to_json(const gpu::DeviceInfo& info, const RenderOptions& options,
                       const std::vector<RenderResult>& results, const std::vector<std::string>& files);

// Packed frames: one word per grid point (i from +z, j around z, index
// i * segments + j) from the normal and the tangent d/dphi in double
// rounded to float, w = +1, packed with `reference` as the reference basis.
std::vector<std::uint32_t> pack_sphere_frames(Method reference);

// The decoded frames the vertex stage stored (7 floats per grid point,
// poison where none was stored) against onb::unpack_tangent_frame.
VertexCheck check_decoded(Method reference, const std::vector<std::uint32_t>& words, const std::vector<float>& decoded,
                          bool exact_required);

// Where the contact sheet puts each text (top left corner, io/compose.hpp's
// font at `scale`) and each half-size image (results[result], its shaded or
// its tangent image), in pixels. The labels' scale and the columns' width
// follow the cell size, so no text overlaps another or an image, and none
// leaves the sheet (tests/test_render.cpp, Sheet.*).
struct SheetText {
    std::uint32_t x = 0, y = 0;
    std::string text;
    int scale = 1;
};
struct SheetImage {
    std::uint32_t x = 0, y = 0;
    std::size_t result = 0;
    bool tangent = false;
};
struct SheetPlacement {
    std::uint32_t width = 0, height = 0, cell = 0; // cell: a half-size image's side
    std::vector<SheetText> texts;
    std::vector<SheetImage> images;
};
SheetPlacement sheet_placement(const std::vector<RenderResult>& results);

// One image of all results: a column per method; per view a row of shaded
// spheres and a row of tangent fields, at half size, labelled.
io::RgbImage contact_sheet(const std::vector<RenderResult>& results);

} // namespace onb::study
