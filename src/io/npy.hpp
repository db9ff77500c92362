// npy.hpp — NumPy .npy files: a streaming reader and writer of C-order,
// little-endian float32 or uint32 arrays of shape (N, d1, d2, ...) whose
// trailing dimensions are fixed by the caller (vectors (N, 3), frames
// (N, 2, 3), packed frames (N, 1)), and a one-shot writer for small arrays.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "io/input_error.hpp"

namespace onb::io {

static_assert(std::endian::native == std::endian::little, ".npy data is read and written as stored");

enum class NpyType { float32, uint32 };

// "<f4" or "<u4".
const char* npy_descr(NpyType type);

struct NpyHeader {
    std::string descr; // as written, e.g. "<f4"
    bool fortran_order = false;
    std::vector<std::size_t> shape; // empty for a scalar
    std::size_t data_offset = 0;    // bytes before the data
    std::string comment;            // after '#' past the dictionary, trimmed; onb's record
};

// Parses the header at the start of `bytes` (format versions 1.0, 2.0 and
// 3.0). Throws InputError("NAME: ...", one line) for a bad magic, version,
// length or dictionary: the dictionary must hold exactly 'descr' (a string),
// 'fortran_order' (True or False) and 'shape' (a tuple of whole numbers),
// and may be followed by a '# ...' comment of printable ASCII.
// `bytes` may extend past the header; fewer bytes than the header needs is
// an error ("truncated header").
NpyHeader parse_npy_header(const char* bytes, std::size_t size, const std::string& name);

// The header of an array of this type and shape, padded so the data starts
// at a multiple of 64 bytes; with `reserve` it is as long as the header for
// any row count up to 2^64, so that finish() can rewrite it in place. A
// `comment` goes after the dictionary as '# comment' (numpy skips it).
std::string npy_header(NpyType type, const std::vector<std::size_t>& shape, bool reserve = false,
                       const std::string& comment = "");

// Reads rows of a .npy file of `type` and shape (N, row_shape...) with N >= 1
// in bounded memory. The constructor checks everything it can before any
// data is read: header, dtype, C order, shape and the file's size (a
// truncated file or bytes after the data are errors). Throws InputError
// naming the file.
class NpyReader {
public:
    NpyReader(const std::string& path, NpyType type, std::vector<std::size_t> row_shape);
    NpyReader(const NpyReader&) = delete;
    NpyReader& operator=(const NpyReader&) = delete;
    ~NpyReader();

    std::size_t rows() const { return rows_; }
    const std::string& comment() const { return comment_; } // the header's, if any
    std::size_t row_values() const { return row_values_; }  // 4-byte values per row
    // Reads up to `max_rows` rows into `out` (4-byte values, resized);
    // false once all rows were read.
    bool next(std::vector<std::uint32_t>& out, std::size_t max_rows);
    // The same, as floats (for NpyType::float32).
    bool next(std::vector<float>& out, std::size_t max_rows);
    // Up to `max_rows` rows straight into `out` (room for them); the rows read.
    std::size_t read_rows(void* out, std::size_t max_rows);

private:
    std::string path_;
    std::FILE* file_ = nullptr;
    std::string comment_;
    std::size_t rows_ = 0, row_values_ = 1, done_ = 0;
};

// Writes a .npy array of `type` and shape (N, row_shape...) to a stream as
// rows arrive. With the row count known up front the header is final at
// once; otherwise (N unknown, `rows` = npos) finish() seeks back and writes
// it, so the stream must be seekable (a file).
class NpyWriter {
public:
    static constexpr std::size_t unknown = std::size_t(-1);
    NpyWriter(std::ostream& out, NpyType type, std::vector<std::size_t> row_shape, std::size_t rows = unknown,
              std::string comment = "");
    void write(const void* values, std::size_t rows);
    // Fills in the row count; throws OutputError when a known count was not met.
    void finish();

private:
    std::ostream& out_;
    NpyType type_;
    std::vector<std::size_t> row_shape_;
    std::string comment_;
    std::size_t declared_, written_ = 0, row_bytes_ = 4;
    std::streampos start_;
};

// A .npy file of little-endian float32 with this shape, as one string (for
// the small arrays the studies write and the charts read).
inline std::string npy_float32(const std::vector<std::size_t>& shape, const std::vector<float>& values)
{
    std::string out = npy_header(NpyType::float32, shape);
    out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    return out;
}

} // namespace onb::io
