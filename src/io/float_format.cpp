#include "io/float_format.hpp"

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "io/run_two.hpp"

namespace onb::io {

namespace {
char* format_float_slow(char* out, float v)
{
    return out + std::snprintf(out, 32, "%.9g", double(v));
}

// round(m 2^-s 10^p), ties to even, exactly: m < 2^24, 1 <= s <= 60, p <= 19.
std::uint64_t scaled_round(std::uint32_t m, int s, int p)
{
    static constexpr std::uint64_t pow10[20] = {1ull,
                                                10ull,
                                                100ull,
                                                1000ull,
                                                10000ull,
                                                100000ull,
                                                1000000ull,
                                                10000000ull,
                                                100000000ull,
                                                1000000000ull,
                                                10000000000ull,
                                                100000000000ull,
                                                1000000000000ull,
                                                10000000000000ull,
                                                100000000000000ull,
                                                1000000000000000ull,
                                                10000000000000000ull,
                                                100000000000000000ull,
                                                1000000000000000000ull,
                                                10000000000000000000ull};
    if (p <= 11 && s < 64) { // m 10^p < 2^61: 64-bit arithmetic is enough
        const std::uint64_t x = m * pow10[p], q = x >> s, r = x & ((std::uint64_t(1) << s) - 1),
                            half = std::uint64_t(1) << (s - 1);
        return q + (r > half || (r == half && (q & 1)) ? 1 : 0);
    }
    const unsigned __int128 x = static_cast<unsigned __int128>(m) * pow10[p];
    const unsigned __int128 q = x >> s, r = x - (q << s), half = static_cast<unsigned __int128>(1) << (s - 1);
    auto rounded = std::uint64_t(q);
    if (r > half || (r == half && (rounded & 1))) ++rounded;
    return rounded;
}

// The 9 digits of q (10^8 <= q < 10^9) at p. Stored straight into the
// output: a digit buffer written in pairs and read back as one 8-byte word
// stalled on store forwarding (15% of format_float's time).
void nine_digits(std::uint64_t q, char* p)
{
    static constexpr char pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                    "8081828384858687888990919293949596979899";
    const auto low = std::uint32_t(q % 100000000u), a = low / 10000, b = low % 10000;
    p[0] = char('0' + q / 100000000u);
    std::memcpy(p + 1, pairs + 2 * (a / 100), 2);
    std::memcpy(p + 3, pairs + 2 * (a % 100), 2);
    std::memcpy(p + 5, pairs + 2 * (b / 100), 2);
    std::memcpy(p + 7, pairs + 2 * (b % 100), 2);
}

// The significant digits of q without trailing zeros (at least 1).
int significant_digits(std::uint64_t q)
{
    int n = 9;
    while (n > 1 && q % 10 == 0) {
        q /= 10;
        --n;
    }
    return n;
}

// printf's %g layout of q's digits (trailing zeros dropped) for decimal
// exponent d, at o; returns the end.
char* layout_g(char* o, std::uint64_t q, int d)
{
    const int nd = significant_digits(q);
    if (d >= -4 && d < 0) { // 0.000ddd
        *o++ = '0';
        *o++ = '.';
        for (int i = 0; i < -d - 1; ++i) *o++ = '0';
        nine_digits(q, o);
        return o + nd;
    }
    if (d >= 0 && d < 9) { // ddd.ddd or ddd
        nine_digits(q, o + 1);
        for (int i = 0; i <= d; ++i) o[i] = i < nd ? o[i + 1] : '0';
        if (nd <= d + 1) return o + d + 1;
        o[d + 1] = '.';
        return o + nd + 1;
    }
    nine_digits(q, o + 1); // d.ddde+XX
    o[0] = o[1];
    o[1] = '.';
    o += nd > 1 ? nd + 1 : 1;
    *o++ = 'e';
    *o++ = d < 0 ? '-' : '+';
    const int e = d < 0 ? -d : d;
    if (e >= 100) *o++ = char('0' + e / 100);
    *o++ = char('0' + e / 10 % 10);
    *o++ = char('0' + e % 10);
    return o;
}
} // namespace

char* format_float(char* out, float v)
{
    const auto bits = std::bit_cast<std::uint32_t>(v);
    const int biased = int((bits >> 23) & 0xff);
    // The exact path covers 2^-33 <= |v| < 2^24 (v = m 2^-s, 1 <= s <= 57);
    // zero, denormals, large values, inf and NaN go to snprintf.
    if (biased < 127 - 33 || biased >= 127 + 23) return format_float_slow(out, v);
    const std::uint32_t m = (bits & 0x7fffffu) | 0x800000u;
    const int s = 150 - biased;
    int d = ((biased - 127) * 78913) >> 18; // floor(log10 2^(biased - 127)): d or d + 1 is |v|'s
    std::uint64_t q = 0;
    for (int tries = 0; tries < 3; ++tries) {
        q = scaled_round(m, s, 8 - d);
        if (q >= 1000000000u)
            ++d;
        else if (q < 100000000u)
            --d;
        else
            break;
    }
    if (q >= 1000000000u || q < 100000000u || 8 - d > 19) return format_float_slow(out, v);
    if (bits >> 31) *out++ = '-';
    return layout_g(out, q, d);
}

void format_rows(const float* values, std::size_t rows, std::size_t width, std::string& out)
{
    auto format = [&](std::size_t begin, std::size_t end, std::string& to) {
        const std::size_t start = to.size();
        to.resize(start + (end - begin) * width * 16); // "-1.23456789e-10 " is 16 bytes
        char* o = to.data() + start;
        for (std::size_t r = begin; r < end; ++r) {
            for (std::size_t c = 0; c < width; ++c) {
                o = format_float(o, values[r * width + c]);
                *o++ = c + 1 < width ? ' ' : '\n';
            }
        }
        to.resize(std::size_t(o - to.data()));
    };
    if (rows < 8192) {
        format(0, rows, out);
        return;
    }
    // Kept between calls: fresh pages cost more than the formatting. (By
    // pointer: in the worker, the name would be the worker's own copy.)
    thread_local std::string kept;
    std::string* second = &kept;
    second->clear();
    run_two([&] { format(0, rows / 2, out); }, [&format, rows, second] { format(rows / 2, rows, *second); });
    out += *second;
}

std::string format_floats(const float* values, std::size_t count)
{
    std::string s;
    char buf[32];
    for (std::size_t i = 0; i < count; ++i) {
        if (i) s += ' ';
        s.append(buf, std::size_t(format_float(buf, values[i]) - buf));
    }
    return s;
}

} // namespace onb::io
