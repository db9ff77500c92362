#include "io/words.hpp"

#include <bit>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/input_error.hpp"

namespace onb::io {

static_assert(std::endian::native == std::endian::little, ".bin words are written as the host stores them");

WordFormat word_format_of(const std::string& path)
{
    return path.ends_with(".npy") ? WordFormat::npy : path.ends_with(".bin") ? WordFormat::bin : WordFormat::text;
}

std::string record_text(const TangentRecord& r)
{
    return std::string(tangent_format) + " layout=" + std::to_string(r.layout) + " reference=" + r.reference;
}

std::string record_line(const TangentRecord& r)
{
    return "# " + record_text(r);
}

std::optional<TangentRecord> parse_record(const std::string& text, const std::string& where)
{
    if (text.rfind("onb-tangent-", 0) != 0) return std::nullopt;
    std::istringstream words(text);
    std::string format, token;
    words >> format;
    if (format != tangent_format)
        throw InputError(where + ": '" + format + "' is not a format this onb reads (" + tangent_format + ")");
    TangentRecord r;
    while (words >> token) {
        if (token == "layout=32" || token == "layout=64")
            r.layout = token == "layout=64" ? 64 : 32;
        else if (token.rfind("reference=", 0) == 0)
            r.reference = token.substr(10);
        else
            throw InputError(where + ": '" + token + "' in the record is neither layout=32|64 nor reference=M");
    }
    if (r.reference.empty()) throw InputError(where + ": the record names no reference");
    return r;
}

std::optional<TangentRecord> read_record(const std::string& path)
{
    const WordFormat format = word_format_of(path);
    if (format == WordFormat::bin) return std::nullopt;
    if (format == WordFormat::npy) {
        std::ifstream in(path, std::ios::binary);
        std::vector<char> head(4096);
        in.read(head.data(), std::streamsize(head.size()));
        head.resize(std::size_t(in.gcount()));
        if (head.empty()) return std::nullopt; // the reader names the problem
        return parse_record(parse_npy_header(head.data(), head.size(), path).comment, path + ": the .npy header");
    }
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) return std::nullopt;
    if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("# ", 0) != 0) return std::nullopt;
    return parse_record(line.substr(2), path + ":1");
}

WordWriter::WordWriter(std::ostream& out, WordFormat format, const TangentRecord& record)
    : out_(out), format_(format), bits_(record.layout)
{
    if (format_ == WordFormat::text) out_ << record_line(record) << '\n';
    if (format_ == WordFormat::npy)
        npy_ = std::make_unique<NpyWriter>(out_, NpyType::uint32,
                                           bits_ == 64 ? std::vector<std::size_t>{2} : std::vector<std::size_t>{},
                                           NpyWriter::unknown, record_text(record));
}

void WordWriter::write(const std::vector<std::uint64_t>& words)
{
    if (format_ == WordFormat::text) {
        char line[24];
        for (const std::uint64_t w : words) {
            if (bits_ == 64)
                std::snprintf(line, sizeof line, "0x%016" PRIx64 "\n", w);
            else
                std::snprintf(line, sizeof line, "0x%08" PRIx32 "\n", std::uint32_t(w));
            out_ << line;
        }
        return;
    }
    std::vector<std::uint32_t> halves; // the 32-bit words, low word first for 64
    for (const std::uint64_t w : words) {
        halves.push_back(std::uint32_t(w));
        if (bits_ == 64) halves.push_back(std::uint32_t(w >> 32));
    }
    if (npy_)
        npy_->write(halves.data(), words.size());
    else
        out_.write(reinterpret_cast<const char*>(halves.data()), std::streamsize(halves.size() * 4));
}

void WordWriter::finish()
{
    if (npy_) npy_->finish();
}

WordReader::WordReader(const std::string& path, WordFormat format, int bits) : path_(path), format_(format), bits_(bits)
{
    if (format_ == WordFormat::text) text_ = std::make_unique<VectorReader>(path);
    if (format_ == WordFormat::npy)
        npy_ = std::make_unique<NpyReader>(path, NpyType::uint32,
                                           bits == 64 ? std::vector<std::size_t>{2} : std::vector<std::size_t>{});
    if (format_ != WordFormat::bin) return;
    bin_ = std::fopen(path.c_str(), "rb");
    if (!bin_) throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
    std::fseek(bin_, 0, SEEK_END);
    const long size = std::ftell(bin_);
    std::fseek(bin_, 0, SEEK_SET);
    if (size <= 0 || size % (bits / 8) != 0)
        throw InputError(path + ": " + std::to_string(size) + " bytes, not a whole number of " +
                         std::to_string(bits / 8) + "-byte words (--layout " + std::to_string(bits) + ")");
}

WordReader::~WordReader()
{
    if (bin_) std::fclose(bin_);
}

bool WordReader::next(std::vector<std::uint64_t>& out, std::size_t max_count)
{
    if (text_) return text_->next_words(out, max_count, bits_);
    std::vector<std::uint32_t> halves(max_count * (bits_ / 32));
    std::size_t got = 0;
    if (npy_) {
        npy_->next(halves, max_count);
        got = halves.size() / (bits_ / 32);
    } else {
        got = std::fread(halves.data(), std::size_t(bits_ / 8), max_count, bin_);
    }
    out.resize(got);
    for (std::size_t i = 0; i < got; ++i)
        out[i] = bits_ == 64 ? halves[2 * i] | std::uint64_t(halves[2 * i + 1]) << 32 : halves[i];
    return got > 0;
}

PackFrameReader::PackFrameReader(const std::string& path, WordFormat format)
{
    if (format == WordFormat::npy)
        npy_ = std::make_unique<NpyReader>(path, NpyType::float32, std::vector<std::size_t>{7});
    else if (format == WordFormat::text)
        text_ = std::make_unique<VectorReader>(path);
    else
        throw InputError(path + ": frames come as text or a float32 (N, 7) .npy, not raw .bin");
}

bool PackFrameReader::next(std::vector<TangentFrame>& out, std::size_t max_count)
{
    if (text_) return text_->next_frames(out, max_count);
    std::vector<float> v;
    npy_->next(v, max_count);
    out.resize(v.size() / 7);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const float* r = &v[7 * i];
        out[i] = {{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, r[6]};
    }
    return !out.empty();
}

} // namespace onb::io
