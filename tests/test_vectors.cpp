// The test-vector sets and the text format.
#include <gtest/gtest.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "vectors/random.hpp"
#include "vectors/sets.hpp"
#include "io/text.hpp"
#include "temp_dir.hpp"

using namespace onb;
using namespace onb::io;

namespace {

TEST(Sets, UniformIsDeterministicUnitAndSeeded)
{
    const auto a = uniform_set(1000, 5), b = uniform_set(1000, 5), c = uniform_set(1000, 6);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    double mean_z = 0;
    for (const auto& n : a) {
        EXPECT_NEAR(glm::length(glm::dvec3(n)), 1.0, 1e-7);
        mean_z += n.z;
    }
    EXPECT_NEAR(mean_z / 1000, 0.0, 0.1); // 3 sigma of a uniform z is 0.055
}

TEST(Sets, SouthPoleSweepStepsOneUlpAtATime)
{
    const auto s = south_pole_sweep(100, 4);
    ASSERT_EQ(s.size(), 400u);
    EXPECT_EQ(s[0].z, -1.0f);
    EXPECT_EQ(s[0].x, 0.0f);
    for (std::size_t k = 1; k < 100; ++k) EXPECT_EQ(s[4 * k].z, std::nextafter(s[4 * (k - 1)].z, 0.0f));
}

TEST(Sets, DiscGridIsTheSouthernHemisphere)
{
    const auto d = disc_grid(64);
    EXPECT_GT(d.size(), std::size_t(64 * 64 * 3 / 4));
    for (const auto& n : d) {
        EXPECT_LE(n.z, 0.0f);
        EXPECT_LE(double(n.x) * n.x + double(n.y) * n.y, 1.0);
    }
}

TEST(Sets, AxesHaveEverySignedZero)
{
    const auto a = axes_set();
    ASSERT_EQ(a.size(), 24u);
    int negative_zeros = 0;
    for (const auto& n : a)
        for (int c = 0; c < 3; ++c) negative_zeros += n[c] == 0.0f && std::signbit(n[c]);
    EXPECT_EQ(negative_zeros, 24); // each of the 24 has two zero slots, half of them negative
}

// Every input bit our generators vary reaches every output word: all 32
// bits of the index words (0 and 3) and of the seed (1), and the low 16 bits
// of the draw counter (2; it stays below 64). pcg4d is not a full-avalanche
// hash: measured here, bits 30 and 31 of word 2 do not reach output word 0,
// and a flipped input bit flips 54.5 of the 128 output bits on average, not
// 64. The bound of 48 catches a broken hash; the GLSL twin is checked bit for
// bit against this one by every `onb accuracy` run.
TEST(Random, Pcg4dMixesEveryInputBitWeUse)
{
    const glm::uvec4 base(12345u, 1u, 0u, 0x6f6e62u);
    const glm::uvec4 r = pcg4d(base);
    int total = 0, flips = 0;
    for (int word = 0; word < 4; ++word) {
        for (int bit = 0; bit < (word == 2 ? 16 : 32); ++bit) {
            glm::uvec4 v = base;
            v[word] ^= 1u << bit;
            const glm::uvec4 d = pcg4d(v) ^ r;
            for (int w = 0; w < 4; ++w) {
                EXPECT_NE(d[w], 0u) << "input word " << word << " bit " << bit << " misses output word " << w;
                total += __builtin_popcount(d[w]);
            }
            flips++;
        }
    }
    EXPECT_GT(double(total) / flips, 48.0);
    EXPECT_EQ(unit_float(0), 0.0f);
    EXPECT_EQ(unit_float(0xffffffffu), 1.0f - 0x1p-24f);
}

struct Parse : ::testing::Test {
    glm::vec3 v;
    bool parse(const std::string& line) { return parse_vector_line(line, "f:1", v); }
    std::string error(const std::string& line)
    {
        try {
            parse(line);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }
};

TEST_F(Parse, AcceptsNumbersCommentsAndSpecialValues)
{
    EXPECT_TRUE(parse("1 2 3"));
    EXPECT_EQ(v, glm::vec3(1, 2, 3));
    EXPECT_TRUE(parse("  +0.5\t-0  1e-3   # comment"));
    EXPECT_EQ(v, glm::vec3(0.5f, -0.0f, 1e-3f));
    EXPECT_TRUE(std::signbit(v.y));
    EXPECT_TRUE(parse("nan inf -inf"));
    EXPECT_TRUE(std::isnan(v.x));
    EXPECT_TRUE(std::isinf(v.y) && v.z < 0);
    EXPECT_TRUE(parse("1e-45 -1e-40 0.00038527316"));
    EXPECT_EQ(v.x, 1e-45f); // denormals are numbers
    EXPECT_FALSE(parse(""));
    EXPECT_FALSE(parse("   # only a comment"));
    EXPECT_FALSE(parse("\r"));
}

TEST_F(Parse, RejectsWhatIsNotThreeFloats)
{
    EXPECT_EQ(error("1 2"), "f:1: expected three numbers, found 2");
    EXPECT_EQ(error("1 2 3 4"), "f:1: more than three numbers");
    EXPECT_EQ(error("1 2 x"), "f:1: 'x' is not a number");
    EXPECT_EQ(error("1 2 3x"), "f:1: '3x' is not a number");
    EXPECT_EQ(error("1e999 0 0"), "f:1: number '1e999' does not fit in float32");
    EXPECT_EQ(error("0 -3.5e38 0"), "f:1: number '-3.5e38' does not fit in float32");
    EXPECT_EQ(error("1,2,3"), "f:1: '1,2,3' is not a number");
    EXPECT_EQ(error("0x1p3 0 0"), "f:1: '0x1p3' is not a number");
    EXPECT_EQ(error("++1 0 0"), "f:1: '++1' is not a number");
    EXPECT_EQ(error("1 2 3 # 4"), "");
    EXPECT_EQ(error("1 2 #3"), "f:1: expected three numbers, found 2");
    // A long token is cut in the message, so the error stays a short line.
    EXPECT_EQ(error(std::string(100, '7') + "x 0 0"), "f:1: '" + std::string(32, '7') + "...' is not a number");
}

TEST_F(Parse, UnderflowRoundsOverflowFails)
{
    EXPECT_TRUE(parse("1e-50 -1e-50 3.4028234e38"));
    EXPECT_EQ(v.x, 0.0f);
    EXPECT_TRUE(std::signbit(v.y));
    EXPECT_EQ(v.z, 3.4028234e38f);
    EXPECT_EQ(error("0 0 1e39"), "f:1: number '1e39' does not fit in float32");
    EXPECT_EQ(error("0 0 1e39x"), "f:1: '1e39x' is not a number");
}

// A temporary file with a name no other process uses (mkstemps: the ci and
// asan trees run these tests at the same time), removed at the end of the
// test.
struct TempFile {
    std::filesystem::path path;
    explicit TempFile(const std::string& contents)
    {
        std::string name = (std::filesystem::temp_directory_path() / "onb_test_XXXXXX.txt").string();
        const int fd = ::mkstemps(name.data(), 4);
        if (fd < 0) throw std::runtime_error("mkstemps failed for " + name);
        ::close(fd);
        path = name;
        std::ofstream(path, std::ios::binary) << contents;
    }
    ~TempFile() { std::filesystem::remove(path); }
    std::string name() const { return path.string(); }
};

TEST(Reader, NamesFileAndLine)
{
    const TempFile file("# header\n\n1 0 0\n0 1 0\n0 1\n");
    const auto& path = file.path;
    VectorReader r(path.string());
    Normals chunk;
    EXPECT_TRUE(r.next(chunk, 1));
    EXPECT_EQ(chunk.size(), 1u);
    try {
        r.next(chunk, 10);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), path.string() + ":5: expected three numbers, found 2");
    }
    EXPECT_THROW(VectorReader("/nonexistent/onb.txt"), InputError);
    EXPECT_THROW(VectorReader(std::filesystem::temp_directory_path().string()), InputError);
}

