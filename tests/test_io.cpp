// The fast text path (format_float against printf, the two-thread reader and
// formatter against the one-line functions) and the .npy reader and writer.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <csignal>
#include <sys/resource.h>
#include <unistd.h>
#include <random>
#include <stdexcept>
#include <sstream>
#include <string>

#include "io/npy.hpp"
#include "io/output.hpp"
#include "io/run_two.hpp"
#include "io/text.hpp"
#include "temp_dir.hpp"

using namespace onb;
using namespace onb::io;

namespace {

std::string printf9(float v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", double(v));
    return buf;
}

std::string fast9(float v)
{
    char buf[32];
    return std::string(buf, format_float(buf, v));
}

std::filesystem::path temp_file(const test::TempDir& dir, const std::string& name, const std::string& bytes)
{
    const auto path = dir / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

} // namespace

TEST(FormatFloat, SameBytesAsPrintfForRandomBitPatterns)
{
    std::mt19937 rng(5);
    for (int i = 0; i < 2000000; ++i) {
        const float v = std::bit_cast<float>(std::uint32_t(rng()));
        ASSERT_EQ(fast9(v), printf9(v)) << std::hexfloat << v;
    }
}

TEST(FormatFloat, SameBytesAsPrintfWhereTheLayoutAndRoundingChange)
{
    // Every float in [0.5, 0.53) and around the decimal exponents where %g
    // switches layout or the digit count carries (9.99999999e-5 -> 1e-4).
    for (std::uint32_t u = 0x3f000000u; u < 0x3f080000u; ++u)
        ASSERT_EQ(fast9(std::bit_cast<float>(u)), printf9(std::bit_cast<float>(u)));
    for (int e = -40; e <= 39; ++e) {
        const float p = std::pow(10.0f, float(e));
        float v = p;
        for (int k = 0; k < 200; ++k) v = std::nextafter(v, 0.0f);
        for (int k = 0; k < 400; ++k, v = std::nextafter(v, std::numeric_limits<float>::infinity())) {
            ASSERT_EQ(fast9(v), printf9(v)) << std::hexfloat << v;
            ASSERT_EQ(fast9(-v), printf9(-v));
        }
    }
    for (float v : {0.0f, -0.0f, 1.0f, -1.0f, 16777215.0f, 16777216.0f, 1e-45f, 1.17549435e-38f,
                    std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()})
        EXPECT_EQ(fast9(v), printf9(v)) << v;
}

TEST(FormatRows, TwoThreadsGiveTheOneLineFunctionsBytes)
{
    // More rows than the one-thread limit, an odd count so the halves differ.
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<float> values(6 * 20011);
    for (auto& v : values) v = u(rng);
    std::string expected;
    for (std::size_t r = 0; r < 20011; ++r) expected += format_floats(&values[6 * r], 6) + "\n";
    std::string got = "kept ";
    format_rows(values.data(), 20011, 6, got);
    EXPECT_EQ(got, "kept " + expected);
}

// A worker that throws hands its exception to the caller (a plain
// std::thread would end the process through std::terminate).
TEST(FormatRows, AWorkersExceptionReachesTheCaller)
{
    bool first_ran = false;
    EXPECT_THROW(run_two([&] { first_ran = true; }, [] { throw std::bad_alloc(); }), std::bad_alloc);
    EXPECT_TRUE(first_ran);
    // Both throw: the first half's error, as if run in order.
    EXPECT_THROW(run_two([] { throw std::length_error("first"); }, [] { throw std::bad_alloc(); }), std::length_error);
    // format_rows with more rows than a string can hold: each thread's
    // resize throws, and the caller gets the exception. (The values are never
    // read: the resize comes first.)
    const float v = 0;
    std::string out;
    EXPECT_THROW(format_rows(&v, std::size_t(1) << 60, 1, out), std::length_error);
}

TEST(Reader, TwoThreadsReadBigFilesInOrderAndNameTheFirstBadLine)
{
    // ~1 MB of lines: the reader parses it on two threads.
    std::string text;
    Normals expected;
    for (int i = 0; i < 40000; ++i) {
        const auto f = static_cast<float>(i);
        const glm::vec3 v{f, f * 0.5f, -f};
        expected.push_back(v);
        text += format_floats(&v.x, 3) + (i % 7 == 0 ? "   # comment\n" : "\n");
    }
    const test::TempDir dir;
    const auto good = temp_file(dir, "big.txt", text);
    Normals chunk;
    for (const std::size_t max : {std::size_t(3000), std::size_t(1) << 20}) { // one thread, two
        VectorReader reader(good.string());
        Normals all;
        while (reader.next(chunk, max)) {
            ASSERT_LE(chunk.size(), max);
            all.insert(all.end(), chunk.begin(), chunk.end());
        }
        EXPECT_EQ(all, expected);
        EXPECT_EQ(reader.lines_read(), 40000u);
    }
    // Errors in both halves: the first is reported, with its line.
    std::string bad = text;
    auto at_line = [&](const std::string& s, int line) {
        std::size_t p = 0;
        for (int i = 1; i < line; ++i) p = s.find('\n', p) + 1;
        return p;
    };
    bad.insert(at_line(bad, 30001), "x y z\n");
    bad.insert(at_line(bad, 1234), "1 2\n");
    const auto bad_file = temp_file(dir, "bad.txt", bad);
    try {
        VectorReader r(bad_file.string());
        while (r.next(chunk, std::size_t(1) << 20)) {
        }
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), bad_file.string() + ":1234: expected three numbers, found 2");
    }
    bad.erase(at_line(bad, 1234), 4);
    const auto second_half = temp_file(dir, "bad2.txt", bad);
    try {
        VectorReader r(second_half.string());
        while (r.next(chunk, std::size_t(1) << 20)) {
        }
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), second_half.string() + ":30001: 'x' is not a number");
    }
}

