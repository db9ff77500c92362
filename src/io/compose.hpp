// compose.hpp — images put together from images and text, without a font
// library: a built-in 5x7 pixel font (lower case, digits, some punctuation)
// drawn at an integer scale, word wrapping in that font, and a half-size copy
// of an image into another. `onb render`'s contact sheet is made with it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/png.hpp"

namespace onb::io {

// Glyphs are 5 x 7 pixels on a 6-pixel advance, times `scale`.
constexpr std::uint32_t glyph_rows = 7;
std::uint32_t text_width(const std::string& text, int scale);
inline std::uint32_t text_height(int scale)
{
    return glyph_rows * std::uint32_t(scale);
}

// Draws `text` with its top left corner at (x0, y0), in light grey; pixels
// outside the image are dropped. Characters without a glyph leave a gap.
void put_text(RgbImage& img, std::uint32_t x0, std::uint32_t y0, const std::string& text, int scale);

// `text` broken at spaces into lines of at most `width` pixels at `scale` (a
// word wider than that is a line of its own).
std::vector<std::string> wrap_text(const std::string& text, int scale, std::uint32_t width);

// `src` halved (2x2 box average) into `dst` at (x0, y0).
void put_half(RgbImage& dst, std::uint32_t x0, std::uint32_t y0, const RgbImage& src);

} // namespace onb::io
