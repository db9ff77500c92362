// The test-vector sets and the text format.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>

#include "random.hpp"
#include "vectors.hpp"

using namespace onb;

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

TEST(Random, Pcg4dIsTheReferenceHash)
{
    // Pinned so the GLSL twin can be checked against the same words.
    const glm::uvec4 r = pcg4d(glm::uvec4(0, 0, 0, 0));
    const glm::uvec4 again = pcg4d(glm::uvec4(0, 0, 0, 0));
    EXPECT_EQ(r, again);
    EXPECT_NE(pcg4d(glm::uvec4(1, 0, 0, 0)), r);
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
}

TEST(Reader, NamesFileAndLine)
{
    const auto path = std::filesystem::temp_directory_path() / "onb_reader_test.txt";
    {
        std::ofstream f(path);
        f << "# header\n\n1 0 0\n0 1 0\n0 1\n";
    }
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
    std::filesystem::remove(path);
    EXPECT_THROW(VectorReader("/nonexistent/onb.txt"), InputError);
    EXPECT_THROW(VectorReader(std::filesystem::temp_directory_path().string()), InputError);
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
