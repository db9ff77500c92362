// words.hpp — the files of `onb pack` and `onb unpack`: packed words as text
// (one 0x... per line, a record line first), .npy (uint32, shape (N,) for
// 32 bits, (N, 2) low and high word for 64) or .bin (raw little-endian words,
// what a vertex buffer takes as is); frames as text or float32 (N, 7) .npy.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "io/npy.hpp"
#include "io/text.hpp"
#include "onb/tangent.hpp"

namespace onb::io {

enum class WordFormat { text, npy, bin };

// By extension: .npy, .bin, anything else text.
WordFormat word_format_of(const std::string& path);

// What a file of words records, so that unpack can refuse a --layout or
// --reference that contradicts it: a text file on its first line,
//   # onb-tangent-1 layout=32 reference=continuous
// a .npy file as a comment after its header's dictionary (numpy skips it),
// a glTF file in the _TANGENT_FRAME accessor's extras. Raw .bin has none.
struct TangentRecord {
    int layout = 32;
    std::string reference;
};
std::string record_text(const TangentRecord& r); // onb-tangent-1 layout=32 reference=M
std::string record_line(const TangentRecord& r); // "# " + record_text
// The record "onb-tangent-1 layout=32 reference=continuous" found at `where`
// ("F:1", "F: the .npy header"); nullopt for text that is no record at all.
std::optional<TangentRecord> parse_record(const std::string& text, const std::string& where);
// The record of a text or .npy file of words, if it has one. Throws
// InputError naming the file for a record it cannot read.
std::optional<TangentRecord> read_record(const std::string& path);

class WordWriter {
public:
    WordWriter(std::ostream& out, WordFormat format, const TangentRecord& record);
    void write(const std::vector<std::uint64_t>& words);
    void finish(); // the .npy row count

private:
    std::ostream& out_;
    WordFormat format_;
    int bits_;
    std::unique_ptr<NpyWriter> npy_;
};

class WordReader {
public:
    WordReader(const std::string& path, WordFormat format, int bits);
    ~WordReader();
    bool next(std::vector<std::uint64_t>& out, std::size_t max_count);

private:
    std::string path_;
    WordFormat format_;
    int bits_;
    std::unique_ptr<VectorReader> text_;
    std::unique_ptr<NpyReader> npy_;
    std::FILE* bin_ = nullptr;
};

// Frames for pack: text rows of seven numbers or a float32 (N, 7) .npy.
class PackFrameReader {
public:
    PackFrameReader(const std::string& path, WordFormat format);
    bool next(std::vector<TangentFrame>& out, std::size_t max_count);

private:
    std::unique_ptr<VectorReader> text_;
    std::unique_ptr<NpyReader> npy_;
};

} // namespace onb::io
