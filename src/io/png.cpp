// png.cpp — libpng behind encode_png (the tests' decoder is tests/png_decode.hpp). libpng reports errors by
// longjmp to a setjmp point; here that point is in a function with only
// trivial locals (rows_out, rows_in), so the jump skips no destructor, and
// the callbacks never let a C++ exception into libpng's C frames.
#include "io/png.hpp"

#include <png.h>

#include <cstdio>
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

} // namespace onb::io
