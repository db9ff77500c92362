#include "io/text.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>
#include <type_traits>

#include "io/run_two.hpp"

namespace onb::io {

namespace {
// A token as quoted in a message: at most 32 bytes, so a 4 KiB token does not
// make a 4 KiB error line.
std::string quoted(const char* first, const char* last)
{
    constexpr std::size_t shown = 32;
    const auto n = std::size_t(last - first);
    return "'" + std::string(first, std::min(n, shown)) + (n > shown ? "...'" : "'");
}

// One number from [first, last); throws on anything that is not a float.
template <class Where>
float parse_float(const char* first, const char* last, const Where& where)
{
    const char* p = first;
    if (p != last && *p == '+') ++p; // from_chars takes no leading '+'
    float f = 0;
    auto [end, ec] = std::from_chars(p, last, f);
    // A token that is a number only in part is "not a number", even when the
    // part overflows ("1e99x").
    if (ec == std::errc::result_out_of_range && end == last) {
        // Underflow is rounding (to a denormal or zero); overflow is an error.
        double d = 0;
        auto [dend, dec] = std::from_chars(p, last, d);
        if (dec == std::errc() && dend == last && std::abs(d) <= double(std::numeric_limits<float>::max()))
            return float(d);
        throw InputError(where() + ": number " + quoted(first, last) + " does not fit in float32");
    }
    if (ec != std::errc() || end != last) {
        // A packed word where numbers belong: most likely unpack's input.
        const bool word =
            last - first > 2 && last - first <= 18 && first[0] == '0' && (first[1] == 'x' || first[1] == 'X') &&
            std::all_of(first + 2, last, [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); });
        throw InputError(where() + ": " + quoted(first, last) + " is not a number" +
                         (word ? " (a packed word: 'onb unpack' reads those)" : ""));
    }
    return f;
}

// A packed word, 0x-prefixed hex or decimal, that fits in `bits` bits.
template <class Where>
std::uint64_t parse_word(const char* first, const char* last, const Where& where, int bits)
{
    const bool hex = last - first > 2 && first[0] == '0' && (first[1] == 'x' || first[1] == 'X');
    std::uint64_t v = 0;
    auto [end, ec] = std::from_chars(first + (hex ? 2 : 0), last, v, hex ? 16 : 10);
    if (ec == std::errc() && end == last && (bits >= 64 || v >> bits == 0)) return v;
    if (ec == std::errc::invalid_argument || end != last)
        throw InputError(where() + ": " + quoted(first, last) + " is not a word (0x... or decimal)");
    throw InputError(where() + ": word " + quoted(first, last) + " does not fit in " + std::to_string(bits) + " bits" +
                     (bits == 32 ? " (64-bit words: --layout 64)" : ""));
}

const char* count_name(int n)
{
    static const char* const names[] = {"zero", "one", "two", "three", "four", "five", "six", "seven"};
    return n >= 0 && n < 8 ? names[n] : "many";
}

// What one row of each kind of file is: how many tokens, of what, and the
// words for them in messages.
template <class Row>
struct RowFormat;
template <>
struct RowFormat<glm::vec3> {
    static constexpr int tokens = 3;
    static constexpr const char* unit = " numbers";
    static constexpr const char* noun = "vectors";
    using Token = float;
    static glm::vec3 make(const float* v) { return {v[0], v[1], v[2]}; }
};
template <>
struct RowFormat<TangentFrame> {
    static constexpr int tokens = 7;
    static constexpr const char* unit = " numbers";
    static constexpr const char* noun = "frames";
    using Token = float;
    static TangentFrame make(const float* v) { return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6]}; }
};
template <>
struct RowFormat<std::uint64_t> {
    static constexpr int tokens = 1;
    static constexpr const char* unit = " word";
    static constexpr const char* noun = "words";
    using Token = std::uint64_t;
    static std::uint64_t make(const std::uint64_t* v) { return v[0]; }
};

// One line of [p, end) into `out`; false for a line with no row (blank or
// comment). `bits` is a word's width (words only). `where` makes the
// "FILE:LINE" string only when there is an error to report: the reader calls
// this for every line of files of any size.
template <class Row, class Where>
bool parse_row(const char* p, const char* end, const Where& where, int bits, Row& out, bool may_have_comment = true)
{
    using F = RowFormat<Row>;
    if (may_have_comment)
        if (const auto* hash = static_cast<const char*>(std::memchr(p, '#', std::size_t(end - p)))) end = hash;
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    typename F::Token v[F::tokens];
    int count = 0;
    while (true) {
        while (p != end && is_space(*p)) ++p;
        if (p == end) break;
        const char* start = p;
        while (p != end && !is_space(*p)) ++p;
        if (count == F::tokens) throw InputError(where() + ": more than " + count_name(F::tokens) + F::unit);
        if constexpr (std::is_same_v<typename F::Token, float>)
            v[count++] = parse_float(start, p, where);
        else
            v[count++] = parse_word(start, p, where, bits);
    }
    if (count == 0) return false;
    if (count != F::tokens)
        throw InputError(where() + ": expected " + count_name(F::tokens) + F::unit + ", found " +
                         std::to_string(count));
    out = F::make(v);
    return true;
}
} // namespace

