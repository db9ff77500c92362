// exact_proof — the CPU proof behind onb_branchless_exact (issue 36): for
// every divisor d = sign + z that branchless can form (|d| in [1, 2]: every
// float there, both signs) and for every float a conforming Vulkan division
// may return as -1 / d (each within 2.5 ULP of the exact quotient), the
// correction onb::exact::quotient gives the correctly rounded quotient, the
// one IEEE division (SSE divss here) gives. The same code as the C++ twin,
// which the device's kernels follow operation for operation.
//
// It also runs the plant: the correction without its last step must fail.
// Exit 0 and one line with the number of (divisor, seed) pairs, else 1.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "onb/onb.hpp"

namespace {

struct Tally {
    std::uint64_t pairs = 0, wrong = 0, dropped_wrong = 0;
    float first_d = 0, first_seed = 0;
};

float from_bits(std::uint32_t u)
{
    return std::bit_cast<float>(u);
}

// ULP of the exact value x (|x| normal): 2^(exponent - 23).
double ulp(double x)
{
    return std::ldexp(1.0, std::ilogb(x) - 23);
}

void prove(float d, Tally& t)
{
    const float want = -1.0f / d;          // correctly rounded (IEEE)
    const double exact = -1.0 / double(d); // within 2^-53 relative; see below
    const std::uint32_t w = std::bit_cast<std::uint32_t>(want);
    for (int k = -3; k <= 3; ++k) {
        const float seed = from_bits(w + std::uint32_t(k));
        // No quotient of floats lies within 2^-25 ULP of a multiple of half
        // an ULP, so double's error cannot move a seed across 2.5 ULP.
        if (std::fabs(double(seed) - exact) > 2.5 * ulp(exact)) continue;
        ++t.pairs;
        const float got = onb::exact::quotient(-1.0f, d, seed, -seed);
        if (std::bit_cast<std::uint32_t>(got) != w && t.wrong++ == 0) t.first_d = d, t.first_seed = seed;
        const float dropped = onb::exact::quotient<1>(-1.0f, d, seed, -seed);
        t.dropped_wrong += std::bit_cast<std::uint32_t>(dropped) != w;
    }
}

} // namespace

int main()
{
    Tally t;
    std::uint64_t divisors = 0;
    for (std::uint32_t u = std::bit_cast<std::uint32_t>(1.0f); u <= std::bit_cast<std::uint32_t>(2.0f); ++u) {
        prove(from_bits(u), t);
        prove(-from_bits(u), t);
        divisors += 2;
    }
    std::printf("exact_proof: %llu divisors, %llu (divisor, seed) pairs within 2.5 ULP: %llu wrong; "
                "the plant without the last step: %llu wrong\n",
                (unsigned long long)divisors, (unsigned long long)t.pairs, (unsigned long long)t.wrong,
                (unsigned long long)t.dropped_wrong);
    if (t.wrong) std::printf("first wrong: d = %a, seed = %a\n", double(t.first_d), double(t.first_seed));
    const bool ok = t.wrong == 0 && t.dropped_wrong > 0 && divisors == 2 * ((1u << 23) + 1);
    return ok ? 0 : 1;
}
