#include "io/npy.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

#include "io/output.hpp"
#include "io/input_error.hpp"

namespace onb::io {
namespace {

constexpr char magic[] = "\x93NUMPY";
constexpr std::size_t magic_bytes = 6;

// A cursor over the header's dictionary, a Python literal such as
// {'descr': '<f4', 'fortran_order': False, 'shape': (10, 3), }
class Literal {
public:
    Literal(const char* p, const char* end, const std::string& name) : p_(p), end_(end), name_(name) {}

    [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": bad .npy header: " + what); }
    void skip_space()
    {
        while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
    }
    bool eat(char c)
    {
        skip_space();
        if (p_ == end_ || *p_ != c) return false;
        ++p_;
        return true;
    }
    void expect(char c, const char* what)
    {
        if (!eat(c)) fail(std::string("expected ") + what);
    }
    std::string string()
    {
        skip_space();
        if (p_ == end_ || (*p_ != '\'' && *p_ != '"')) fail("expected a quoted string");
        const char quote = *p_++;
        const char* start = p_;
        while (p_ != end_ && *p_ != quote) {
            // Printable ASCII only: strings are quoted in one-line messages.
            if (*p_ == '\\' || *p_ < 0x20 || *p_ > 0x7e || std::size_t(p_ - start) > 64) fail("unsupported string");
            ++p_;
        }
        if (p_ == end_) fail("unterminated string");
        return std::string(start, p_++);
    }
    bool boolean()
    {
        skip_space();
        for (const auto& [word, value] : {std::pair{"True", true}, std::pair{"False", false}}) {
            const std::size_t n = std::strlen(word);
            if (std::size_t(end_ - p_) >= n && std::memcmp(p_, word, n) == 0) {
                p_ += n;
                return value;
            }
        }
        fail("fortran_order is neither True nor False");
    }
    std::size_t whole_number()
    {
        skip_space();
        std::size_t v = 0;
        const char* start = p_;
        while (p_ != end_ && *p_ >= '0' && *p_ <= '9') {
            const auto digit = std::size_t(*p_ - '0');
            if (v > (std::numeric_limits<std::size_t>::max() - digit) / 10) fail("dimension too large");
            v = v * 10 + digit;
            ++p_;
        }
        if (p_ == start) fail("a dimension is not a whole number");
        if (p_ != end_ && *p_ == 'L') ++p_; // Python 2's long suffix
        return v;
    }
    std::vector<std::size_t> tuple()
    {
        expect('(', "a tuple for 'shape'");
        std::vector<std::size_t> shape;
        while (!eat(')')) {
            if (shape.size() == 32) fail("more than 32 dimensions");
            shape.push_back(whole_number());
            if (!eat(',')) {
                expect(')', "',' or ')' in 'shape'");
                break;
            }
        }
        return shape;
    }
    // After the dictionary: spaces, and a Python comment if any (onb's
    // record of a packed-word file, which numpy's literal_eval skips).
    bool at_end(std::string& comment)
    {
        skip_space();
        if (p_ != end_ && *p_ == '#') {
            const char* start = ++p_;
            while (p_ != end_ && *p_ != '\n') {
                if (*p_ < 0x20 || *p_ > 0x7e || std::size_t(p_ - start) > 200) fail("unsupported comment");
                ++p_;
            }
            comment.assign(start, p_);
            while (!comment.empty() && comment.front() == ' ') comment.erase(0, 1);
            while (!comment.empty() && comment.back() == ' ') comment.pop_back();
            skip_space();
        }
        return p_ == end_;
    }

private:
    const char* p_;
    const char* end_;
    const std::string& name_;
};

void parse_dictionary(Literal& in, NpyHeader& h)
{
    bool descr = false, order = false, shape = false;
    in.expect('{', "'{'");
    while (!in.eat('}')) {
        const std::string key = in.string();
        in.expect(':', "':'");
        bool* seen = key == "descr" ? &descr : key == "fortran_order" ? &order : key == "shape" ? &shape : nullptr;
        if (!seen) in.fail("unknown key '" + key + "'");
        if (*seen) in.fail("key '" + key + "' given twice");
        *seen = true;
        if (seen == &descr) h.descr = in.string();
        if (seen == &order) h.fortran_order = in.boolean();
        if (seen == &shape) h.shape = in.tuple();
        if (!in.eat(',')) {
            in.expect('}', "',' or '}'");
            break;
        }
    }
    if (!in.at_end(h.comment)) in.fail("bytes after the dictionary");
    if (!descr || !order || !shape) in.fail("needs 'descr', 'fortran_order' and 'shape'");
}

std::string shape_text(const std::vector<std::size_t>& shape)
{
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

std::string expected_shape(const std::vector<std::size_t>& row_shape)
{
    std::string s = "(N";
    for (std::size_t d : row_shape) s += ", " + std::to_string(d);
    return s + ")";
}

} // namespace

const char* npy_descr(NpyType type)
{
    return type == NpyType::float32 ? "<f4" : "<u4";
}

NpyHeader parse_npy_header(const char* bytes, std::size_t size, const std::string& name)
{
    if (size < magic_bytes || std::memcmp(bytes, magic, magic_bytes) != 0)
        throw InputError(name + ": not a .npy file (no \\x93NUMPY magic)");
    if (size < 10) throw InputError(name + ": truncated .npy header");
    const auto major = std::uint8_t(bytes[6]), minor = std::uint8_t(bytes[7]);
    if (major < 1 || major > 3 || minor != 0)
        throw InputError(name + ": unsupported .npy format version " + std::to_string(major) + "." +
                         std::to_string(minor));
    const auto byte = [&](std::size_t i) { return std::size_t(std::uint8_t(bytes[i])); };
    std::size_t length = 0, start = 10;
    if (major == 1) {
        length = byte(8) | byte(9) << 8;
    } else {
        if (size < 12) throw InputError(name + ": truncated .npy header");
        length = byte(8) | byte(9) << 8 | byte(10) << 16 | byte(11) << 24;
        start = 12;
    }
    if (length > (std::size_t(1) << 20)) throw InputError(name + ": .npy header longer than 1 MiB");
    if (size < start + length) throw InputError(name + ": truncated .npy header");
    NpyHeader h;
    h.data_offset = start + length;
    Literal in(bytes + start, bytes + start + length, name);
    parse_dictionary(in, h);
    return h;
}

std::string npy_header(NpyType type, const std::vector<std::size_t>& shape, bool reserve, const std::string& comment)
{
    const auto dictionary = [&](const std::vector<std::size_t>& s) {
        return std::string("{'descr': '") + npy_descr(type) + "', 'fortran_order': False, 'shape': " + shape_text(s) +
               ", }" + (comment.empty() ? "" : " # " + comment);
    };
    // Magic (6) + version (2) + length (2) + dictionary + '\n', padded to 64.
    const auto padded = [](std::size_t dict_size) { return (10 + dict_size + 1 + 63) / 64 * 64; };
    std::string dict = dictionary(shape);
    std::size_t total = padded(dict.size());
    if (reserve && !shape.empty()) { // room for any row count
        std::vector<std::size_t> largest = shape;
        largest[0] = std::numeric_limits<std::size_t>::max();
        total = std::max(total, padded(dictionary(largest).size()));
    }
    dict.append(total - 10 - dict.size() - 1, ' ');
    dict += '\n';
    std::string out(magic, magic_bytes);
    out += '\x01';
    out += '\x00';
    out += char(dict.size() & 0xff);
    out += char(dict.size() >> 8);
    return out + dict;
}

NpyReader::NpyReader(const std::string& path, NpyType type, std::vector<std::size_t> row_shape) : path_(path)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a .npy file");
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw InputError(path + ": cannot open for reading (" + std::strerror(errno) + ")");
    try {
        std::vector<char> head(4096);
        head.resize(std::fread(head.data(), 1, head.size(), file_));
        NpyHeader h = parse_npy_header(head.data(), head.size(), path);
        if (h.descr != npy_descr(type))
            throw InputError(path + ": dtype '" + h.descr + "', expected '" + npy_descr(type) + "' (" +
                             (type == NpyType::float32 ? "float32" : "uint32") + ", little-endian)");
        if (h.fortran_order) throw InputError(path + ": fortran_order True, expected C order");
        if (h.shape.size() != row_shape.size() + 1 ||
            !std::equal(row_shape.begin(), row_shape.end(), h.shape.begin() + 1))
            throw InputError(path + ": shape " + shape_text(h.shape) + ", expected " + expected_shape(row_shape));
        rows_ = h.shape[0];
        comment_ = h.comment;
        if (rows_ == 0) throw InputError(path + ": shape " + shape_text(h.shape) + ", no vectors");
        for (std::size_t d : row_shape) row_values_ *= d;
        const auto file_bytes = std::filesystem::file_size(path, ec);
        if (ec) throw InputError(path + ": cannot tell its size (" + ec.message() + ")");
        const std::size_t data = file_bytes - std::min<std::size_t>(file_bytes, h.data_offset);
        if (rows_ > data / 4 / row_values_ + 1 || rows_ * row_values_ * 4 > data)
            throw InputError(path + ": truncated: the header says " + std::to_string(rows_) + " rows (" +
                             std::to_string(rows_ * row_values_ * 4) + " bytes), the file has " + std::to_string(data) +
                             " bytes of data");
        if (rows_ * row_values_ * 4 < data)
            throw InputError(path + ": " + std::to_string(data - rows_ * row_values_ * 4) +
                             " bytes after the data the header describes");
        if (std::fseek(file_, long(h.data_offset), SEEK_SET) != 0)
            throw InputError(path + ": cannot seek to the data (" + std::strerror(errno) + ")");
    } catch (...) {
        std::fclose(file_);
        throw;
    }
}

