// png.hpp — 8-bit RGB PNG through libpng (Debian's libpng-dev), in memory:
// callers write the bytes with io/output.hpp's AtomicOutput, so a failure
// leaves no partial file.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace onb::io {

struct RgbImage {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgb; // rows top first, 3 bytes per pixel
};

struct PngError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The PNG file of `image` (8-bit RGB, default compression). Throws PngError
// when libpng fails or the image is empty or inconsistent.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

} // namespace onb::io
