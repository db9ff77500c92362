// method.hpp — one record per method: its id, names, the facts the studies and
// charts need, and the C++ twin that computes it. Everything that lists the
// methods (the CLI, the studies, `onb methods --json` for the charts and the
// docs) reads this table, so a new method is its formula in each language, its
// twin in onb.hpp and one row here. The ids are the ONB_METHOD_* values of the
// shader includes, passed to the kernels as a specialization constant.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

#include "onb/onb.hpp"

namespace onb {

enum class Method : int {
    branchless = 0,
    revised = 1,
    frisvad = 2,
    hughes_moller = 3,
    frisvad_max = 4,
    stark = 5,
    continuous = 6,
    branchless_exact = 7,
};

// Where a method's frame field is singular or jumps (the seams study).
enum class Singularity {
    none_equator_seam,  // smooth on each hemisphere, jumps at z = 0
    south_pole,         // one singular point at -z
    planes_x_eq_z,      // jumps where |x| = |z|
    smallest_component, // jumps where the two smallest |components| tie
};

template <typename T>
using Formula = void (*)(const vec3<T>& n, vec3<T>& b1, vec3<T>& b2);

struct MethodInfo {
    Method method;
    std::string_view name;           // the command line's: "hughes-moller"
    std::string_view label;          // the charts'
    std::string_view colour, marker; // matplotlib's
    int paper_row;                   // 1-based row of the paper's Table 1; 0: not in it
    Singularity singularity;
    // The float32 operations a component's magnitude is within, times u, on an
    // inexact conforming driver (docs/tolerance.md derives each), and where.
    double tolerance_count;
    std::string_view tolerance_where;
    // An exact form: its bits are the twin's on every conforming driver that
    // rounds to nearest, so every check holds it to them (no tolerance).
    bool exact_form;
    Formula<float> f32;
    Formula<double> f64;

    template <typename T>
    Formula<T> formula() const
    {
        if constexpr (sizeof(T) == sizeof(float))
            return f32;
        else
            return f64;
    }
};

// In id order (a test keeps it so).
inline constexpr std::array method_table = {
    MethodInfo{Method::branchless, "branchless", "Branchless (Duff et al., Listing 3)", "#000000", "o", 4,
               Singularity::none_equator_seam, 9.5, "the product x y a next to the poles", false, &branchless<float>,
               &branchless<double>},
    MethodInfo{Method::revised, "revised", "Revised (Listing 2)", "#2ca02c", "D", 3, Singularity::none_equator_seam,
               9.5, "the product x y a next to the poles", false, &revised<float>, &revised<double>},
    MethodInfo{Method::frisvad, "frisvad", "Frisvad 2012", "#d62728", "v", 2, Singularity::south_pole, 10,
               "the product x y a, 1 + z just below 1", false, &frisvad<float>, &frisvad<double>},
    MethodInfo{Method::hughes_moller, "hughes-moller", "Hughes-Möller 1999", "#1f77b4", "s", 1,
               Singularity::planes_x_eq_z, 4 + 4 * 1.4142135623730951,
               "the same-sign two-term cross-product component next to |x| = |z| with y tiny", false,
               &hughes_moller<float>, &hughes_moller<double>},
    MethodInfo{Method::frisvad_max, "frisvad-max", "Frisvad, Max's threshold", "#ff7f0e", "^", 0,
               Singularity::south_pole, 10, "the product x y a, 1 + z just below 1", false, &frisvad_max<float>,
               &frisvad_max<double>},
    MethodInfo{Method::stark, "stark", "Stark 2009", "#9467bd", "P", 0, Singularity::smallest_component,
               8 + 1.4142135623730951, "the same-sign two-term cross-product component next to a coordinate plane",
               false, &stark<float>, &stark<double>},
    MethodInfo{Method::continuous, "continuous", "Continuous (onb)", "#17becf", "X", 0, Singularity::south_pole, 16,
               "z - t a in the south, next to the equator", false, &continuous<float>, &continuous<double>},
    MethodInfo{Method::branchless_exact, "branchless-exact", "Branchless, exact quotient (onb)", "#8c564b", "*", 0,
               Singularity::none_equator_seam, 0, "none: held to the reference's bits on every driver", true,
               &branchless_exact<float>, &branchless_exact<double>},
};

constexpr const MethodInfo& info(Method m)
{
    for (const MethodInfo& i : method_table)
        if (i.method == m) return i;
    return method_table[0]; // unreachable for a Method of the table
}

namespace detail {
template <std::size_t N>
constexpr std::array<Method, N> paper_rows()
{
    std::array<Method, N> r{};
    for (const MethodInfo& i : method_table)
        if (i.paper_row > 0) r[std::size_t(i.paper_row - 1)] = i.method;
    return r;
}
constexpr std::size_t paper_count()
{
    std::size_t k = 0;
    for (const MethodInfo& i : method_table) k += i.paper_row > 0;
    return k;
}
template <std::size_t... I>
constexpr std::array<Method, sizeof...(I)> all_rows(std::index_sequence<I...>)
{
    return {method_table[I].method...};
}
} // namespace detail

inline constexpr auto all_methods = detail::all_rows(std::make_index_sequence<method_table.size()>{});
inline constexpr auto paper_methods = detail::paper_rows<detail::paper_count()>();

// Command-line name: "branchless", "hughes-moller", ...
constexpr std::string_view name(Method m)
{
    return info(m).name;
}

inline std::optional<Method> parse_method(std::string_view s)
{
    for (const MethodInfo& i : method_table)
        if (i.name == s) return i.method;
    return std::nullopt;
}

template <typename T>
struct Basis {
    vec3<T> b1, b2;
};

template <typename T>
Basis<T> compute(Method m, const vec3<T>& n)
{
    Basis<T> r;
    info(m).formula<T>()(n, r.b1, r.b2);
    return r;
}

} // namespace onb
