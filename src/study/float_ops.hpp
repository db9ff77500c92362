// float_ops.hpp — five single-precision operations (a*b, a+b, a/b, 1/(a+b), a)
// per pair of operands on the device (shaders/kernels/onb_stab_arith.comp) and
// on the CPU: the probes behind Figure 2 and the denormal report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "gpu/device.hpp"

namespace onb::study {

struct FloatOps {
    float product, sum, quotient, reciprocal_of_sum, copy; // a*b, a+b, a/b, 1/(a+b), a
};
// One result per (a, b) pair, computed on the device.
std::vector<FloatOps> float_ops_on_device(gpu::Device& device, const std::vector<std::pair<float, float>>& pairs);
// The same on the CPU (no flush-to-zero: x86-64's default MXCSR).
std::vector<FloatOps> float_ops_on_cpu(const std::vector<std::pair<float, float>>& pairs);
// Every field bit for bit.
inline bool same_bits(const FloatOps& a, const FloatOps& b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace onb::study
