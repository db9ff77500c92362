// onb_stab_arith.comp — single-precision arithmetic on pairs (a, b), for the
// stability reports: Figure 2's 1/(1 + z) (a = 1, b = z) and the probes of how
// the driver treats denormal operands and results. Both operands come from a
// buffer at run time, so no compiler can fold a * 1.0 away.
// Output per pair: a * b, a + b, a / b, 1 / (a + b), a copied through a float
// register, as raw bits.
#version 450

layout(local_size_x_id = 0) in;

layout(std430, set = 0, binding = 0) readonly buffer Pairs { float pairs[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Results { uint results[]; };

layout(push_constant) uniform Range {
    uint count;
} range;

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    float a = pairs[2 * i];
    float b = pairs[2 * i + 1];
    uint o = 5 * i;
    results[o + 0] = floatBitsToUint(a * b);
    results[o + 1] = floatBitsToUint(a + b);
    results[o + 2] = floatBitsToUint(a / b);
    results[o + 3] = floatBitsToUint(1.0 / (a + b));
    results[o + 4] = floatBitsToUint(a);
}
