// tangent_golden.hpp — tests/data/tangent_golden.txt, the frozen words of the
// packed tangent format, read for the gtests (test_tangent.cpp, test_hlsl.cpp).
// The file's header describes its lines; this reader refuses anything else, so
// a table that lost its lines or its format name fails instead of passing
// empty.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "onb/method.hpp"
#include "onb/tangent.hpp"

#ifndef ONB_TANGENT_GOLDEN
#error "ONB_TANGENT_GOLDEN (the path of tests/data/tangent_golden.txt) is set by tests/CMakeLists.txt"
#endif

namespace onb::test {

struct GoldenLine {
    bool pack = false; // pack: frame -> word; unpack: word -> frame
    int layout = 32;   // 32 or 64
    Method reference = Method::continuous;
    TangentFrame frame{};      // the input (pack) or the expected frame (unpack)
    std::string frame_text[7]; // the floats as written (%.9g)
    std::uint64_t word = 0;    // the expected word (pack) or the input (unpack)
    int line = 0;              // in the file, for messages
};

struct GoldenTable {
    std::string format; // "onb-tangent-1"
    std::vector<GoldenLine> lines;
};

inline std::uint32_t float_bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

// The %.9g spelling the table uses (nan without a sign).
inline std::string golden_spelling(float f)
{
    if (std::isnan(f)) return "nan";
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", double(f));
    return b;
}

// A frame as a table line spells it: nx ny nz tx ty tz w.
inline std::string golden_spelling(const TangentFrame& f)
{
    std::string s;
    const float* v = &f.n.x;
    for (int k = 0; k < 7; ++k) s += (k ? " " : "") + golden_spelling(v[k]);
    return s;
}

inline GoldenTable read_golden(const char* path = ONB_TANGENT_GOLDEN)
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error(std::string(path) + ": cannot open");
    GoldenTable t;
    std::string text;
    for (int number = 1; std::getline(in, text); ++number) {
        const std::string where = std::string(path) + ":" + std::to_string(number);
        if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
        std::istringstream fields(text);
        std::string kind, ref, word;
        if (!(fields >> kind)) continue;
        if (kind == "format") {
            fields >> t.format;
            continue;
        }
        GoldenLine g;
        g.line = number;
        g.pack = kind == "pack";
        if (!g.pack && kind != "unpack") throw std::runtime_error(where + ": unknown line '" + kind + "'");
        fields >> g.layout >> ref;
        const auto m = parse_method(ref);
        if (!m || (g.layout != 32 && g.layout != 64)) throw std::runtime_error(where + ": bad layout or reference");
        g.reference = *m;
        if (!g.pack) fields >> word;
        float* f = &g.frame.n.x;
        for (int k = 0; k < 7; ++k) {
            fields >> g.frame_text[k];
            char* end = nullptr;
            f[k] = std::strtof(g.frame_text[k].c_str(), &end);
            if (g.frame_text[k].empty() || *end)
                throw std::runtime_error(where + ": '" + g.frame_text[k] + "' is not a float");
        }
        if (g.pack) fields >> word;
        std::string extra;
        if (word.rfind("0x", 0) != 0 || fields >> extra) throw std::runtime_error(where + ": malformed line");
        g.word = std::strtoull(word.c_str(), nullptr, 16);
        t.lines.push_back(g);
    }
    return t;
}

inline bool same_bits(const TangentFrame& a, const TangentFrame& b)
{
    const float* x = &a.n.x;
    const float* y = &b.n.x;
    for (int k = 0; k < 7; ++k)
        if (float_bits(x[k]) != float_bits(y[k])) return false;
    return true;
}

// The twin tests' tolerance where bits may differ: inversesqrt (hughes-moller,
// stark; Vulkan allows 2 ULP) may move the angle by one code ...
inline bool within_one_angle_code(std::uint64_t got, std::uint64_t want, TangentBits l)
{
    const std::uint64_t angle_mask = ((std::uint64_t(1) << l.angle_bits) - 1) << (2 * l.normal_bits);
    const auto a = [&](std::uint64_t p) { return std::int64_t((p & angle_mask) >> (2 * l.normal_bits)); };
    const std::int64_t d = std::abs(a(got) - a(want));
    return (got & ~angle_mask) == (want & ~angle_mask) && (d <= 1 || d == (std::int64_t(1) << l.angle_bits) - 1);
}

// ... and a decoded component by its 2 ULP carried through the tangent's sum.
inline bool within_unpack_tolerance(const TangentFrame& got, const TangentFrame& want)
{
    const float* x = &got.n.x;
    const float* y = &want.n.x;
    for (int k = 0; k < 7; ++k)
        if (!(std::abs(x[k] - y[k]) <= 1e-6f)) return false;
    return true;
}

} // namespace onb::test
