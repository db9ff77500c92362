// png_decode.hpp — PNG files back into pixels, for the tests only (`onb`
// itself writes PNGs and never reads one: io/png.hpp). libpng reports errors
// by longjmp; the setjmp point is in png_rows_in, whose locals are trivial,
// so the jump skips no destructor.
#pragma once

// libpng comes with onb_io (a static library links it for its users).
#include <png.h>

#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "io/png.hpp"

namespace onb::test {

// libpng's error pointer: the message of the last error.
struct PngStatus {
    char message[256] = "error";
};

inline void png_on_error(png_structp png, png_const_charp message)
{
    auto* s = static_cast<PngStatus*>(png_get_error_ptr(png));
    std::snprintf(s->message, sizeof s->message, "%s", message ? message : "error");
    png_longjmp(png, 1);
}

inline void png_on_warning(png_structp, png_const_charp) {}

struct PngReader {
    std::span<const std::uint8_t> bytes;
    std::size_t at = 0;
};

inline void png_on_read(png_structp png, png_bytep data, png_size_t length)
{
    auto* r = static_cast<PngReader*>(png_get_io_ptr(png));
    if (length > r->bytes.size() - r->at) png_error(png, "truncated file");
    std::memcpy(data, r->bytes.data() + r->at, length);
    r->at += length;
}

// Reads the header into `image` (width, height) and `channels`, then the rows
// into `pixels`; `problem` says why a readable file is refused. Returns false
// on a libpng error.
inline bool png_rows_in(png_structp png, png_infop info, io::RgbImage& image, std::vector<std::uint8_t>& pixels,
                        std::size_t& channels, const char*& problem)
{
    if (setjmp(png_jmpbuf(png))) return false;
    png_read_info(png, info);
    const auto type = png_get_color_type(png, info);
    if (png_get_bit_depth(png, info) != 8 || (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGB_ALPHA)) {
        problem = "not an 8-bit RGB or RGBA PNG";
        return true;
    }
    if (png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) {
        problem = "interlaced PNG";
        return true;
    }
    image.width = png_get_image_width(png, info);
    image.height = png_get_image_height(png, info);
    channels = type == PNG_COLOR_TYPE_RGB ? 3 : 4;
    if (std::size_t(image.width) * image.height > (std::size_t(1) << 28)) {
        problem = "image too large";
        return true;
    }
    pixels.resize(std::size_t(image.width) * image.height * channels); // may throw: no libpng frame below
    for (std::uint32_t y = 0; y < image.height; ++y)
        png_read_row(png, pixels.data() + std::size_t(y) * image.width * channels, nullptr);
    return true;
}

// An 8-bit RGB or RGBA PNG (alpha dropped). Throws io::PngError on
// anything else or on a damaged file.
inline io::RgbImage decode_png(std::span<const std::uint8_t> bytes)
{
    if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw io::PngError("not a PNG file");
    PngStatus status;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &status, png_on_error, png_on_warning);
    if (!png) throw io::PngError("libpng: cannot create a read structure");
    png_infop info = png_create_info_struct(png);
    struct Guard {
        png_structp& p;
        png_infop& i;
        ~Guard() { png_destroy_read_struct(&p, &i, nullptr); }
    } guard{png, info};
    if (!info) throw io::PngError("libpng: cannot create an info structure");
    PngReader reader{bytes};
    png_set_read_fn(png, &reader, png_on_read);
    io::RgbImage image;
    std::vector<std::uint8_t> pixels;
    std::size_t channels = 0;
    const char* problem = nullptr;
    if (!png_rows_in(png, info, image, pixels, channels, problem))
        throw io::PngError(std::string("libpng: ") + status.message);
    if (problem) throw io::PngError(problem);
    image.rgb.resize(std::size_t(image.width) * image.height * 3);
    for (std::size_t p = 0; p < std::size_t(image.width) * image.height; ++p)
        std::memcpy(&image.rgb[3 * p], &pixels[channels * p], 3);
    return image;
}

} // namespace onb::test