std::string reader_error(const std::string& contents, std::size_t chunk = 1000)
{
    TempFile f(contents);
    try {
        VectorReader r(f.name());
        Normals n;
        while (r.next(n, chunk)) {
        }
    } catch (const InputError& e) {
        const std::string what = e.what();
        return what.substr(f.name().size()); // ":LINE: ..." without the temporary name
    }
    return "";
}

TEST(Reader, FilesWithoutVectorsAreErrors)
{
    EXPECT_EQ(reader_error(""), ": empty file, no vectors");
    EXPECT_EQ(reader_error("# a\n\n  # b\n"), ":3: no vectors, only comments and blank lines");
    EXPECT_EQ(reader_error("\n"), ":1: no vectors, only comments and blank lines");
    EXPECT_EQ(reader_error("1 0 0"), ""); // no final newline is fine
}

TEST(Reader, LinesAreCappedAt4KiB)
{
    const std::size_t cap = VectorReader::max_line_bytes;
    const std::string pad(cap - 5, ' ');
    EXPECT_EQ(reader_error("1 0 0" + pad + "\n"), ""); // exactly the cap
    EXPECT_EQ(reader_error("1 0 0" + pad + " \n"), ":1: line longer than 4096 bytes");
    EXPECT_EQ(reader_error("0 0 1\n#" + std::string(cap, 'c')), ":2: line longer than 4096 bytes");
    // Lines across the 64 KiB read buffer's edges are whole: 20 000 lines of
    // varied length, every vector read back.
    std::string many;
    for (int i = 0; i < 20000; ++i) many += std::to_string(i) + std::string(std::size_t(i % 7), ' ') + " 0 1\n";
    TempFile f(many);
    VectorReader r(f.name());
    Normals n, all;
    while (r.next(n, 333)) all.insert(all.end(), n.begin(), n.end());
    ASSERT_EQ(all.size(), 20000u);
    for (int i = 0; i < 20000; ++i) ASSERT_EQ(all[std::size_t(i)], glm::vec3(float(i), 0, 1)) << i;
    EXPECT_EQ(r.lines_read(), 20000u);
    EXPECT_EQ(r.vectors_read(), 20000u);
}

