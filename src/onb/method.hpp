// method.hpp — the methods by name and id, and one call that runs any of them.
// The ids are the ONB_METHOD_* values of onb.glsl, passed to the kernels as a
// specialization constant.
#pragma once

#include <array>
#include <optional>
#include <string_view>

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
};

inline constexpr std::array<Method, 7> all_methods = {
    Method::branchless,  Method::revised, Method::frisvad,    Method::hughes_moller,
    Method::frisvad_max, Method::stark,   Method::continuous,
};

// The paper's Table 1 rows.
inline constexpr std::array<Method, 4> paper_methods = {Method::hughes_moller, Method::frisvad, Method::revised,
                                                        Method::branchless};

// Command-line name: "branchless", "hughes-moller", ...
constexpr std::string_view name(Method m)
{
    switch (m) {
    case Method::branchless: return "branchless";
    case Method::revised: return "revised";
    case Method::frisvad: return "frisvad";
    case Method::hughes_moller: return "hughes-moller";
    case Method::frisvad_max: return "frisvad-max";
    case Method::stark: return "stark";
    case Method::continuous: return "continuous";
    }
    return "?";
}

inline std::optional<Method> parse_method(std::string_view s)
{
    for (Method m : all_methods)
        if (name(m) == s) return m;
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
    switch (m) {
    case Method::branchless: branchless(n, r.b1, r.b2); break;
    case Method::revised: revised(n, r.b1, r.b2); break;
    case Method::frisvad: frisvad(n, r.b1, r.b2); break;
    case Method::hughes_moller: hughes_moller(n, r.b1, r.b2); break;
    case Method::frisvad_max: frisvad_max(n, r.b1, r.b2); break;
    case Method::stark: stark(n, r.b1, r.b2); break;
    case Method::continuous: continuous(n, r.b1, r.b2); break;
    }
    return r;
}

} // namespace onb