TEST(Npy, WriterAndReaderRoundTripWithTheRowCountKnownOrNot)
{
    const std::vector<float> values{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    const test::TempDir dir;
    for (const bool known : {true, false}) {
        const auto path = dir / ("rt_" + std::to_string(known) + ".npy");
        {
            std::ofstream out(path, std::ios::binary);
            NpyWriter w(out, NpyType::float32, {2, 3}, known ? 2 : NpyWriter::unknown);
            w.write(values.data(), 1);
            w.write(values.data() + 6, 1);
            w.finish();
        }
        std::ifstream in(path, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), {});
        const NpyHeader h = parse_npy_header(bytes.data(), bytes.size(), "rt");
        EXPECT_EQ(h.descr, "<f4");
        EXPECT_EQ(h.shape, (std::vector<std::size_t>{2, 2, 3}));
        EXPECT_EQ(h.data_offset % 64, 0u);
        NpyReader r(path.string(), NpyType::float32, {2, 3});
        EXPECT_EQ(r.rows(), 2u);
        std::vector<float> back;
        ASSERT_TRUE(r.next(back, 10));
        EXPECT_EQ(back, values);
        EXPECT_FALSE(r.next(back, 10));
    }
}

TEST(AtomicOutput, AFailedWriteIsSaidAsSuchAndLeavesNoFile)
{
    const test::TempDir dir;
    const std::string path = (dir / "big.bin").string();
    rlimit old{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN); // a write past the limit fails with EFBIG instead
    rlimit small = old;
    small.rlim_cur = 1 << 16;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string message;
    try {
        AtomicOutput out(path);
        const std::string block(1 << 20, 'x');
        out.stream() << block;
        errno = ENOENT; // what a stale errno said before
        out.commit();
    } catch (const OutputError& e) {
        message = e.what();
    }
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, old_handler);
    EXPECT_EQ(message, path + ": cannot write output (a write to " + path + ".onb-partial failed)");
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_FALSE(std::filesystem::exists(path + ".onb-partial"));
}

TEST(AtomicOutput, AnExistingFileTheUserMayNotWriteIsRefused)
{
    if (geteuid() == 0) GTEST_SKIP() << "root may write any file";
    const test::TempDir dir;
    const std::string path = (dir / "read-only.txt").string();
    std::ofstream(path) << "keep\n";
    std::filesystem::permissions(path, std::filesystem::perms::owner_read);
    try {
        AtomicOutput out(path);
        ADD_FAILURE() << "no error";
    } catch (const OutputError& e) {
        EXPECT_EQ(std::string(e.what()), path + ": cannot write output (Permission denied)");
    }
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "keep");
}

