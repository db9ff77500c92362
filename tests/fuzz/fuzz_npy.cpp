// libFuzzer target: the .npy header parser (src/io/npy.cpp) on arbitrary
// bytes. Beyond "no crash, no leak, no UB": an error is an InputError of one
// line naming the file, and a header that parses says where the data starts,
// within the bytes given.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/npy.hpp"
#include "io/input_error.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail)
{
    std::fprintf(stderr, "fuzz_npy: %s: %s\n", what, detail.c_str());
    std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    try {
        const onb::io::NpyHeader h = onb::io::parse_npy_header(reinterpret_cast<const char*>(data), size, "fuzz.npy");
        if (h.data_offset > size) fail("data offset past the bytes", std::to_string(h.data_offset));
        if (h.shape.size() > 32) fail("too many dimensions", std::to_string(h.shape.size()));
    } catch (const onb::io::InputError& e) {
        const std::string what = e.what();
        if (what.rfind("fuzz.npy: ", 0) != 0) fail("error does not name the file", what);
        if (what.find('\n') != std::string::npos) fail("error is more than one line", what);
        if (what.size() > 256) fail("error line is too long", what);
    }
    return 0;
}
