// test_render.cpp — `onb render`'s scene at CI size (64 x 64) on the test
// device: the fragment stage's frames against the C++ twin, each pixel
// shaded once, the seam measure's ordering, the PNGs (size, not blank), the
// validation layer silent, and the fragment pass of `onb bench`.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <cmath>
#include <cstring>

#include "io/compose.hpp"
#include "io/png.hpp"
#include "onb/tangent.hpp"
#include "study/bench_fragment.hpp"
#include "study/render.hpp"
#include "png_decode.hpp"
#include "temp_dir.hpp"
#include "test_support.hpp"

namespace onb {
namespace {

constexpr std::uint32_t ci_size = 64;

// One render of every method and view, shared by the tests below.
const std::vector<study::RenderResult>& results()
{
    static const std::vector<study::RenderResult> r = study::render_all(test::device(), {.size = ci_size});
    return r;
}

const study::RenderResult& find(Method m, study::View v)
{
    for (const auto& r : results())
        if (r.method == m && r.view == v) return r;
    throw std::logic_error("no such result");
}

// The README's claim: all 14 renders (7 methods, 2 views) match the C++ twin
// bit for bit on lavapipe, Hughes-Moller and Stark included; elsewhere
// wherever the check asks for bits.
TEST(Render, FragmentFramesMatchTheReference)
{
    const bool lavapipe = test::device().info().is_exact_cpu_driver();
    EXPECT_EQ(results().size(), 2 * all_methods.size());
    for (const auto& r : results()) {
        SCOPED_TRACE(std::string(name(r.method)) + " " + std::string(study::name(r.view)));
        // The sphere covers about pi (0.9 * 32)^2 pixels.
        EXPECT_GT(r.check.covered, 2400u);
        EXPECT_LT(r.check.covered, 2800u);
        EXPECT_EQ(r.check.miscounted, 0u) << "pixels shaded other than exactly once";
        EXPECT_EQ(r.check.agreement.components, 6 * r.check.covered);
        EXPECT_EQ(r.check.agreement.beyond_tolerance, 0u);
        if (lavapipe) {
            EXPECT_TRUE(r.check.exact_required);
        }
        if (lavapipe || r.check.exact_required) {
            EXPECT_EQ(r.check.agreement.differing, 0u) << "not bit for bit";
        }
        EXPECT_TRUE(r.check.pass);
    }
}

TEST(Render, SeamOrderingSideView)
{
    using study::View;
    const auto& b = find(Method::branchless, View::side).seam;
    const auto& c = find(Method::continuous, View::side).seam;
    const auto& f = find(Method::frisvad, View::side).seam;
    // Branchless turns b1 by 180 deg - 2 phi across the equator: a jump of
    // most of the colour range there, and nothing like it elsewhere.
    EXPECT_GT(b.centre, 10 * c.centre);
    EXPECT_GT(b.centre, 10 * f.centre);
    EXPECT_GT(b.centre, 10 * b.elsewhere);
    EXPECT_GT(find(Method::revised, View::side).seam.centre, 10 * c.centre);
    // Below, the centre row runs through -z: Frisvad's and continuous's
    // singular point, where branchless is smooth.
    EXPECT_GT(find(Method::continuous, View::below).seam.centre,
              10 * find(Method::branchless, View::below).seam.centre);
}

TEST(Render, SeamMeasureFindsAPlantedJump)
{
    // A uniform disc with one colour step across the centre rows at x = 40,
    // and a smaller one between rows 20 and 21 at x = 30.
    const std::uint32_t n = 64;
    std::vector<std::uint8_t> rgba(4 * n * n, 0);
    for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
            std::uint8_t* p = &rgba[4 * (y * n + x)];
            p[0] = p[1] = p[2] = 100;
            p[3] = 255;
            if (x == 40 && y >= n / 2) p[1] = 200;
            if (x == 30 && y <= 20) p[2] = 151;
        }
    const auto s = study::seam_measure(rgba, n, n);
    EXPECT_DOUBLE_EQ(s.centre, 100 / 255.0);
    EXPECT_EQ(s.centre_x, 40u);
    EXPECT_DOUBLE_EQ(s.elsewhere, 51 / 255.0);
    EXPECT_EQ(s.elsewhere_x, 30u);
    EXPECT_EQ(s.elsewhere_y, 20u);
    // Pixels off the sphere (alpha 0) do not count.
    for (std::uint32_t x = 0; x < n; ++x) rgba[4 * ((n / 2) * n + x) + 3] = 0;
    EXPECT_EQ(study::seam_measure(rgba, n, n).centre, 0.0);
}

std::size_t colours(const io::RgbImage& img)
{
    std::set<std::uint32_t> c;
    for (std::size_t p = 0; p < std::size_t(img.width) * img.height; ++p)
        c.insert(img.rgb[3 * p] << 16 | img.rgb[3 * p + 1] << 8 | img.rgb[3 * p + 2]);
    return c.size();
}

TEST(Render, PngsHaveTheAskedSizeAndAreNotBlank)
{
    const test::TempDir tmp;
    const auto& dir = tmp.path();
    const auto files = study::write_images(results(), dir.string());
    ASSERT_EQ(files.size(), 2 * results().size() + 1);
    for (std::size_t i = 0; i < files.size(); ++i) {
        SCOPED_TRACE(files[i]);
        std::ifstream in(dir / files[i], std::ios::binary);
        const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
        const auto img = test::decode_png(bytes);
        if (i + 1 < files.size()) {
            EXPECT_EQ(img.width, ci_size);
            EXPECT_EQ(img.height, ci_size);
        } else { // the sheet: a column per method, half-size cells
            EXPECT_GT(img.width, 7 * ci_size / 2);
            EXPECT_GT(img.height, 4 * ci_size / 2);
        }
        EXPECT_GT(colours(img), 2u);
        const auto& r = results()[std::min(i / 2, results().size() - 1)];
        if (i + 1 < files.size()) {
            EXPECT_EQ(img.rgb, i % 2 ? r.tangent.rgb : r.shaded.rgb);
        }
    }
}

TEST(Render, PngRoundTripAndDamage)
{
    io::RgbImage img{3, 2, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18}};
    auto bytes = io::encode_png(img);
    EXPECT_EQ(test::decode_png(bytes).rgb, img.rgb);
    bytes.resize(bytes.size() / 2);
    EXPECT_THROW(test::decode_png(bytes), io::PngError);
    EXPECT_THROW(test::decode_png(std::vector<std::uint8_t>(20, 7)), io::PngError);
}

