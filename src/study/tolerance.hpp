// tolerance.hpp — how far a conforming Vulkan driver's frame may be from the
// CPU reference's. docs/tolerance.md has the derivation.
#pragma once

#include <array>

#include "onb/method.hpp"

namespace onb::study {

// Unit roundoff of float.
inline constexpr double float_u = 0x1p-24;
// The first-order error count of `m`'s formula on a conforming device: the
// supremum over the unit sphere of |device - exact| per component in units
// of u times its magnitude, with the device rounding every operation either
// way (Vulkan's implementation-defined rounding mode), dividing within 2.5
// ULP, inversesqrt within 2 ULP, contracting or not, each error taken from
// the binade of the operation's result. See docs/tolerance.md.
double derived_count(Method m);
// Multiples of u allowed per unit of magnitude off the exact frame: the
// count plus a margin for the second-order terms it leaves out (below 1e-4 u).
double tolerance_factor(Method m);

// The magnitude of each component's expression (b1x b1y b1z b2x b2y b2z):
// the same formula evaluated in double with every operand made positive.
// A component that is an exact copy or negation of an input has magnitude 0.
std::array<double, 6> component_magnitude(Method m, const vec3<float>& n, const Basis<float>& reference);

// The frame of `n` evaluated in double along the float formula's own
// branches (continuous picks its diagonal formula by the float squares):
// the exact frame to about 2^-48 of each component's magnitude.
Basis<double> exact_frame(Method m, const vec3<float>& n);

// The largest |device - reference| per component that Vulkan's precision
// rules allow: tolerance_factor(m) * u * magnitude off the exact frame, plus
// the reference's own distance from it, |reference - exact_frame|.
std::array<double, 6> vulkan_tolerance(Method m, const vec3<float>& n, const Basis<float>& reference);

} // namespace onb::study
