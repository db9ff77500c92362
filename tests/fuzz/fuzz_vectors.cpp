// libFuzzer target: the vector-file reader and line parser (src/io/text.cpp)
// on arbitrary bytes. Beyond "no crash, no leak, no UB" it checks what a user
// relies on: an error is an InputError of one line naming the file, chunks
// never exceed the requested size, and every vector read prints and parses
// back to the same floats. The same bytes go through the frame and word
// readers of `onb pack` and `onb unpack`.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "vectors/sets.hpp"
#include "io/text.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail)
{
    std::fprintf(stderr, "fuzz_vectors: %s: %s\n", what, detail.c_str());
    std::abort();
}

void check_error(const onb::io::InputError& e, const char* name)
{
    const std::string what = e.what();
    if (what.rfind(name, 0) != 0) fail("error does not name the file", what);
    if (what.find('\n') != std::string::npos) fail("error is more than one line", what);
    if (what.size() > 256) fail("error line is too long", what);
}

// format_floats then parse_vector_line gives the same floats, bit for bit
// (NaN as NaN, -0 as -0).
void check_round_trip(const glm::vec3& v)
{
    glm::vec3 back;
    const std::string line = onb::io::format_floats(&v.x, 3);
    if (!onb::io::parse_vector_line(line, "round-trip", back)) fail("formatted vector parsed as empty", line);
    for (int c = 0; c < 3; ++c) {
        if (std::isnan(v[c]) ? !std::isnan(back[c]) : std::memcmp(&v[c], &back[c], sizeof(float)) != 0)
            fail("vector does not round-trip", line);
    }
}

// The same bytes as `onb pack` and `onb unpack` input (seven numbers a line,
// one word a line): errors name the file, chunks keep to their size, 32-bit
// words fit in 32 bits.
template <class Row, class Next>
void read_rows(const std::uint8_t* data, std::size_t size, std::size_t chunk, const Next& next)
{
    std::FILE* f = fmemopen(const_cast<std::uint8_t*>(data), size, "r");
    if (!f) return;
    try {
        onb::io::VectorReader reader(f, "fuzz.txt");
        std::vector<Row> out;
        while (next(reader, out, chunk))
            if (out.size() > chunk) fail("row chunk larger than asked", std::to_string(out.size()));
    } catch (const onb::io::InputError& e) {
        check_error(e, "fuzz.txt");
    }
    std::fclose(f);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    // The whole input as a file, read in chunks of 1..8 vectors (the first
    // byte picks), so chunk edges land everywhere.
    const std::size_t chunk = size ? 1 + data[0] % 8 : 1;
    if (std::FILE* f = fmemopen(const_cast<std::uint8_t*>(data), size, "r")) {
        try {
            onb::io::VectorReader reader(f, "fuzz.txt");
            onb::Normals out;
            std::size_t total = 0;
            while (reader.next(out, chunk)) {
                if (out.size() > chunk) fail("chunk larger than asked", std::to_string(out.size()));
                total += out.size();
                for (const auto& v : out) check_round_trip(v);
            }
            if (total != reader.vectors_read()) fail("vector count", std::to_string(total));
        } catch (const onb::io::InputError& e) {
            check_error(e, "fuzz.txt");
        }
        std::fclose(f);
    }
    read_rows<onb::TangentFrame>(
        data, size, chunk, [](onb::io::VectorReader& r, auto& out, std::size_t n) { return r.next_frames(out, n); });
    for (const int bits : {32, 64})
        read_rows<std::uint64_t>(data, size, chunk, [bits](onb::io::VectorReader& r, auto& out, std::size_t n) {
            const bool more = r.next_words(out, n, bits);
            for (const std::uint64_t w : out)
                if (bits == 32 && w >> 32) fail("32-bit word wider than 32 bits", std::to_string(w));
            return more;
        });
    // The first line, straight to the parser, without the reader's length cap
    // (lines never hold '\n': the reader splits there).
    const auto* text = reinterpret_cast<const char*>(data);
    const auto* nl = static_cast<const char*>(std::memchr(text, '\n', size));
    glm::vec3 v;
    try {
        if (onb::io::parse_vector_line(std::string(text, nl ? std::size_t(nl - text) : size), "line", v))
            check_round_trip(v);
    } catch (const onb::io::InputError& e) {
        check_error(e, "line");
    }
    return 0;
}
