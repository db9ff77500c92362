// png.cpp — libpng behind encode_png/decode_png. libpng reports errors by
// longjmp to a setjmp point; here that point is in a function with only
// trivial locals (rows_out, rows_in), so the jump skips no destructor, and
// the callbacks never let a C++ exception into libpng's C frames.
#include "io/png.hpp"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace onb::io {
namespace {

// libpng's error pointer: the message of the last error.
struct Status {
    char message[256] = "error";
};

void on_error(png_structp png, png_const_charp message)
{
    auto* s = static_cast<Status*>(png_get_error_ptr(png));
    std::snprintf(s->message, sizeof s->message, "%s", message ? message : "error");
    png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

struct Writer {
    std::vector<std::uint8_t>* out;
    bool out_of_memory = false;
};

void on_write(png_structp png, png_bytep data, png_size_t length)
{
    auto* w = static_cast<Writer*>(png_get_io_ptr(png));
    try {
        w->out->insert(w->out->end(), data, data + length);
    } catch (...) {
        w->out_of_memory = true;
    }
    if (w->out_of_memory) png_error(png, "out of memory");
}

void on_flush(png_structp) {}

struct Reader {
    std::span<const std::uint8_t> bytes;
    std::size_t at = 0;
};

void on_read(png_structp png, png_bytep data, png_size_t length)
{
    auto* r = static_cast<Reader*>(png_get_io_ptr(png));
    if (length > r->bytes.size() - r->at) png_error(png, "truncated file");
    std::memcpy(data, r->bytes.data() + r->at, length);
    r->at += length;
}

bool rows_out(png_structp png, png_infop info, const RgbImage& image)
{
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (std::uint32_t y = 0; y < image.height; ++y)
        png_write_row(png, image.rgb.data() + std::size_t(y) * image.width * 3);
    png_write_end(png, nullptr);
    return true;
}

// Reads the header into `image` (width, height) and `channels`, then the rows
// into `rgba` (sized by the caller through `size`, called once the header is
// known). Returns false on a libpng error.
bool rows_in(png_structp png, png_infop info, RgbImage& image, std::vector<std::uint8_t>& pixels,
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

} // namespace

std::vector<std::uint8_t> encode_png(const RgbImage& image)
{
    if (image.width == 0 || image.height == 0 || image.rgb.size() != std::size_t(image.width) * image.height * 3)
        throw PngError("internal: empty or inconsistent image");
    Status status;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &status, on_error, on_warning);
    if (!png) throw PngError("libpng: cannot create a write structure");
    png_infop info = png_create_info_struct(png);
    struct Guard {
        png_structp& p;
        png_infop& i;
        ~Guard() { png_destroy_write_struct(&p, &i); }
    } guard{png, info};
    if (!info) throw PngError("libpng: cannot create an info structure");
    std::vector<std::uint8_t> out;
    Writer writer{&out};
    png_set_write_fn(png, &writer, on_write, on_flush);
    if (!rows_out(png, info, image)) throw PngError(std::string("libpng: ") + status.message);
    return out;
}

RgbImage decode_png(std::span<const std::uint8_t> bytes)
{
    if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw PngError("not a PNG file");
    Status status;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &status, on_error, on_warning);
    if (!png) throw PngError("libpng: cannot create a read structure");
    png_infop info = png_create_info_struct(png);
    struct Guard {
        png_structp& p;
        png_infop& i;
        ~Guard() { png_destroy_read_struct(&p, &i, nullptr); }
    } guard{png, info};
    if (!info) throw PngError("libpng: cannot create an info structure");
    Reader reader{bytes};
    png_set_read_fn(png, &reader, on_read);
    RgbImage image;
    std::vector<std::uint8_t> pixels;
    std::size_t channels = 0;
    const char* problem = nullptr;
    if (!rows_in(png, info, image, pixels, channels, problem)) throw PngError(std::string("libpng: ") + status.message);
    if (problem) throw PngError(problem);
    image.rgb.resize(std::size_t(image.width) * image.height * 3);
    for (std::size_t p = 0; p < std::size_t(image.width) * image.height; ++p)
        std::memcpy(&image.rgb[3 * p], &pixels[channels * p], 3);
    return image;
}

} // namespace onb::io
