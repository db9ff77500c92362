// sets.hpp — the test-vector sets: lists of normals, deterministic from a
// seed (the generators are in random.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace onb {

using Normals = std::vector<glm::vec3>;

struct VectorSet {
    std::string name;
    std::string description;
    Normals normals;
};

// Directions uniform on the sphere, drawn in double and rounded to float:
// `count` of them from the `first`-th on (the counter-based generator makes
// any slice of the sequence alone, so a long set streams in chunks).
Normals uniform_set(std::size_t count, std::uint32_t seed, std::size_t first = 0);
// The paper's two Frisvad failures (Section 2), as printed there.
Normals paper_set();
// Every float z from -1 upward over `steps` ulps (z = -1 + k 2^-24), each at
// `azimuths` angles (shifted per step); x, y from double, rounded.
Normals south_pole_sweep(std::size_t steps = 4096, std::size_t azimuths = 8);
// The paper's Figure 1 disc: an exact float grid of x, y in [-1, 1] with
// x^2 + y^2 <= 1, z = -sqrt(1 - x^2 - y^2) rounded from double. Row-major,
// `side` points a side (points outside the disc left out).
Normals disc_grid(std::size_t side = 256);
// The six unit axes with every combination of signed zeros in the other two
// components (24 vectors).
Normals axes_set();
// A band |z| <= 1e-3 around the equator (with z = +-0 and +-1e-30), at 64
// azimuths each.
Normals equator_band();

// The built-in sets of `onb check`, `uniform_count` uniform directions first.
std::vector<VectorSet> builtin_sets(std::size_t uniform_count, std::uint32_t seed);
// The same without the uniform set: the sets whose size is fixed.
std::vector<VectorSet> fixed_builtin_sets();
// The uniform set's name and description in builtin_sets().
inline constexpr const char* uniform_set_name = "uniform";
inline constexpr const char* uniform_set_description = "directions uniform on the sphere (double, rounded)";

} // namespace onb
