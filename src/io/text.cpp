#include "io/text.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

namespace onb {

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
    if (ec != std::errc() || end != last) throw InputError(where() + ": " + quoted(first, last) + " is not a number");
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
    throw InputError(where() + ": word " + quoted(first, last) + " does not fit in " + std::to_string(bits) + " bits");
}

const char* count_name(int n)
{
    static const char* const names[] = {"zero", "one", "two", "three", "four", "five", "six", "seven"};
    return n >= 0 && n < 8 ? names[n] : "many";
}

// The tokens of one line into `out`, `want` of them, each through `parse`
// (start, end) -> T. `where` makes the "FILE:LINE" string only when there is
// an error to report: the reader calls this for every line of files of any
// size.
template <class T, class Where, class Parse>
bool parse_line(const std::string& line, const Where& where, T* out, int want, const Parse& parse)
{
    const char* p = line.data();
    const char* end = p + line.size();
    if (const auto hash = line.find('#'); hash != std::string::npos) end = p + hash;
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    const std::string unit = want == 1 ? " word" : " numbers";
    int count = 0;
    while (true) {
        while (p != end && is_space(*p)) ++p;
        if (p == end) break;
        const char* start = p;
        while (p != end && !is_space(*p)) ++p;
        if (count == want) throw InputError(where() + ": more than " + count_name(want) + unit);
        out[count++] = parse(start, p);
    }
    if (count == 0) return false;
    if (count != want)
        throw InputError(where() + ": expected " + count_name(want) + unit + ", found " + std::to_string(count));
    return true;
}

template <class Where>
bool parse_line(const std::string& line, const Where& where, glm::vec3& out)
{
    return parse_line(line, where, &out.x, 3, [&](const char* a, const char* b) { return parse_float(a, b, where); });
}
} // namespace

bool parse_vector_line(const std::string& line, const std::string& where, glm::vec3& out)
{
    return parse_line(line, [&] { return where; }, out);
}

namespace {
constexpr std::size_t read_chunk_bytes = std::size_t(1) << 16;
} // namespace

VectorReader::VectorReader(const std::string& path) : path_(path)
{
    std::error_code ec;
    if (path.empty()) throw InputError("'': empty file name, cannot open for reading");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a vector file");
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw InputError(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    owned_ = true;
    chunk_.resize(read_chunk_bytes);
}

VectorReader::VectorReader(std::FILE* file, std::string name) : path_(std::move(name)), file_(file)
{
    chunk_.resize(read_chunk_bytes);
}

VectorReader::~VectorReader()
{
    if (owned_) std::fclose(file_);
}

std::string VectorReader::where() const
{
    return path_ + ":" + std::to_string(line_);
}

bool VectorReader::read_line()
{
    line_buf_.clear();
    bool any = false; // bytes of this line seen, so a last line without '\n' counts
    while (true) {
        if (pos_ == end_) {
            if (eof_) break;
            end_ = std::fread(chunk_.data(), 1, chunk_.size(), file_);
            pos_ = 0;
            if (end_ == 0) {
                if (std::ferror(file_))
                    throw InputError(path_ + ": read error after line " + std::to_string(line_) + " (" +
                                     std::strerror(errno) + ")");
                eof_ = true;
                break;
            }
        }
        any = true;
        const char* start = chunk_.data() + pos_;
        const auto* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - pos_));
        const std::size_t n = nl ? std::size_t(nl - start) : end_ - pos_;
        if (line_buf_.size() + n > max_line_bytes)
            throw InputError(path_ + ":" + std::to_string(line_ + 1) + ": line longer than " +
                             std::to_string(max_line_bytes) + " bytes");
        line_buf_.append(start, n);
        pos_ += n;
        if (nl) {
            ++pos_;
            break;
        }
    }
    if (!any) return false;
    ++line_;
    return true;
}

template <class T, class ParseOne>
bool VectorReader::next_rows(std::vector<T>& out, std::size_t max_count, const char* noun, const ParseOne& parse_one)
{
    out.clear();
    while (out.size() < max_count && read_line()) {
        if (line_buf_.find('\0') != std::string::npos) throw InputError(where() + ": binary data, not text");
        T v;
        if (parse_one(line_buf_, v)) out.push_back(v);
    }
    vectors_ += out.size();
    if (out.empty() && vectors_ == 0 && max_count > 0) {
        if (line_ == 0) throw InputError(path_ + ": empty file, no " + noun);
        throw InputError(where() + ": no " + noun + ", only comments and blank lines");
    }
    return !out.empty();
}

bool VectorReader::next(Normals& out, std::size_t max_count)
{
    const auto at = [this] { return where(); };
    return next_rows(out, max_count, "vectors",
                     [&](const std::string& line, glm::vec3& v) { return parse_line(line, at, v); });
}

bool VectorReader::next_frames(std::vector<TangentFrame>& out, std::size_t max_count)
{
    static_assert(sizeof(TangentFrame) == 7 * sizeof(float));
    const auto at = [this] { return where(); };
    const auto number = [&](const char* a, const char* b) { return parse_float(a, b, at); };
    return next_rows(out, max_count, "frames", [&](const std::string& line, TangentFrame& f) {
        float v[7];
        if (!parse_line(line, at, v, 7, number)) return false;
        f = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6]};
        return true;
    });
}

bool VectorReader::next_words(std::vector<std::uint64_t>& out, std::size_t max_count, int bits)
{
    const auto at = [this] { return where(); };
    const auto word = [&](const char* a, const char* b) { return parse_word(a, b, at, bits); };
    return next_rows(out, max_count, "words", [&](const std::string& line, std::uint64_t& w) {
        return parse_line(line, at, &w, 1, word);
    });
}

Normals read_vectors(const std::string& path)
{
    VectorReader reader(path);
    Normals all, chunk;
    while (reader.next(chunk, 1 << 16)) all.insert(all.end(), chunk.begin(), chunk.end());
    return all;
}

std::string format_floats(const float* values, std::size_t count)
{
    std::string s;
    char buf[32];
    for (std::size_t i = 0; i < count; ++i) {
        const int n = std::snprintf(buf, sizeof buf, i ? " %.9g" : "%.9g", double(values[i]));
        s.append(buf, std::size_t(n));
    }
    return s;
}

} // namespace onb
