// text.hpp — the text format of vector files (`onb frames` input and
// output): a bounded, streaming reader; the round-trip float format is
// io/float_format.hpp (included).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "io/float_format.hpp" // the output side of the format
#include "io/input_error.hpp"
#include "onb/tangent.hpp"
#include "vectors/sets.hpp"

namespace onb::io {

// Reads the text format in chunks, so memory stays bounded whatever the
// file's size: one vector per line, three numbers separated by white space
// (CRLF line ends and a leading UTF-8 byte order mark are accepted),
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
    // The same for `onb pack`'s input, seven numbers a line (nx ny nz tx ty
    // tz w), and for `onb unpack`'s, one word a line (0x-prefixed hex or
    // decimal) that fits in `bits` bits. One reader reads one kind of row.
    bool next_frames(std::vector<TangentFrame>& out, std::size_t max_count);
    bool next_words(std::vector<std::uint64_t>& out, std::size_t max_count, int bits);
    std::size_t lines_read() const { return line_; }
    std::size_t vectors_read() const { return vectors_; } // rows of any kind

private:
    // Rows parsed ahead; [taken, size) not handed out yet; `second` holds the
    // second thread's rows.
    template <class Row>
    struct Pending {
        std::vector<Row> rows, second;
        std::size_t taken = 0;
    };
    template <class Row>
    Pending<Row>& pending();
    template <class Row>
    bool next_rows(std::vector<Row>& out, std::size_t max_count, int bits);
    bool refill();
    bool buffered_lines(const char*& first, const char*& last);
    template <class Row>
    void parse_lines(const char* first, const char* last, std::size_t first_line, int bits,
                     std::vector<Row>& out) const;
    template <class Row>
    void parse_some(std::size_t max_lines, int bits);
    std::string where() const;

    std::string path_;
    std::FILE* file_ = nullptr;
    bool owned_ = false;
    std::size_t line_ = 0, vectors_ = 0;
    std::vector<char> chunk_; // bytes read ahead of the current line
    Pending<glm::vec3> vectors_pending_;
    Pending<TangentFrame> frames_pending_;
    Pending<std::uint64_t> words_pending_;
    std::size_t pos_ = 0, end_ = 0;
    bool eof_ = false;
    bool started_ = false;          // the first block read (and a byte order mark skipped)
    bool last_read_filled_ = false; // the last fread filled the block: grow it
};

// Parses one line into `out`; false for a line with no vector (blank or
// comment). Throws InputError with `where` ("FILE:LINE") on malformed input.
bool parse_vector_line(const std::string& line, const std::string& where, glm::vec3& out);

// Reads a whole file (for small sets).
Normals read_vectors(const std::string& path);

} // namespace onb::io
