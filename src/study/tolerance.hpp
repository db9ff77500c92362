// tolerance.hpp — how far a conforming Vulkan driver's frame may be from the
// CPU reference's. docs/tolerance.md has the derivation.
#pragma once

#include <array>

#include "onb/method.hpp"

namespace onb::study {

// Unit roundoff of float.
inline constexpr double float_u = 0x1p-24;
// The first-order error count of `m`'s formula: the largest
// |device - reference| of a component in units of u times its magnitude,
// with the device rounding every operation either way (Vulkan's
// implementation-defined rounding mode), dividing within 2.5 ULP,
// inversesqrt within 2 ULP, contracting or not, and the reference rounding
// to nearest. See docs/tolerance.md.
double derived_count(Method m);
// Multiples of u allowed per unit of magnitude: the count plus one u for the
// second-order terms it leaves out (they are below 1e-5 u).
double tolerance_factor(Method m);

// The magnitude of each component's expression (b1x b1y b1z b2x b2y b2z):
// the same formula evaluated in double with every operand made positive.
// A component that is an exact copy or negation of an input has magnitude 0.
std::array<double, 6> component_magnitude(Method m, const vec3<float>& n, const Basis<float>& reference);

// The largest |device - reference| per component that Vulkan's precision
// rules allow: tolerance_factor(m) * u * magnitude.
std::array<double, 6> vulkan_tolerance(Method m, const vec3<float>& n, const Basis<float>& reference);

} // namespace onb::study
