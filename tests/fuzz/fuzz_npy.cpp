// libFuzzer target: the .npy reader (src/io/npy.cpp) on arbitrary bytes: the
// header parser alone, then NpyReader over the same bytes as a file, reading
// every row. Beyond "no crash, no leak, no UB": an error is an InputError of
// one line naming the file, a header that parses says where the data starts,
// within the bytes given, and a file the reader accepts hands out exactly the
// bytes after its header, in rows of the size asked.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/npy.hpp"
#include "io/input_error.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail)
{
    std::fprintf(stderr, "fuzz_npy: %s: %s\n", what, detail.c_str());
    std::abort();
}

// `max_bytes`: the header parser's lines are short; the reader's may quote a
// shape of 32 dimensions of 20 digits each (about 700 bytes), still one line.
void check_error(const onb::io::InputError& e, const std::string& name, std::size_t max_bytes)
{
    const std::string what = e.what();
    if (what.rfind(name + ": ", 0) != 0) fail("error does not name the file", what);
    if (what.find('\n') != std::string::npos) fail("error is more than one line", what);
    if (what.size() > max_bytes) fail("error line is too long", what);
}

// NpyReader takes a path (it opens the file and asks its size by name): the
// input goes to one memfd, rewritten for each input and named through
// /proc/self/fd, so nothing is written to disk and no file is left behind.
const std::string& write_input(const std::uint8_t* data, std::size_t size)
{
    static const int fd = memfd_create("fuzz.npy", MFD_CLOEXEC);
    static const std::string path = "/proc/self/fd/" + std::to_string(fd);
    if (fd < 0 || ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != ssize_t(size)) fail("memfd", path);
    return path;
}

// Reads every row, in chunks of 1..4 rows through each of the reader's three
// calls in turn, and checks them against the input's bytes after the header.
void read_all(onb::io::NpyReader& reader, const std::uint8_t* data, std::size_t size, std::size_t offset)
{
    const std::size_t row_bytes = 4 * reader.row_values();
    if (offset + reader.rows() * row_bytes != size) fail("accepted a file of the wrong size", std::to_string(size));
    std::vector<std::uint32_t> words;
    std::vector<float> floats;
    std::size_t done = 0;
    for (unsigned call = 0;; ++call) {
        const std::size_t ask = 1 + call % 4;
        const void* got = nullptr;
        std::size_t n = 0;
        if (call % 3 == 0) {
            if (reader.next(words, ask)) got = words.data(), n = words.size() / reader.row_values();
        } else if (call % 3 == 1) {
            if (reader.next(floats, ask)) got = floats.data(), n = floats.size() / reader.row_values();
        } else {
            words.resize(ask * reader.row_values());
            n = reader.read_rows(words.data(), ask);
            got = words.data();
        }
        if (n == 0) break;
        if (n > ask || done + n > reader.rows()) fail("more rows than asked or declared", std::to_string(n));
        if (std::memcmp(got, data + offset + done * row_bytes, n * row_bytes) != 0)
            fail("rows differ from the file's bytes", std::to_string(done));
        done += n;
    }
    if (done != reader.rows()) fail("rows read short of the header's count", std::to_string(done));
}

// One NpyReader over the input: accepted and read to the end, or an error.
void read_as(const std::string& path, const std::uint8_t* data, std::size_t size, onb::io::NpyType type,
             const std::vector<std::size_t>& row_shape, std::size_t offset)
{
    try {
        onb::io::NpyReader reader(path, type, row_shape);
        read_all(reader, data, size, offset);
    } catch (const onb::io::InputError& e) {
        check_error(e, path, 1024);
    }
}

// The row shape of the header's own dtype and shape, where a caller could
// fix it (dimensions 1 to 2^16 values a row): the reader then gets past its
// dtype and shape checks on any well-formed header, to its size checks and
// the rows. Zero or huge dimensions are no row shape any caller passes.
bool row_shape_of(const onb::io::NpyHeader& h, onb::io::NpyType& type, std::vector<std::size_t>& row_shape)
{
    if (h.shape.empty()) return false;
    type = h.descr == "<u4" ? onb::io::NpyType::uint32 : onb::io::NpyType::float32;
    row_shape.assign(h.shape.begin() + 1, h.shape.end());
    std::size_t values = 1;
    for (const std::size_t d : row_shape) {
        if (d == 0 || d > (std::size_t(1) << 16) / values) return false;
        values *= d;
    }
    return true;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    onb::io::NpyHeader h;
    bool parsed = false;
    try {
        h = onb::io::parse_npy_header(reinterpret_cast<const char*>(data), size, "fuzz.npy");
        if (h.data_offset > size) fail("data offset past the bytes", std::to_string(h.data_offset));
        if (h.shape.size() > 32) fail("too many dimensions", std::to_string(h.shape.size()));
        parsed = true;
    } catch (const onb::io::InputError& e) {
        check_error(e, "fuzz.npy", 256);
    }
    // As `onb frames --input x.npy` reads it: float32 vectors, (N, 3).
    const std::string& path = write_input(data, size);
    const std::vector<std::size_t> vectors{3};
    read_as(path, data, size, onb::io::NpyType::float32, vectors, h.data_offset);
    onb::io::NpyType type;
    std::vector<std::size_t> row_shape;
    if (parsed && row_shape_of(h, type, row_shape) && (type != onb::io::NpyType::float32 || row_shape != vectors))
        read_as(path, data, size, type, row_shape, h.data_offset);
    return 0;
}