TEST(Render, ValidationLayerSilent)
{
    if (!std::getenv("ONB_TEST_VALIDATION")) GTEST_SKIP() << "validation layer off (ONB_TEST_VALIDATION unset)";
    (void)results();
    (void)study::fragment_section(test::device(), 1, 64, 32);
    EXPECT_EQ(test::device().validation_messages(), 0u);
}

TEST(Render, FragmentPassTimesEveryMethod)
{
    const auto j = study::fragment_section(test::device(), 2, 64, 32);
    EXPECT_GT(j["without_frame"]["ms"].get<double>(), 0.0);
    for (Method m : all_methods) {
        const auto& e = j[std::string(name(m))];
        EXPECT_GT(e["ms"].get<double>(), 0.0);
        EXPECT_LE(e["min"].get<double>(), e["ms"].get<double>());
        EXPECT_LE(e["ms"].get<double>(), e["max"].get<double>());
        EXPECT_TRUE(e.contains("net_ns_per_pixel"));
    }
}

} // namespace
} // namespace onb

namespace onb {
namespace {

// --frames packed: one word per grid point, decoded in the vertex stage;
// on lavapipe the C++ decoder's bits for every reference (the README's claim).
TEST(RenderPacked, VertexFramesMatchTheDecoder)
{
    study::RenderOptions o;
    o.size = ci_size;
    o.frames = study::FrameSource::packed;
    o.methods.assign(all_methods.begin(), all_methods.end());
    const auto packed = study::render_all(test::device(), o);
    const bool lavapipe = test::device().info().is_exact_cpu_driver();
    std::set<Method> seen;
    for (const auto& r : packed) seen.insert(r.method);
    EXPECT_EQ(seen.size(), all_methods.size());
    for (const auto& r : packed) {
        SCOPED_TRACE(std::string(name(r.method)) + " " + std::string(study::name(r.view)));
        EXPECT_EQ(r.vertex.points, std::size_t(study::sphere_rings + 1) * study::sphere_segments);
        EXPECT_EQ(r.vertex.unwritten, 0u);
        // Each covered pixel shaded once on every driver (SwiftShader's 4
        // sub-pixel bits shaded rim pixels up to 7 times while the positions
        // were the decoded normals; onb_render.vert).
        EXPECT_EQ(r.check.miscounted, 0u) << "pixels shaded other than exactly once";
        if (lavapipe) {
            EXPECT_EQ(r.vertex.differing, 0u) << "not bit for bit on lavapipe";
        }
        EXPECT_TRUE(r.vertex.pass);
    }
    // The stored tangent is d/dphi whatever the reference basis: no
    // equator seam, even with branchless as the reference.
    EXPECT_LT(10 * packed[0].seam.centre, find(Method::branchless, study::View::side).seam.centre);
    if (std::getenv("ONB_TEST_VALIDATION")) {
        EXPECT_EQ(test::device().validation_messages(), 0u);
    }
}

TEST(RenderPacked, DecodedCheckSeesADifferenceAndAGap)
{
    const auto words = study::pack_sphere_frames(Method::continuous);
    std::vector<float> decoded;
    for (auto w : words) {
        const auto f = unpack_tangent_frame(Method::continuous, tangent_bits32, w);
        decoded.insert(decoded.end(), {f.n.x, f.n.y, f.n.z, f.t.x, f.t.y, f.t.z, f.w});
    }
    EXPECT_TRUE(study::check_decoded(Method::continuous, words, decoded, true).pass);
    decoded[7 * 5 + 3] = std::nextafter(decoded[7 * 5 + 3], 2.0f);
    const auto one = study::check_decoded(Method::continuous, words, decoded, true);
    EXPECT_EQ(one.differing, 1u);
    EXPECT_FALSE(one.pass);
    EXPECT_TRUE(study::check_decoded(Method::continuous, words, decoded, false).pass); // within the bound
    const std::uint32_t poison = 0x7fa5a5a5u;
    std::memcpy(&decoded[7 * 9], &poison, 4);
    EXPECT_EQ(study::check_decoded(Method::continuous, words, decoded, false).unwritten, 1u);
}

} // namespace
} // namespace onb

