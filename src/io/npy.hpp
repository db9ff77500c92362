// npy.hpp — NumPy .npy files (format version 1.0), for arrays the studies
// write and the charts read.
#pragma once

#include <bit>
#include <cstddef>
#include <string>
#include <vector>

namespace onb {

// A .npy file of little-endian float32 with this shape, as one string.
inline std::string npy_float32(const std::vector<std::size_t>& shape, const std::vector<float>& values)
{
    std::string dims;
    for (std::size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
    if (shape.size() == 1) dims += ","; // Python's one-element tuple
    std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + dims + "), }";
    // Magic (6) + version (2) + length (2) + header + '\n', padded to 64.
    const std::size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
    header.append(total - 10 - header.size() - 1, ' ');
    header += '\n';
    std::string out("\x93NUMPY\x01\x00", 8);
    out += char(header.size() & 0xff);
    out += char(header.size() >> 8);
    out += header;
    static_assert(std::endian::native == std::endian::little);
    out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    return out;
}

} // namespace onb
