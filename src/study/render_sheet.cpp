// render_sheet.cpp — `onb render`'s contact sheet: a column per method, and
// per view a row of shaded spheres and a row of tangent fields, each cell
// the image at half size, labelled in io/compose.hpp's pixel font (so no font
// library is needed). The placement is computed first (sheet_placement), then
// drawn, so the tests can check it.
#include <algorithm>
#include <iterator>
#include <cstdio>
#include <string>

#include "io/compose.hpp"
#include "study/render.hpp"

namespace onb::study {
namespace {

const char* const caption[] = {
    "b1 rows: colour = 0.5 + 0.5 b1. seam: largest colour jump between vertically adjacent pixels, "
    "across the centre row / anywhere else",
    "(centre row - side: the equator z = 0; below: through -z)",
};
// Packed frames: the column names the encoding's reference basis; every
// reference stores the same tangent (d/dphi), so the columns agree.
const char* const packed_caption =
    "packed: one 32-bit word per vertex (onb-tangent-1); the method of each column is the reference basis the angle is "
    "coded against, and all store the same tangent (d/dphi), so the columns agree";

// Three decimals: the seam figures as `onb render` prints them.
std::string fixed3(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return buf;
}

std::string seam_text(const RenderResult& r)
{
    return fixed3(r.seam.centre) + " / " + fixed3(r.seam.elsewhere);
}

template <class T>
std::uint32_t index_of(const std::vector<T>& v, T x)
{
    return std::uint32_t(std::find(v.begin(), v.end(), x) - v.begin());
}

// Sizes in pixels. Labels are at 3x where they fit a cell (legible when a
// README shows the sheet at half size), smaller for small cells; a column
// widens beyond its cell only where even 1x does not fit. The legend is one
// step smaller than the labels.
struct Metrics {
    int scale = 3, legend = 2;
    std::uint32_t cell = 0, column = 0, row = 0;  // a row holds one image and its labels
    std::uint32_t line = 0, margin = 0, band = 0; // band: one view's two rows and seam line
};

Metrics metrics_of(const std::vector<RenderResult>& results, const std::vector<Method>& methods)
{
    std::vector<std::string> in_columns;
    for (const Method m : methods) in_columns.emplace_back(name(m));
    for (const auto& r : results) in_columns.push_back(seam_text(r));
    auto widest = [&](const std::vector<std::string>& texts, int scale) {
        std::uint32_t w = 0;
        for (const auto& t : texts) w = std::max(w, io::text_width(t, scale));
        return w;
    };
    Metrics m;
    m.cell = results.front().shaded.width / 2;
    while (m.scale > 1 && widest(in_columns, m.scale) + 8 > m.cell) --m.scale;
    m.legend = std::max(1, m.scale - 1);
    m.column = std::max(m.cell, widest(in_columns, m.scale) + 8);
    m.line = io::text_height(m.scale) + 10;
    std::vector<std::string> row_labels{"seam", "b1"};
    for (const auto& r : results) row_labels.emplace_back(name(r.view));
    m.margin = std::max(7 * 6 * std::uint32_t(m.scale), widest(row_labels, m.scale) + 8);
    // The tangent row's two labels, one pitch apart, with 2 px above and below.
    const std::uint32_t pitch = io::text_height(m.scale) + 7;
    m.row = std::max(m.cell, pitch + io::text_height(m.scale) + 4);
    m.band = 2 * m.row + 2 * m.line;
    return m;
}

// The labels left of one view's rows, centred on each row.
void add_row_labels(SheetPlacement& l, const Metrics& m, View view, std::uint32_t y)
{
    const std::uint32_t h = io::text_height(m.scale), pitch = h + 7;
    const std::uint32_t shaded_mid = y + m.row / 2, tangent_top = y + m.row + m.row / 2 - pitch / 2;
    l.texts.push_back({4, shaded_mid - h / 2, std::string(name(view)), m.scale});
    l.texts.push_back({4, tangent_top, std::string(name(view)), m.scale});
    l.texts.push_back({4, tangent_top + pitch, "b1", m.scale});
    l.texts.push_back({4, y + 2 * m.row + 4, "seam", m.scale});
}

} // namespace

SheetPlacement sheet_placement(const std::vector<RenderResult>& results)
{
    std::vector<Method> methods;
    std::vector<View> views;
    for (const auto& r : results) {
        if (index_of(methods, r.method) == methods.size()) methods.push_back(r.method);
        if (index_of(views, r.view) == views.size()) views.push_back(r.view);
    }
    const Metrics m = metrics_of(results, methods);
    SheetPlacement l;
    l.cell = m.cell;
    l.width = m.margin + m.column * std::uint32_t(methods.size());
    std::vector<std::string> legend;
    std::vector<std::string> paragraphs(std::begin(caption), std::end(caption));
    if (!results.empty() && results.front().vertex.points > 0) paragraphs.push_back(packed_caption);
    for (const auto& paragraph : paragraphs)
        for (auto& line : io::wrap_text(paragraph, m.legend, l.width - 8)) legend.push_back(std::move(line));
    const std::uint32_t legend_top = m.line + m.band * std::uint32_t(views.size());
    l.height = legend_top + m.line * std::uint32_t(legend.size());
    for (std::size_t i = 0; i < methods.size(); ++i)
        l.texts.push_back({m.margin + std::uint32_t(i) * m.column + 4, 4, std::string(name(methods[i])), m.scale});
    for (std::size_t i = 0; i < results.size(); ++i) {
        const RenderResult& r = results[i];
        const std::uint32_t x = m.margin + index_of(methods, r.method) * m.column;
        const std::uint32_t y = m.line + index_of(views, r.view) * m.band;
        l.images.push_back({x, y, i, false});
        l.images.push_back({x, y + m.row, i, true});
        l.texts.push_back({x + 4, y + 2 * m.row + 4, seam_text(r), m.scale});
        if (r.method == methods.front()) add_row_labels(l, m, r.view, y);
    }
    // The legend's lines are a little closer than the labels' lines.
    for (std::size_t i = 0; i < legend.size(); ++i)
        l.texts.push_back({4, legend_top + 6 + std::uint32_t(i) * (m.line - 2), legend[i], m.legend});
    return l;
}

io::RgbImage contact_sheet(const std::vector<RenderResult>& results)
{
    const SheetPlacement l = sheet_placement(results);
    io::RgbImage sheet;
    sheet.width = l.width;
    sheet.height = l.height;
    sheet.rgb.assign(std::size_t(sheet.width) * sheet.height * 3, 20);
    for (const SheetImage& i : l.images)
        io::put_half(sheet, i.x, i.y, i.tangent ? results[i.result].tangent : results[i.result].shaded);
    for (const SheetText& t : l.texts) io::put_text(sheet, t.x, t.y, t.text, t.scale);
    return sheet;
}

} // namespace onb::study
