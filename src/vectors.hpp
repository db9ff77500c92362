// vectors.hpp — the test-vector sets: lists of normals, deterministic from a
// seed, plus the text format of `onb frames` (read and write).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace onb {

using Normals = std::vector<glm::vec3>;

struct VectorSet {
    std::string name;
    std::string description;
    Normals normals;
};

// Directions uniform on the sphere, drawn in double and rounded to float.
Normals uniform_set(std::size_t count, std::uint32_t seed);
// The paper's two Frisvad failures (Section 2), as printed there.
Normals paper_set();
// Every float z from -1 upward over `steps` ulps (z = -1 + k 2^-24), each at
// `azimuths` angles (shifted per step); x, y from double, rounded.
Normals south_pole_sweep(std::size_t steps = 4096, std::size_t azimuths = 8);
// The paper's Figure 1 disc: an exact float grid of x, y in [-1, 1] with
// x^2 + y^2 <= 1, z = -sqrt(1 - x^2 - y^2) rounded from double. Row-major,
// `side` points a side (points outside the disc left out).
Normals disc_grid(std::size_t side = 256);
// The six unit axes with every combination of signed zeros in the other two
// components (24 vectors).
Normals axes_set();
// A band |z| <= 1e-3 around the equator (with z = +-0 and +-1e-30), at 64
// azimuths each.
Normals equator_band();

// The built-in sets of `onb check`, `uniform_count` uniform directions first.
std::vector<VectorSet> builtin_sets(std::size_t uniform_count, std::uint32_t seed);

// A malformed input: the message names the file and line.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads the text format in chunks, so memory stays bounded whatever the
// file's size: one vector per line, three numbers separated by white space,
// '#' starts a comment, blank lines are skipped, nan and inf accepted. A line
// that is not exactly three numbers, or a number outside float's range, throws
// InputError("FILE:LINE: ..."). Lines are read through a fixed buffer: a line
// longer than max_line_bytes is an error, never read into memory whole. A file
// with no vector at all (empty, or only comments and blank lines) is an error
// too, raised by the next() that reaches its end.
class VectorReader {
public:
    static constexpr std::size_t max_line_bytes = 4096;

    explicit VectorReader(const std::string& path);
    // Reads an already open stream (a pipe, fmemopen for the fuzzer); `name`
    // is the file name in messages. Does not close it.
    VectorReader(std::FILE* file, std::string name);
    VectorReader(const VectorReader&) = delete;
    VectorReader& operator=(const VectorReader&) = delete;
    ~VectorReader();

    // Appends up to `max_count` vectors to `out` (after clearing it); false at
    // the end of the file.
    bool next(Normals& out, std::size_t max_count);
    std::size_t lines_read() const { return line_; }
    std::size_t vectors_read() const { return vectors_; }

private:
    // The next line (without its '\n') into line_buf_; false at the end.
    bool read_line();
    std::string where() const;

    std::string path_;
    std::FILE* file_ = nullptr;
    bool owned_ = false;
    std::size_t line_ = 0, vectors_ = 0;
    std::string line_buf_;
    std::vector<char> chunk_; // bytes read ahead of the current line
    std::size_t pos_ = 0, end_ = 0;
    bool eof_ = false;
};

// Parses one line into `out`; false for a line with no vector (blank or
// comment). Throws InputError with `where` ("FILE:LINE") on malformed input.
bool parse_vector_line(const std::string& line, const std::string& where, glm::vec3& out);

// Reads a whole file (for small sets).
Normals read_vectors(const std::string& path);

// "%.9g" of each component, space separated: round-trips float32 exactly.
std::string format_floats(const float* values, std::size_t count);

} // namespace onb