TEST(Npy, ACommentAfterTheDictionaryIsKeptAndTheHeaderStaysInPlace)
{
    const test::TempDir dir;
    const auto path = dir / "c.npy";
    const std::vector<std::uint32_t> words{1, 2, 3};
    {
        std::ofstream out(path, std::ios::binary);
        NpyWriter w(out, NpyType::uint32, {}, NpyWriter::unknown, "onb-tangent-1 layout=32 reference=frisvad");
        w.write(words.data(), words.size());
        w.finish(); // rewrites the header: it must keep its length
    }
    NpyReader r(path.string(), NpyType::uint32, {});
    EXPECT_EQ(r.comment(), "onb-tangent-1 layout=32 reference=frisvad");
    std::vector<std::uint32_t> back;
    ASSERT_TRUE(r.next(back, 10));
    EXPECT_EQ(back, words);
    for (const std::size_t rows : {std::size_t(1), std::size_t(-1)})
        EXPECT_EQ(npy_header(NpyType::uint32, {rows}, true, std::string(60, 'c')).size(),
                  npy_header(NpyType::uint32, {0}, true, std::string(60, 'c')).size());
    const std::string bad = "{'descr': '<u4', 'fortran_order': False, 'shape': (1,), } # \x01";
    std::string d = bad + std::string((64 - (10 + bad.size() + 1) % 64) % 64, ' ') + "\n";
    d = std::string("\x93NUMPY\x01\x00", 8) + char(d.size()) + char(0) + d;
    EXPECT_THROW(parse_npy_header(d.data(), d.size(), "bad"), InputError);
}

TEST(Npy, BadFilesAreOneLineErrorsNamingTheFile)
{
    auto header = [](const std::string& dict) {
        std::string d = dict;
        d.append((64 - (10 + d.size() + 1) % 64) % 64, ' ');
        d += '\n';
        return std::string("\x93NUMPY\x01\x00", 8) + char(d.size() & 0xff) + char(d.size() >> 8) + d;
    };
    const std::string data(24, '\0'); // two float32 (N, 3) rows
    const std::string good = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
    const std::pair<std::string, std::string> cases[] = {
        {"PK\x03\x04 not numpy at all, long enough", "not a .npy file"},
        {std::string("\x93NUMPY\x04\x00", 8) + "xx", "unsupported .npy format version 4.0"},
        {header(good).substr(0, 40), "truncated .npy header"},
        {header("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }") + data + data,
         "dtype '<f8', expected '<f4'"},
        {header("{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }") + data, "dtype '>f4'"},
        {header("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }") + data, "fortran_order True"},
        {header("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 4), }") + data, "shape (2, 4), expected (N, 3)"},
        {header("{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }") + data, "shape (6,), expected (N, 3)"},
        {header("{'descr': '<f4', 'fortran_order': False, 'shape': (nan, 3), }") + data, "not a whole number"},
        {header("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 3), }"), "no vectors"},
        {header("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999, 3), }"), "too large"},
        {header("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), 'x': 1}") + data, "unknown key 'x'"},
        {header("{'descr': '<f4', 'shape': (2, 3), }") + data, "needs 'descr', 'fortran_order' and 'shape'"},
        {header(good) + data.substr(0, 20), "truncated: the header says 2 rows (24 bytes), the file has 20"},
        {header(good) + data + "x", "1 bytes after the data"},
    };
    const test::TempDir dir;
    for (const auto& [bytes, message] : cases) {
        const auto path = temp_file(dir, "bad.npy", bytes);
        try {
            NpyReader r(path.string(), NpyType::float32, {3});
            ADD_FAILURE() << "no error for " << message;
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << what;
            EXPECT_NE(what.find(message), std::string::npos) << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
    const auto ok = temp_file(dir, "good.npy", header(good) + data);
    EXPECT_EQ(NpyReader(ok.string(), NpyType::float32, {3}).rows(), 2u);
}
