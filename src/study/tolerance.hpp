// tolerance.hpp — how far a conforming Vulkan driver's frame may be from the
// CPU reference's. docs/tolerance.md has the derivation.
#pragma once

#include <array>

#include "onb/method.hpp"

namespace onb {

// Unit roundoff of float.
inline constexpr double float_u = 0x1p-24;
// Multiples of u allowed per unit of magnitude: 2.5 ULP division (5u) or
// 2 ULP inversesqrt (4u) on the device against 1u on the reference, a dropped
// rounding per contracted multiply-add and a rounding per later operation on
// each side. See docs/tolerance.md.
inline constexpr double tolerance_factor = 16.0;

// The magnitude of each component's expression (b1x b1y b1z b2x b2y b2z):
// the same formula evaluated in double with every operand made positive.
// A component that is an exact copy or negation of an input has magnitude 0.
std::array<double, 6> component_magnitude(Method m, const vec3<float>& n, const Basis<float>& reference);

// The largest |device - reference| per component that Vulkan's precision
// rules allow: tolerance_factor * u * magnitude.
std::array<double, 6> vulkan_tolerance(Method m, const vec3<float>& n, const Basis<float>& reference);

} // namespace onb