TEST(Reader, ErrorsNameEveryKindOfLine)
{
    EXPECT_EQ(reader_error("1 0 0\r\n0 1 0\r\n1 2\r\n"), ":3: expected three numbers, found 2");
    EXPECT_EQ(reader_error(std::string("1 0 0\n0 1 \0\n", 12), 1), ":2: binary data, not text");
    EXPECT_EQ(reader_error("1 0 0\n\n\n1 1 1 1\n", 1), ":4: more than three numbers");
    EXPECT_THROW(VectorReader(""), InputError);
}

// The high-water mark of this process's resident set (VmHWM), in KiB.
// (Not getrusage's ru_maxrss: on Linux that also takes the peak of the
// process image exec replaced, here the parent test's.)
long peak_rss_kib()
{
    std::ifstream status("/proc/self/status");
    std::string key;
    long kib = -1;
    while (status >> key) {
        if (key == "VmHWM:") {
            status >> kib;
            break;
        }
        status.ignore(1 << 20, '\n');
    }
    return kib;
}

// The measurement itself, in a process that has done nothing else.
void stream_a_pipe_and_measure()
{
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    constexpr std::size_t comment_lines = 60000, short_lines = 2000000;
    std::thread writer([fd = fds[1]] {
        std::string block = "#" + std::string(4094, 'c') + "\n0.6 0.8 0\n";
        auto put = [fd](const std::string& s) {
            for (std::size_t done = 0; done < s.size();) {
                const auto n = ::write(fd, s.data() + done, s.size() - done);
                if (n <= 0) return false;
                done += std::size_t(n);
            }
            return true;
        };
        bool open = true;
        for (std::size_t i = 0; open && i < comment_lines; ++i) open = put(block);
        std::string lines;
        for (std::size_t i = 0; open && i < short_lines; ++i) {
            lines += "0 0 1\n";
            if (lines.size() > 60000) open = put(lines), lines.clear();
        }
        if (open) put(lines);
        ::close(fd);
    });
    std::FILE* in = ::fdopen(fds[0], "rb");
    ASSERT_NE(in, nullptr);
    const long before = peak_rss_kib();
    ASSERT_GT(before, 0) << "no VmHWM in /proc/self/status";
    std::size_t vectors = 0;
    {
        VectorReader r(in, "pipe");
        Normals chunk;
        while (r.next(chunk, 1 << 16)) vectors += chunk.size();
        EXPECT_EQ(r.lines_read(), 2 * comment_lines + short_lines);
    }
    const long after = peak_rss_kib();
    std::fclose(in);
    writer.join();
    EXPECT_EQ(vectors, comment_lines + short_lines);
    // 245 MiB + 12 MiB went through. The reader holds a 4 MiB block, the
    // vectors it parsed ahead from it (at most 12 bytes for each 6-byte line:
    // 8 MiB) and a chunk of 768 KiB; the writer thread its stack and a 60 KB
    // string. Measured +6.7 MiB (+8.0 MiB under ASan, without quarantine);
    // reading the input whole would need 256 MiB. (The bound was 8 MiB for
    // the reader of 64 KiB reads before the speed work; it is now the
    // reader's own buffers.)
    EXPECT_LT(after - before, 16 * 1024) << "peak RSS grew from " << before << " to " << after << " KiB";
    std::printf("streamed %zu vectors in %.0f MiB: peak RSS %ld -> %ld KiB\n", vectors,
                double(comment_lines * 4106 + short_lines * 6) / (1 << 20), before, after);
    // The marker the parent asks for: this process did measure, and passed.
    if (!::testing::Test::HasFailure())
        std::ofstream(std::getenv("ONB_READER_RSS_CHILD")) << "measured " << vectors << "\n";
}