bool parse_vector_line(const std::string& line, const std::string& where, glm::vec3& out)
{
    return parse_row(
        line.data(), line.data() + line.size(), [&] { return where; }, 0, out);
}

namespace {
// Read ahead in large blocks: one fread per 4 MiB, lines parsed in place.
// The block starts at 16 KiB and grows 4x while reads fill it, so a small
// file (and every fuzz input) does not pay for zeroing 4 MiB.
constexpr std::size_t read_chunk_bytes = std::size_t(4) << 20;
constexpr std::size_t first_chunk_bytes = std::size_t(16) << 10;
static_assert(first_chunk_bytes > 2 * VectorReader::max_line_bytes);
// Below this many bytes a second thread costs more than it saves.
constexpr std::size_t parallel_bytes = std::size_t(256) << 10;

std::size_t count_lines(const char* p, const char* end)
{
    std::size_t n = 0;
    while ((p = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p))))) {
        ++n;
        ++p;
    }
    return n;
}
} // namespace

VectorReader::VectorReader(const std::string& path) : path_(path)
{
    std::error_code ec;
    if (path.empty()) throw InputError("'': empty file name, cannot open for reading");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a vector file");
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw InputError(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    owned_ = true;
    chunk_.resize(first_chunk_bytes);
}

VectorReader::VectorReader(std::FILE* file, std::string name) : path_(std::move(name)), file_(file)
{
    chunk_.resize(first_chunk_bytes);
}

VectorReader::~VectorReader()
{
    if (owned_) std::fclose(file_);
}

std::string VectorReader::where() const
{
    return path_ + ":" + std::to_string(line_);
}

// Each kind of row has its own pending rows.
template <>
VectorReader::Pending<glm::vec3>& VectorReader::pending()
{
    return vectors_pending_;
}
template <>
VectorReader::Pending<TangentFrame>& VectorReader::pending()
{
    return frames_pending_;
}
template <>
VectorReader::Pending<std::uint64_t>& VectorReader::pending()
{
    return words_pending_;
}

// Moves the unread tail to the front and reads more after it; false when
// nothing was left to read.
bool VectorReader::refill()
{
    if (eof_) return false;
    std::memmove(chunk_.data(), chunk_.data() + pos_, end_ - pos_);
    end_ -= pos_;
    pos_ = 0;
    if (last_read_filled_ && chunk_.size() < read_chunk_bytes)
        chunk_.resize(std::min(read_chunk_bytes, 4 * chunk_.size()));
    const std::size_t asked = chunk_.size() - end_;
    const std::size_t got = std::fread(chunk_.data() + end_, 1, asked, file_);
    last_read_filled_ = got == asked;
    if (got == 0) {
        if (std::ferror(file_))
            throw InputError(path_ + ": read error after line " + std::to_string(line_) + " (" + std::strerror(errno) +
                             ")");
        eof_ = true;
        return false;
    }
    // A UTF-8 byte order mark (Windows editors write one) would make the
    // first number "\xef\xbb\xbf0", with the culprit invisible: skip it. The
    // first fread fills the buffer unless the file ends first.
    end_ += got;
    if (!started_ && end_ >= 3 && std::memcmp(chunk_.data(), "\xef\xbb\xbf", 3) == 0) pos_ = 3;
    started_ = true;
    return true;
}

// Parses the whole lines of [first, last) (each ends in '\n', but a last one
// at the end of the file may not) into `out`; `first_line` is the number of
// the line before them. Checks each line as read_line used to.
template <class Row>
void VectorReader::parse_lines(const char* first, const char* last, std::size_t first_line, int bits,
                               std::vector<Row>& out) const
{
    std::size_t line = first_line;
    auto where = [&] { return path_ + ":" + std::to_string(line); };
    // One scan of the block for '#' and NUL instead of two per line (files
    // of vectors rarely have either).
    const std::size_t bytes = std::size_t(last - first);
    const bool comments = std::memchr(first, '#', bytes) != nullptr, nul = std::memchr(first, '\0', bytes) != nullptr;
    while (first != last) {
        const auto* nl = static_cast<const char*>(std::memchr(first, '\n', std::size_t(last - first)));
        const char* end = nl ? nl : last;
        ++line;
        if (std::size_t(end - first) > max_line_bytes)
            throw InputError(where() + ": line longer than " + std::to_string(max_line_bytes) + " bytes");
        if (nul && std::memchr(first, '\0', std::size_t(end - first)))
            throw InputError(where() + ": binary data, not text");
        Row v;
        if (parse_row(first, end, where, bits, v, comments)) out.push_back(v);
        first = nl ? nl + 1 : last;
    }
}

// The complete lines in the buffer: up to the last '\n', or everything at
// the end of the file. Reads more while there is none; false at the end.
bool VectorReader::buffered_lines(const char*& first, const char*& last)
{
    while (true) {
        const char* begin = chunk_.data() + pos_;
        const char* end = chunk_.data() + end_;
        const char* nl = end;
        while (nl != begin && nl[-1] != '\n') --nl; // the last line end (memrchr is not standard)
        if (nl != begin || (eof_ && begin != end)) {
            first = begin;
            last = nl != begin ? nl : end;
            return true;
        }
        if (end_ - pos_ > max_line_bytes)
            throw InputError(path_ + ":" + std::to_string(line_ + 1) + ": line longer than " +
                             std::to_string(max_line_bytes) + " bytes");
        if (!refill() && pos_ == end_) return false;
    }
}

// Up to `max_lines` lines from the buffer into the pending rows, on both cores when
// there are many: the second half on a second thread, its line numbers
// counted first so that its messages name the right line.
template <class Row>
void VectorReader::parse_some(std::size_t max_lines, int bits)
{
    Pending<Row>& p = pending<Row>();
    const char *first, *last;
    if (!buffered_lines(first, last)) return;
    // Take at most max_lines lines (each at least one byte).
    if (std::size_t(last - first) > max_lines) {
        const char* cut = first;
        for (std::size_t n = 0; n < max_lines && cut != last; ++n) {
            const auto* nl = static_cast<const char*>(std::memchr(cut, '\n', std::size_t(last - cut)));
            cut = nl ? nl + 1 : last;
        }
        last = cut;
    }
    const std::size_t lines = count_lines(first, last) + (last[-1] == '\n' ? 0 : 1);
    if (std::size_t(last - first) < parallel_bytes) {
        parse_lines(first, last, line_, bits, p.rows);
    } else {
        const char* mid = first + (last - first) / 2;
        while (mid != last && mid[-1] != '\n') ++mid;
        const std::size_t mid_line = line_ + count_lines(first, mid);
        std::vector<Row>& second = p.second; // kept between calls: fresh pages cost more than the parsing
        second.clear();
        // The earlier line's error wins.
        run_two([&] { parse_lines(first, mid, line_, bits, p.rows); },
                [&] { parse_lines(mid, last, mid_line, bits, second); });
        p.rows.insert(p.rows.end(), second.begin(), second.end());
    }
    line_ += lines;
    pos_ = std::size_t(last - chunk_.data());
}

template <class Row>
bool VectorReader::next_rows(std::vector<Row>& out, std::size_t max_count, int bits)
{
    Pending<Row>& p = pending<Row>();
    out.clear();
    while (p.rows.size() - p.taken < max_count) {
        // Compact what was handed out, then parse about as many lines as asked.
        p.rows.erase(p.rows.begin(), p.rows.begin() + std::ptrdiff_t(p.taken));
        p.taken = 0;
        const std::size_t before_lines = line_, before_pos = pos_;
        parse_some<Row>(std::max<std::size_t>(max_count - p.rows.size(), 1), bits);
        if (line_ == before_lines && pos_ == before_pos) break; // end of the file
    }
    const std::size_t n = std::min(max_count, p.rows.size() - p.taken);
    out.assign(p.rows.begin() + std::ptrdiff_t(p.taken), p.rows.begin() + std::ptrdiff_t(p.taken + n));
    p.taken += n;
    vectors_ += out.size();
    if (out.empty() && vectors_ == 0 && max_count > 0) {
        const std::string noun = RowFormat<Row>::noun;
        if (line_ == 0) throw InputError(path_ + ": empty file, no " + noun);
        throw InputError(where() + ": no " + noun + ", only comments and blank lines");
    }
    return !out.empty();
}

bool VectorReader::next(Normals& out, std::size_t max_count)
{
    return next_rows(out, max_count, 0);
}

bool VectorReader::next_frames(std::vector<TangentFrame>& out, std::size_t max_count)
{
    return next_rows(out, max_count, 0);
}

bool VectorReader::next_words(std::vector<std::uint64_t>& out, std::size_t max_count, int bits)
{
    return next_rows(out, max_count, bits);
}

Normals read_vectors(const std::string& path)
{
    VectorReader reader(path);
    Normals all, chunk;
    while (reader.next(chunk, 1 << 16)) all.insert(all.end(), chunk.begin(), chunk.end());
    return all;
}

} // namespace onb::io
