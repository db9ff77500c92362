// The methods' record (src/onb/method.hpp): the table is in id order, its
// names parse back, the paper's rows keep Table 1's order, and compute()
// runs each row's own formula in float and in double.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "onb/method.hpp"

namespace onb {
namespace {

TEST(MethodTable, IsInIdOrderAndEveryNameParsesBack)
{
    std::set<std::string_view> names;
    for (std::size_t i = 0; i < method_table.size(); ++i) {
        EXPECT_EQ(int(method_table[i].method), int(i)) << method_table[i].name;
        EXPECT_EQ(parse_method(method_table[i].name), method_table[i].method);
        EXPECT_TRUE(names.insert(method_table[i].name).second) << "twice: " << method_table[i].name;
        EXPECT_EQ(&info(method_table[i].method), &method_table[i]);
    }
    EXPECT_EQ(all_methods.size(), method_table.size());
    EXPECT_FALSE(parse_method("hughes_moller")); // the CLI's names use '-'
}

TEST(MethodTable, ThePaperRowsAreTable1sInItsOrder)
{
    const std::array<Method, 4> table1 = {Method::hughes_moller, Method::frisvad, Method::revised, Method::branchless};
    EXPECT_EQ(paper_methods, table1);
}

TEST(MethodTable, EachRowComputesItsOwnFormula)
{
    // float and double run one formula; no two rows share one (a pasted row).
    const vec3<double> nd = glm::normalize(vec3<double>(0.3, -0.5, -0.8));
    const vec3<float> nf(nd);
    for (const MethodInfo& i : method_table) {
        const Basis<float> f = compute(i.method, nf);
        const Basis<double> d = compute(i.method, nd);
        EXPECT_LT(glm::length(vec3<double>(f.b1) - d.b1) + glm::length(vec3<double>(f.b2) - d.b2), 1e-6) << i.name;
        for (const MethodInfo& j : method_table) {
            if (&j == &i) continue;
            EXPECT_TRUE(i.f32 != j.f32 && i.f64 != j.f64) << i.name << " and " << j.name;
        }
    }
    // Where the formulas part: the frame Frisvad fixes at the south pole.
    const Basis<float> pole = compute(Method::frisvad, vec3<float>(0, 0, -1));
    EXPECT_EQ(pole.b1, vec3<float>(0, -1, 0));
    EXPECT_EQ(pole.b2, vec3<float>(-1, 0, 0));
}

TEST(MethodTable, ChartsGetAColourAndMarkerForEach)
{
    std::set<std::string_view> colours;
    for (const MethodInfo& i : method_table) {
        EXPECT_EQ(i.colour.size(), 7u) << i.name;
        EXPECT_FALSE(i.marker.empty()) << i.name;
        EXPECT_TRUE(colours.insert(i.colour).second) << i.name << " shares its colour";
        // An exact form is held to the bits, so its count is 0; every other has one.
        EXPECT_EQ(i.tolerance_count == 0, i.exact_form) << i.name;
    }
}

} // namespace
} // namespace onb