// The contact sheet's layout (CPU only: results with images of the size
// asked and no pixels): at every size no text overlaps another text or an
// image, and all of it lies on the sheet. Before the layout followed the cell,
// method names and seam figures printed over each other at --size 128 and the
// legend was cut at the right edge.
namespace onb {
namespace {

struct Box {
    std::uint32_t x0, y0, x1, y1; // [x0, x1) x [y0, y1)
    std::string what;
};

bool overlap(const Box& a, const Box& b)
{
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

std::vector<Box> boxes(const study::SheetPlacement& l)
{
    std::vector<Box> out;
    for (const auto& t : l.texts)
        out.push_back(
            {t.x, t.y, t.x + io::text_width(t.text, t.scale), t.y + io::text_height(t.scale), "text '" + t.text + "'"});
    for (const auto& i : l.images)
        out.push_back({i.x, i.y, i.x + l.cell, i.y + l.cell, "image " + std::to_string(i.result)});
    return out;
}

std::vector<study::RenderResult> sized_results(std::uint32_t size, bool pixels)
{
    std::vector<study::RenderResult> results;
    for (const Method m : all_methods)
        for (const study::View v : {study::View::side, study::View::below}) {
            study::RenderResult r{};
            r.method = m;
            r.view = v;
            r.shaded.width = r.shaded.height = r.tangent.width = r.tangent.height = size;
            if (pixels) r.shaded.rgb = r.tangent.rgb = std::vector<std::uint8_t>(std::size_t(size) * size * 3, 90);
            r.seam.centre = 1.732; // the widest figures: 5 characters each
            r.seam.elsewhere = 0.5;
            results.push_back(std::move(r));
        }
    return results;
}

TEST(Sheet, TextNeverOverlapsAndStaysOnTheSheetAtEverySize)
{
    for (const std::uint32_t size : {16u, 64u, 128u, 256u, 512u, 2048u}) {
        SCOPED_TRACE("--size " + std::to_string(size));
        const study::SheetPlacement l = study::sheet_placement(sized_results(size, false));
        EXPECT_EQ(l.cell, size / 2);
        const auto all = boxes(l);
        const std::size_t k = all_methods.size();
        EXPECT_EQ(l.images.size(), k * 2 * 2u);
        EXPECT_GE(l.texts.size(), k * 2 + k + 2 * 4 + 2u); // seams, names, row labels, the legend's lines
        for (std::size_t i = 0; i < all.size(); ++i) {
            EXPECT_TRUE(all[i].x1 <= l.width && all[i].y1 <= l.height) << all[i].what << " leaves the sheet";
            for (std::size_t j = i + 1; j < all.size(); ++j)
                EXPECT_FALSE(overlap(all[i], all[j])) << all[i].what << " overlaps " << all[j].what;
        }
    }
}

TEST(Sheet, TheDrawnSheetHasTheLayoutsSize)
{
    const auto results = sized_results(64, true);
    const study::SheetPlacement l = study::sheet_placement(results);
    const io::RgbImage sheet = study::contact_sheet(results);
    EXPECT_EQ(sheet.width, l.width);
    EXPECT_EQ(sheet.height, l.height);
    EXPECT_EQ(sheet.rgb.size(), std::size_t(l.width) * l.height * 3);
}

} // namespace
} // namespace onb
