#include "vectors/sets.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "vectors/random.hpp"

namespace onb {

Normals uniform_set(std::size_t count, std::uint32_t seed, std::size_t first)
{
    Normals out(count);
    for (std::size_t i = 0; i < count; ++i) out[i] = generate(Generator::double_rounded, seed, first + i);
    return out;
}

Normals paper_set()
{
    return {
        {0.00038527316f, 0.00038460016f, -0.99999988079f},
        {-0.00019813581f, -0.00008946839f, -0.99999988079f},
    };
}

namespace {
// (r cos phi, r sin phi, z) with r from z in double, rounded to float; z is
// kept exactly as given.
glm::vec3 on_circle(float z, double phi)
{
    const double r = std::sqrt(std::max(0.0, 1.0 - double(z) * double(z)));
    return {float(r * std::cos(phi)), float(r * std::sin(phi)), z};
}
} // namespace

Normals south_pole_sweep(std::size_t steps, std::size_t azimuths)
{
    Normals out;
    out.reserve(steps * azimuths);
    constexpr double golden = 0.6180339887498949;
    for (std::size_t k = 0; k < steps; ++k) {
        const float z = float(-1.0 + double(k) * 0x1p-24);
        const double shift = std::fmod(double(k) * golden, 1.0);
        for (std::size_t j = 0; j < azimuths; ++j)
            out.push_back(on_circle(z, 2.0 * std::numbers::pi * (double(j) + shift) / double(azimuths)));
    }
    return out;
}

Normals disc_grid(std::size_t side)
{
    Normals out;
    for (std::size_t i = 0; i < side; ++i) {
        for (std::size_t j = 0; j < side; ++j) {
            const float x = float(2.0 * (double(j) + 0.5) / double(side) - 1.0);
            const float y = float(1.0 - 2.0 * (double(i) + 0.5) / double(side));
            const double rho2 = double(x) * x + double(y) * y;
            if (rho2 <= 1.0) out.push_back({x, y, float(-std::sqrt(1.0 - rho2))});
        }
    }
    return out;
}

Normals axes_set()
{
    Normals out;
    for (int axis = 0; axis < 3; ++axis)
        for (float one : {1.0f, -1.0f})
            for (float z1 : {0.0f, -0.0f})
                for (float z2 : {0.0f, -0.0f}) {
                    glm::vec3 v;
                    v[axis] = one;
                    v[(axis + 1) % 3] = z1;
                    v[(axis + 2) % 3] = z2;
                    out.push_back(v);
                }
    return out;
}

Normals equator_band()
{
    std::vector<float> zs = {0.0f, -0.0f, 1e-30f, -1e-30f};
    for (int k = 1; k <= 100; ++k) {
        zs.push_back(float(k) * 1e-5f);
        zs.push_back(-float(k) * 1e-5f);
    }
    Normals out;
    for (float z : zs)
        for (int j = 0; j < 64; ++j) out.push_back(on_circle(z, 2.0 * std::numbers::pi * j / 64.0));
    return out;
}

std::vector<VectorSet> builtin_sets(std::size_t uniform_count, std::uint32_t seed)
{
    std::vector<VectorSet> sets{{uniform_set_name, uniform_set_description, uniform_set(uniform_count, seed)}};
    for (auto& s : fixed_builtin_sets()) sets.push_back(std::move(s));
    return sets;
}

std::vector<VectorSet> fixed_builtin_sets()
{
    return {
        {"paper", "the paper's two Frisvad failures", paper_set()},
        {"south-pole", "every float z over 4096 ulps above -1, 8 azimuths", south_pole_sweep()},
        {"disc", "Figure 1 disc grid, z = -sqrt(1 - x^2 - y^2), 256^2", disc_grid()},
        {"axes", "the six axes with every signed-zero combination", axes_set()},
        {"equator", "band |z| <= 1e-3 with +-0 and +-1e-30, 64 azimuths", equator_band()},
    };
}

} // namespace onb
