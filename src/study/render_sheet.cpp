// render_sheet.cpp — `onb render`'s contact sheet: a column per method, and
// per view a row of shaded spheres and a row of tangent fields, each cell
// the image at half size, labelled with a built-in 5x7 pixel font (so no font
// library is needed).
#include <algorithm>
#include <cstdio>
#include <array>
#include <map>
#include <string>

#include "study/render.hpp"

namespace onb::render {
namespace {

// 5x7 glyphs, one byte per row (bit 4 = leftmost column).
const std::map<char, std::array<std::uint8_t, 7>>& glyphs()
{
    static const std::map<char, std::array<std::uint8_t, 7>> g = {
        {'a', {0x00, 0x00, 0x0e, 0x01, 0x0f, 0x11, 0x0f}}, {'b', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1e}},
        {'c', {0x00, 0x00, 0x0e, 0x10, 0x10, 0x11, 0x0e}}, {'d', {0x01, 0x01, 0x0d, 0x13, 0x11, 0x11, 0x0f}},
        {'e', {0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e}}, {'f', {0x06, 0x09, 0x08, 0x1c, 0x08, 0x08, 0x08}},
        {'g', {0x00, 0x00, 0x0f, 0x11, 0x0f, 0x01, 0x0e}}, {'h', {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11}},
        {'i', {0x04, 0x00, 0x0c, 0x04, 0x04, 0x04, 0x0e}}, {'j', {0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0c}},
        {'k', {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}}, {'l', {0x0c, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}},
        {'m', {0x00, 0x00, 0x1a, 0x15, 0x15, 0x11, 0x11}}, {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}},
        {'o', {0x00, 0x00, 0x0e, 0x11, 0x11, 0x11, 0x0e}}, {'p', {0x00, 0x00, 0x1e, 0x11, 0x1e, 0x10, 0x10}},
        {'q', {0x00, 0x00, 0x0d, 0x13, 0x0f, 0x01, 0x01}}, {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}},
        {'s', {0x00, 0x00, 0x0e, 0x10, 0x0e, 0x01, 0x1e}}, {'t', {0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06}},
        {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0d}}, {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0a, 0x04}},
        {'w', {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0a}}, {'x', {0x00, 0x00, 0x11, 0x0a, 0x04, 0x0a, 0x11}},
        {'y', {0x00, 0x00, 0x11, 0x11, 0x0f, 0x01, 0x0e}}, {'z', {0x00, 0x00, 0x1f, 0x02, 0x04, 0x08, 0x1f}},
        {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
        {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}}, {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
        {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
        {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
        {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}}, {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
        {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}}, {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}},
        {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}}, {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}},
        {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
        {',', {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}}, {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}},
        {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}}, {';', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x04, 0x08}},
        {' ', {0, 0, 0, 0, 0, 0, 0}},
    };
    return g;
}

// Labels at 3x (legible when a README shows the sheet at half size), the
// legend at 2x.
constexpr int glyph_scale = 3, legend_scale = 2;
constexpr std::uint32_t line = 7 * glyph_scale + 10;  // one line of labels with its spacing
constexpr std::uint32_t margin = 7 * 6 * glyph_scale; // the row labels' column

void put_text(io::RgbImage& img, std::uint32_t x0, std::uint32_t y0, const std::string& text,
              int scale = glyph_scale)
{
    const auto& g = glyphs();
    std::uint32_t x = x0;
    for (char ch : text) {
        const auto it = g.find(ch);
        if (it != g.end())
            for (int r = 0; r < 7; ++r)
                for (int c = 0; c < 5; ++c)
                    if (it->second[r] & (0x10 >> c))
                        for (int dy = 0; dy < scale; ++dy)
                            for (int dx = 0; dx < scale; ++dx) {
                                const std::uint32_t px = x + c * scale + dx, py = y0 + r * scale + dy;
                                if (px < img.width && py < img.height)
                                    std::fill_n(&img.rgb[3 * (std::size_t(py) * img.width + px)], 3, 235);
                            }
        x += 6 * scale;
    }
}

// `src` halved (2x2 box average) into `dst` at (x0, y0).
void put_half(io::RgbImage& dst, std::uint32_t x0, std::uint32_t y0, const io::RgbImage& src)
{
    for (std::uint32_t y = 0; y < src.height / 2; ++y)
        for (std::uint32_t x = 0; x < src.width / 2; ++x)
            for (int c = 0; c < 3; ++c) {
                int sum = 0;
                for (int d = 0; d < 4; ++d)
                    sum += src.rgb[3 * (std::size_t(2 * y + d / 2) * src.width + 2 * x + d % 2) + c];
                dst.rgb[3 * (std::size_t(y0 + y) * dst.width + x0 + x) + c] = std::uint8_t((sum + 2) / 4);
            }
}

} // namespace

// Three decimals: the seam figures as `onb render` prints them.
std::string fixed3(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return buf;
}

io::RgbImage contact_sheet(const std::vector<Result>& results)
{
    std::vector<Method> methods;
    std::vector<View> views;
    for (const auto& r : results) {
        if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
        if (std::find(views.begin(), views.end(), r.view) == views.end()) views.push_back(r.view);
    }
    // Per view: shaded row, tangent row, the seam figures' line, a gap.
    const std::uint32_t cell = results.front().shaded.width / 2, band = 2 * cell + 2 * line;
    io::RgbImage sheet;
    sheet.width = margin + cell * std::uint32_t(methods.size());
    sheet.height = line + band * std::uint32_t(views.size()) + 2 * line;
    sheet.rgb.assign(std::size_t(sheet.width) * sheet.height * 3, 20);
    for (std::size_t m = 0; m < methods.size(); ++m)
        put_text(sheet, margin + std::uint32_t(m) * cell + 4, 4, std::string(name(methods[m])));
    for (const auto& r : results) {
        const auto m = std::uint32_t(std::find(methods.begin(), methods.end(), r.method) - methods.begin());
        const auto v = std::uint32_t(std::find(views.begin(), views.end(), r.view) - views.begin());
        const std::uint32_t x = margin + m * cell, y = line + v * band;
        put_half(sheet, x, y, r.shaded);
        put_half(sheet, x, y + cell, r.tangent);
        put_text(sheet, x + 4, y + 2 * cell + 4, fixed3(r.seam.centre) + " / " + fixed3(r.seam.elsewhere));
        if (m == 0) {
            put_text(sheet, 4, y + cell / 2 - 10, std::string(name(r.view)));
            put_text(sheet, 4, y + cell + cell / 2 - 14, std::string(name(r.view)));
            put_text(sheet, 4, y + cell + cell / 2 + 14, "b1");
            put_text(sheet, 4, y + 2 * cell + 4, "seam");
        }
    }
    put_text(sheet, 4, sheet.height - 2 * line + 6,
             "b1 rows: colour = 0.5 + 0.5 b1. seam: largest colour jump between vertically adjacent pixels, "
             "across the centre row / anywhere else",
             legend_scale);
    put_text(sheet, 4, sheet.height - line + 4,
             "(centre row - side: the equator z = 0; below: through -z)", legend_scale);
    return sheet;
}

} // namespace onb::render