NpyReader::~NpyReader()
{
    std::fclose(file_);
}

std::size_t NpyReader::read_rows(void* out, std::size_t max_rows)
{
    const std::size_t n = std::min(max_rows, rows_ - done_);
    if (n == 0) return 0;
    if (std::fread(out, 4 * row_values_, n, file_) != n)
        throw InputError(path_ + ": read error or truncated at row " + std::to_string(done_) + " (" +
                         std::strerror(errno) + ")");
    done_ += n;
    return n;
}

bool NpyReader::next(std::vector<std::uint32_t>& out, std::size_t max_rows)
{
    out.resize(std::min(max_rows, rows_ - done_) * row_values_);
    return read_rows(out.data(), max_rows) != 0;
}

bool NpyReader::next(std::vector<float>& out, std::size_t max_rows)
{
    out.resize(std::min(max_rows, rows_ - done_) * row_values_);
    return read_rows(out.data(), max_rows) != 0;
}

NpyWriter::NpyWriter(std::ostream& out, NpyType type, std::vector<std::size_t> row_shape, std::size_t rows,
                     std::string comment)
    : out_(out), type_(type), row_shape_(std::move(row_shape)), comment_(std::move(comment)), declared_(rows)
{
    for (std::size_t d : row_shape_) row_bytes_ *= d;
    start_ = out_.tellp();
    std::vector<std::size_t> shape{rows == unknown ? 0 : rows};
    shape.insert(shape.end(), row_shape_.begin(), row_shape_.end());
    out_ << npy_header(type_, shape, true, comment_);
}

void NpyWriter::write(const void* values, std::size_t rows)
{
    out_.write(static_cast<const char*>(values), std::streamsize(rows * row_bytes_));
    written_ += rows;
}

void NpyWriter::finish()
{
    if (declared_ != unknown) {
        if (written_ != declared_)
            throw OutputError("npy: wrote " + std::to_string(written_) + " rows of " + std::to_string(declared_));
        return;
    }
    std::vector<std::size_t> shape{written_};
    shape.insert(shape.end(), row_shape_.begin(), row_shape_.end());
    const std::streampos end = out_.tellp();
    out_.seekp(start_);
    out_ << npy_header(type_, shape, true, comment_); // the same length: reserved
    out_.seekp(end);
    if (!out_) throw OutputError("npy: cannot seek back to write the header");
}

} // namespace onb::io
