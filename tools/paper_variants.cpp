// paper_variants — why our Table 1 differs from the paper's: the same methods
// on the CPU over inputs made several ways, with and without fused
// multiply-adds, scored with footnote 1. Prints a markdown table.
//   build/paper_variants [samples]   (default 1e7)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "onb/metrics.hpp"
#include "onb/method.hpp"
#include "vectors/random.hpp"

using namespace onb;
using V = vec3<float>;

namespace {

// Listing 3 and Hughes-Moller with every multiply-add contracted, as a
// compiler allowed to fuse (icc's default -fp-model fast, or -ffp-contract=fast
// with FMA hardware) may emit them.
void branchless_fma(const V& n, V& b1, V& b2)
{
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    b1 = V(std::fma(sign * n.x * n.x, a, 1.0f), sign * b, -sign * n.x);
    b2 = V(b, std::fma(n.y * n.y, a, sign), -n.y);
}

void frisvad_fma(const V& n, V& b1, V& b2)
{
    if (n.z < -0.9999999f) {
        b1 = V(0, -1, 0);
        b2 = V(-1, 0, 0);
        return;
    }
    const float a = 1.0f / (1.0f + n.z);
    const float b = -n.x * n.y * a;
    b1 = V(std::fma(-n.x * n.x, a, 1.0f), b, -n.x);
    b2 = V(b, std::fma(-n.y * n.y, a, 1.0f), -n.y);
}

void hughes_moller_fma(const V& n, V& b1, V& b2)
{
    b2 = std::abs(n.x) > std::abs(n.z) ? V(-n.y, n.x, 0) : V(0, -n.z, n.y);
    b2 *= 1.0f / std::sqrt(std::fma(b2.x, b2.x, std::fma(b2.y, b2.y, b2.z * b2.z)));
    b1 = V(std::fma(b2.y, n.z, -(b2.z * n.y)), std::fma(b2.z, n.x, -(b2.x * n.z)), std::fma(b2.x, n.y, -(b2.y * n.x)));
}

struct Input {
    const char* name;
    V (*make)(std::uint64_t);
};

V double_rounded(std::uint64_t i)
{
    return generate(Generator::double_rounded, 1, i);
}
V float_angles(std::uint64_t i)
{
    return generate(Generator::float_angles, 1, i);
}
V gaussian(std::uint64_t i)
{
    return generate(Generator::gaussian, 1, i);
}
// The double direction rounded, then normalised again in float (a common
// "make sure it is unit" step): |n| - 1 grows.
V renormalised(std::uint64_t i)
{
    const V n = double_rounded(i);
    return n * (1.0f / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z));
}
// z and phi uniform in float with libm's sinf/cosf (what a C++ test loop
// would write), rather than our polynomial twins.
V float_angles_libm(std::uint64_t i)
{
    const glm::uvec4 r = draw(1, i, 0, 0x616e67u);
    const float z = 1.0f - 2.0f * unit_float(r.x);
    const float phi = 6.28318531f * unit_float(r.y);
    const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {rho * std::cos(phi), rho * std::sin(phi), z};
}

} // namespace

int main(int argc, char** argv)
{
    const std::uint64_t samples = argc > 1 ? std::uint64_t(std::atof(argv[1])) : 10000000;
    const Input inputs[] = {{"double, rounded", double_rounded},
                            {"double, rounded, renormalised in float", renormalised},
                            {"float z and phi (polynomial trig)", float_angles},
                            {"float z and phi (libm trig)", float_angles_libm},
                            {"normalised float Gaussian", gaussian}};
    struct Variant {
        const char* name;
        void (*f)(const V&, V&, V&);
    };
    const Variant variants[] = {{"hughes-moller", hughes_moller<float>},
                                {"hughes-moller, fma", hughes_moller_fma},
                                {"frisvad", frisvad<float>},
                                {"frisvad, fma", frisvad_fma},
                                {"branchless", branchless<float>},
                                {"branchless, fma", branchless_fma}};
    std::printf("%llu samples per row, seed 1, CPU (footnote 1 in double)\n\n",
                static_cast<unsigned long long>(samples));
    std::printf("| input | method | RMS | largest | mean \\|n\\|-1 (abs) |\n|---|---|---|---|---|\n");
    for (const auto& in : inputs) {
        std::vector<V> normals(samples);
        double norm_dev = 0;
        for (std::uint64_t i = 0; i < samples; ++i) {
            normals[i] = in.make(i);
            norm_dev += std::abs(glm::length(vec3<double>(normals[i])) - 1.0);
        }
        for (const auto& v : variants) {
            ErrorStats s;
            for (const auto& n : normals) {
                V b1, b2;
                v.f(n, b1, b2);
                s.add(n, b1, b2);
            }
            std::printf("| %s | %s | %.3e | %.3e | %.2e |\n", in.name, v.name, s.rms(), s.max_error,
                        norm_dev / double(samples));
        }
    }
    return 0;
}