// Memory stays bounded whatever the input's size: 256 MiB through a pipe
// (4 KiB comment lines and a vector after each, then 2 million short vector
// lines), read in chunks of 2^16, raise the peak RSS by far less than the
// input. Reading it whole would need 256 MiB.
//
// A peak is a process-wide high-water mark: in a process that ran other
// tests first it would already hold their memory and hide the reader's. So
// the test runs this binary again in a process of its own, filtered to this
// test, and measures there (ONB_READER_RSS_CHILD names a marker file). The
// filter is this test's own name, and the parent requires the marker the
// child writes after measuring: a child that ran no test (a renamed test, a
// stale filter) exits 0 but writes none.
TEST(Reader, StreamsAPipeInBoundedMemory)
{
    if (std::getenv("ONB_READER_RSS_CHILD")) {
        stream_a_pipe_and_measure();
        return;
    }
    // Under ASan the quarantine keeps freed memory resident on purpose and
    // would count as growth: the child runs without it (as cli_test.sh's
    // memory checks do).
    const char* asan = std::getenv("ASAN_OPTIONS");
    const test::TempDir dir;
    const auto marker = dir / "measured";
    std::vector<std::string> env_strings{"ONB_READER_RSS_CHILD=" + marker.string(),
                                         std::string("ASAN_OPTIONS=") + (asan ? std::string(asan) + ":" : "") +
                                             "quarantine_size_mb=0"};
    for (char** e = environ; *e; ++e)
        if (std::string_view(*e).substr(0, 13) != "ASAN_OPTIONS=") env_strings.emplace_back(*e);
    std::vector<char*> envp;
    for (auto& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);
    const ::testing::TestInfo* self = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string exe = "/proc/self/exe",
                filter = std::string("--gtest_filter=") + self->test_suite_name() + "." + self->name();
    char* argv[] = {exe.data(), filter.data(), nullptr};
    std::fflush(stdout);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv, envp.data()), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "the measuring process failed (above), status " << status;
    std::ifstream written(marker);
    std::string word;
    EXPECT_TRUE(written >> word && word == "measured") << "the measuring process (" << filter << ") did not measure";
}

TEST(Format, NineDigitsRoundTrip)
{
    const float values[] = {0.1f, -1.0f / 3.0f, 1e-45f, 3.4028235e38f, -0.0f};
    const std::string s = format_floats(values, 5);
    EXPECT_EQ(s, "0.100000001 -0.333333343 1.40129846e-45 3.40282347e+38 -0");
    glm::vec3 v;
    parse_vector_line(format_floats(values, 3), "x", v);
    EXPECT_EQ(v, glm::vec3(values[0], values[1], values[2]));
}

} // namespace
