// onb.glsl — orthonormal bases (tangent frames) from one unit vector.
//
// Include it from any shader stage:
//     #extension GL_GOOGLE_include_directive : require
//     #include "onb.glsl"
// and compile with `glslangValidator -V -I<folder of this file> ...`.
//
// Contract shared by every onb_* method (and by the C++ twins in src/onb/onb.hpp):
//   * For a unit input n the result (b1, b2, n) is a right-handed orthonormal
//     frame: cross(b1, b2) = n, cross(b2, n) = b1, cross(n, b1) = b2.
//   * The formulas follow their sources operation for operation, so a driver
//     with correctly rounded division that does not fuse multiply-adds
//     (lavapipe) gives the same bits as the C++ reference built with
//     -ffp-contract=off.
//   * Signed zero: onb_branchless takes its hemisphere from the sign bit of
//     n.z (a true copysign, as in the paper's Listing 3, pbrt-v4, Mitsuba 3 and
//     glam): n.z = -0.0 is treated as the southern hemisphere. onb_revised keeps
//     Listing 2's comparison `n.z < 0.0`, which sends -0.0 north. Both give
//     valid frames at +-0, but not the same one at -0.
//   * Non-unit input is not normalised: the frame is then only approximately
//     orthogonal (error grows with | |n| - 1 |). No method returns a
//     non-finite frame for a finite unit input (denormal components included,
//     flushed or not). NaN and infinite inputs: see each method, and
//     docs/bad-inputs.md for the measured table.
//
// Errors quoted below are the footnote-1 metric of Duff et al. 2017 (RMS of the
// six deviations |n|-1, |b1|-1, |b2|-1, n.b1, n.b2, b1.b2), measured by
// `onb accuracy` over 10^9 random unit vectors drawn in double and rounded
// (README.md has all generators and how they were made).

#ifndef ONB_GLSL
#define ONB_GLSL

// The version of onb these functions belong to, equal to the CMake project's
// (tests/parity_test.py): a major version changes only where a stable function
// (docs/api.md, "What is stable") changes its name, arguments or results.
#define ONB_VERSION_MAJOR 0
#define ONB_VERSION_MINOR 1
#define ONB_VERSION_PATCH 0

// Every float operation of every function here is `precise` (SPIR-V
// NoContraction): no compiler may fuse a * b + c into an fma, and no
// compiler or driver may reorder or otherwise rearrange the operations, so
// the operation order written here is the one every conforming device runs
// (tests/spirv_expressions.py proves it on the SPIR-V of every compiler we
// ship for). Define ONB_ALLOW_CONTRACTION before the include to give that up
// for the compiler's fmas (docs/api.md: what it costs and what it breaks).
#ifndef ONB_PRECISE
#ifdef ONB_ALLOW_CONTRACTION
#define ONB_PRECISE
#else
#define ONB_PRECISE precise
#endif
#endif

// Method ids shared with the host (src/onb/method.hpp) for kernels that pick a
// method by specialization constant.
#define ONB_METHOD_BRANCHLESS    0
#define ONB_METHOD_REVISED       1
#define ONB_METHOD_FRISVAD       2
#define ONB_METHOD_HUGHES_MOLLER 3
#define ONB_METHOD_FRISVAD_MAX   4
#define ONB_METHOD_STARK         5
#define ONB_METHOD_CONTINUOUS    6
#define ONB_METHOD_BRANCHLESS_EXACT 7

// The exact forms' seed: the device's quotient, which they then correct. A
// shader may define it before the include (a test plants the worst quotient
// a conforming driver may return: tests/exact_seed_body.glsl).
#ifndef ONB_EXACT_SEED
#define ONB_EXACT_SEED(p, q) ((p) / (q))
#endif

// copysign(1.0, x): +1.0 or -1.0 with the sign bit of x, so -0.0 gives -1.0.
// GLSL has no copysign and sign(0.0) is 0.0, which would divide by zero below.
// Cost: one AND and one OR.
float onb_copysign_one(float x)
{
    return uintBitsToFloat((floatBitsToUint(x) & 0x80000000u) | 0x3f800000u);
}

// Duff et al. 2017, "Building an Orthonormal Basis, Revisited", Listing 3.
// The default. Cost: 1 division, ~10 mul/add, no branch.
// Precision: 1.9e-8 RMS, 9.6e-8 largest error over random unit vectors;
// uniformly good up to and at both poles.
// Fails: nowhere for unit input, but the frame jumps across the equator
// (n.z changes sign): at n = (cos p, sin p, 0) b1 turns by 180 deg - 2p, so
// anything differentiated across z = 0 (bump mapping by finite differences)
// sees a seam. Use onb_continuous there. Elsewhere it turns at most sqrt(2)
// radians per radian n moves. Bad input: zero gives the frame of +z (of -z
// for z = -0); z = +-inf gives a finite frame that is not orthonormal; NaN in
// x or y leaves some components finite; non-unit n stays right-handed.
void onb_branchless(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    ONB_PRECISE float sign = onb_copysign_one(n.z);
    ONB_PRECISE float a = -1.0 / (sign + n.z);
    ONB_PRECISE float b = n.x * n.y * a;
    b1 = vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    b2 = vec3(b, sign + n.y * n.y * a, -n.y);
}

// Duff et al. 2017, Listing 2: Frisvad's formula, mirrored for n.z < 0 by a
// branch. Same frames and precision as onb_branchless except at n.z = -0.0
// (this one goes north, see the contract above). Cost: as branchless plus a
// branch, which diverges on GPUs when neighbouring lanes straddle the equator.
// Fails: same equator seam as onb_branchless; bad input as branchless.
void onb_revised(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    if (n.z < 0.0) {
        ONB_PRECISE float a = 1.0 / (1.0 - n.z);
        ONB_PRECISE float b = n.x * n.y * a;
        b1 = vec3(1.0 - n.x * n.x * a, -b, n.x);
        b2 = vec3(b, n.y * n.y * a - 1.0, -n.y);
    } else {
        ONB_PRECISE float a = 1.0 / (1.0 + n.z);
        ONB_PRECISE float b = -n.x * n.y * a;
        b1 = vec3(1.0 - n.x * n.x * a, b, -n.x);
        b2 = vec3(b, 1.0 - n.y * n.y * a, -n.y);
    }
}

// Frisvad's formula with its special case for n.z < threshold; the two
// Frisvad variants below differ only in the threshold.
void onb_frisvad_threshold(vec3 n, float threshold, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    if (n.z < threshold) {
        b1 = vec3(0.0, -1.0, 0.0);
        b2 = vec3(-1.0, 0.0, 0.0);
        return;
    }
    ONB_PRECISE float a = 1.0 / (1.0 + n.z);
    ONB_PRECISE float b = -n.x * n.y * a;
    b1 = vec3(1.0 - n.x * n.x * a, b, -n.x);
    b2 = vec3(b, 1.0 - n.y * n.y * a, -n.y);
}

// Frisvad 2012, "Building an orthonormal basis from a 3D unit vector without
// normalization", as reproduced in Duff et al. 2017, Listing 1.
// Cost: 1 division, ~8 mul/add, one rarely taken branch.
// Precision: 3.6e-5 RMS and 0.27 largest error over random unit vectors:
// excellent for n.z > -0.9, then lost, since 1 + n.z cancels as n.z -> -1
// (the paper's vectors give 0.29 and a left-handed frame just above the
// special case n.z < -0.9999999).
// Continuous everywhere except at n = (0, 0, -1) (no equator seam).
// Bad input: |n| > 1 is catastrophic (error 140 at |n| = 1.1), |n| < 1 gives
// left-handed frames; NaN in x or y below the threshold returns the fixed
// frame, since only z is tested.
void onb_frisvad(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    onb_frisvad_threshold(n, -0.9999999, b1, b2);
}

// Frisvad's formula with Nelson Max's threshold (Max 2017, "Improved accuracy
// when building an orthonormal basis", JCGT 6(1)): the special case is taken
// for n.z < -0.99998796, which bounds the orthogonality error near the pole
// (measured: 4.7e-6 RMS, 2.4e-3 largest; nvpro_core uses this).
// Cost: as onb_frisvad.
// Fails: still far less precise than branchless for n.z near -1, and the
// frame jumps (about 13 degrees) where the threshold switches to the fixed
// frame. Bad input as onb_frisvad.
void onb_frisvad_max(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    onb_frisvad_threshold(n, -0.99998796, b1, b2);
}

// Hughes & Moller 1999, "Building an orthonormal basis from a unit vector",
// in the form of Frisvad's comparison code: b2 is n's perpendicular with the
// smaller of |x|, |z| zeroed, normalised; b1 = cross(b2, n).
// Cost: 1 inversesqrt, a compare, ~15 mul/add: the slowest here on CPUs.
// Precision: 3.0e-8 RMS, 1.2e-7 largest error, everywhere.
// Fails: the frame jumps where |n.x| = |n.z| (two planes through the y axis).
// Bad input: zero, tiny (squared length underflows) or infinite input gives
// NaN; for |n| != 1 b2 is still unit and the frame right-handed.
// inversesqrt is not correctly rounded on most drivers (Vulkan allows 2 ULP),
// so this one is compared with the C++ reference within a derived tolerance.
void onb_hughes_moller(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    if (abs(n.x) > abs(n.z)) {
        b2 = vec3(-n.y, n.x, 0.0);
    } else {
        b2 = vec3(0.0, -n.z, n.y);
    }
    // dot and cross written out (glm's order): one fixed order of + and *.
    ONB_PRECISE float l2 = b2.x * b2.x + b2.y * b2.y + b2.z * b2.z;
    b2 *= inversesqrt(l2);
    b1 = b2.yzx * n.zxy - b2.zxy * n.yzx;
}

// Stark 2009, "Efficient construction of perpendicular vectors without
// branching" (JGT 14(1)); the selection is Falcor's perp_stark.
// b1 = normalize(cross(n, e)) with e the axis of n's smallest |component|
// (ties go to the later axis), b2 = cross(n, b1).
// Cost: 1 inversesqrt, 3 compares, 2 cross products.
// Precision: 3.0e-8 RMS, 1.2e-7 largest error, everywhere.
// Fails: jumps wherever the smallest component changes (where the two
// smallest |components| tie). Bad input as onb_hughes_moller.
void onb_stark(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    ONB_PRECISE vec3 m = abs(n);
    bool x_smallest = m.x < m.y && m.x < m.z;
    bool y_smallest = !x_smallest && m.y < m.z;
    ONB_PRECISE vec3 e = vec3(x_smallest ? 1.0 : 0.0, y_smallest ? 1.0 : 0.0,
                              (x_smallest || y_smallest) ? 0.0 : 1.0);
    ONB_PRECISE vec3 v = n.yzx * e.zxy - n.zxy * e.yzx; // cross(n, e), written out
    ONB_PRECISE float l2 = v.x * v.x + v.y * v.y + v.z * v.z;
    b1 = v * inversesqrt(l2);
    b2 = n.yzx * b1.zxy - n.zxy * b1.yzx;
}

// onb's own continuous frame: Frisvad's field (continuous everywhere but
// n = (0, 0, -1), so no equator seam) computed without its cancellation.
// Frisvad's b1 = (1 + x^2 a, x y a, -x), b2 = (x y a, 1 + y^2 a, -y) with
// a = -1 / (1 + z). North of the equator this is Frisvad's formula, bit for
// bit. South of it, 1 + z is not formed from z (whose rounding is all that
// is left of 1 + z near the pole) but from x and y, which are exact there:
// a = (z - 1) / (x^2 + y^2), equal for unit n. Then the two diagonal
// components sum to 1 + z for any input, so only the one of the smaller
// square is computed as 1 + t a (|t a| <= 1); the other is z - t a, which
// avoids rounding a product near 2. These frames are orthogonal to n for any
// input (b1.n = b2.n = 0 in real arithmetic); their lengths are off by about
// | |n| - 1 |.
// Cost: 1 division, ~25 mul/add/select/compare, no branch: about 1.5x
// branchless's on lavapipe's ALU-bound kernel, the same when streaming.
// Precision: 2.1e-8 RMS, 1.5e-7 largest error over random unit vectors
// (1.1x and 1.5x branchless's; equal to branchless's for inputs with a larger
// | |n| - 1 |); largest error 9.3e-8 on exact-coordinate stress sets (pole
// sweeps, disc grid). Near -z no continuous frame can match branchless, whose
// components are 1 - tiny there: this frame spins twice per turn around the
// pole, as every continuous tangent field on the sphere must somewhere (hairy
// ball theorem). For non-unit n the two hemispheres' a differ at z = 0 (by
// 1 - x^2 - y^2), so such frames step by about | |n|^2 - 1 | there.
// Fails: where x^2 + y^2 < 2^-100 with z < 0 (within 2^-50 of -z), a = 0:
// b1 = (1, 0, -x), b2 = (0, -1, -y), or b1 = (-1, 0, -x), b2 = (0, 1, -y)
// when x^2 > y^2 (both right-handed). Bad input: zero gives the frame of +z
// (z = -0 goes north); non-unit n stays right-handed.
void onb_continuous(vec3 n, ONB_PRECISE out vec3 b1, ONB_PRECISE out vec3 b2)
{
    bool south = n.z < 0.0;
    ONB_PRECISE float xx = n.x * n.x;
    ONB_PRECISE float yy = n.y * n.y;
    // mix(p, q, bool) selects without branching.
    ONB_PRECISE float d = mix(1.0 + n.z, xx + yy, south);
    ONB_PRECISE float m = mix(-1.0, n.z - 1.0, south);
    // d < 2^-100 only in the south, where x^2 and y^2 no longer say which
    // way the frame turns (or underflow).
    ONB_PRECISE float a = mix(m / d, 0.0, d < 7.88860905e-31);
    ONB_PRECISE float b = n.x * n.y * a;
    bool xbig = xx > yy;
    ONB_PRECISE float v = mix(xx, yy, xbig) * a;
    ONB_PRECISE float r = 1.0 + v;
    ONB_PRECISE float o = mix(1.0 + mix(yy, xx, xbig) * a, n.z - v, south);
    b1 = vec3(mix(r, o, xbig), b, -n.x);
    b2 = vec3(b, mix(o, r, xbig), -n.y);
}

// ---- The exact forms: the same bits on every conforming driver ----
// Vulkan lets a driver divide within 2.5 ULP and flush subnormals; + - * are
// correctly rounded, to nearest where the module declares RoundingModeRTE
// (docs/tolerance.md, "The exact forms", shows how and proves the rest). The
// exact forms use the division only as a seed, correct it with + - * and
// selects, and take components below 2^-60 as signed zeros, so nothing is
// ever subnormal. The C++ twins are onb::exact and onb::branchless_exact.
// Always `precise`, ONB_ALLOW_CONTRACTION or not: without NoContraction a
// compiler may fold c - (c - x) to x (glslc -O does), and the split is gone.

// v, or a zero with v's sign where |v| < 2^-60 (a subnormal the driver
// flushed keeps its sign bit: it is read from the bits). Cost: compare, select.
float onb_exact_flush(float v)
{
    return mix(v, uintBitsToFloat(floatBitsToUint(v) & 0x80000000u), abs(v) < 8.67361738e-19);
}

// Veltkamp's split, x = hi + lo exactly with 12-bit halves (|x| < 2^115,
// round to nearest). Cost: 4 mul/add.
void onb_exact_split(float x, precise out float hi, precise out float lo)
{
    precise float c = 4097.0 * x;
    hi = c - (c - x);
    lo = x - hi;
}

// p - q*s rounded once, as an fma would (Dekker's exact product q*s = h + l;
// p - h is exact when h is within a factor 2 of p). qh, ql: q split.
// Cost: 14 mul/add.
float onb_exact_residual(float p, float qh, float ql, float q, float s)
{
    precise float sh, sl;
    onb_exact_split(s, sh, sl);
    precise float h = q * s;
    precise float l = ((qh * sh - h) + qh * sl + ql * sh) + ql * sl;
    precise float r = (p - h) - l;
    return r;
}

// The correctly rounded p / q, from a seed within 2.5 ULP of it and y within
// a few ULP of 1 / q: a Newton step with the exact residual makes it faithful;
// the residual of that one (exact) says whether the neighbour toward p / q,
// q1 -+ q1 (2^-24 + 2^-47), is nearer. Cost: ~40 mul/add, 2 selects.
// Proven for branchless's divisors by exhaustion (tests/exact_proof.cpp).
float onb_exact_quotient(float p, float q, float seed, float y)
{
    precise float qh, ql;
    onb_exact_split(q, qh, ql);
    precise float q1 = seed + onb_exact_residual(p, qh, ql, q, seed) * y;
    precise float r1 = onb_exact_residual(p, qh, ql, q, q1);
    bool away = (r1 < 0.0) == ((q < 0.0) != (q1 < 0.0)) && r1 != 0.0;
    precise float step = q1 * 5.96046519e-8;
    precise float nb = mix(q1 - step, q1 + step, away);
    precise float half_gap = 0.5 * q * (nb - q1);
    precise float r = mix(q1, nb, abs(r1) > abs(half_gap));
    return r;
}

// onb_branchless with its quotient made exact: the same frame, the same bits
// on every conforming driver that rounds to nearest (and on lavapipe the same
// bits as onb_branchless, whose division is correctly rounded there, for
// components of 2^-60 and more). Cost: onb_branchless plus ~40 mul/add.
// Precision, seam and bad input as onb_branchless, except that components
// below 2^-60 count as signed zeros.
void onb_branchless_exact(vec3 n_in, precise out vec3 b1, precise out vec3 b2)
{
    vec3 n = vec3(onb_exact_flush(n_in.x), onb_exact_flush(n_in.y), onb_exact_flush(n_in.z));
    precise float sign = onb_copysign_one(n.z);
    precise float d = sign + n.z;
    precise float seed = ONB_EXACT_SEED(-1.0, d);
    precise float a = onb_exact_quotient(-1.0, d, seed, -seed);
    precise float b = n.x * n.y * a;
    b1 = vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    b2 = vec3(b, sign + n.y * n.y * a, -n.y);
}

// mat3(b1, b2, n) from onb_branchless_exact.
mat3 onb_frame_exact(vec3 n)
{
    precise vec3 b1, b2;
    onb_branchless_exact(n, b1, b2);
    return mat3(b1, b2, n);
}

// The default shading frame: mat3(b1, b2, n) from onb_branchless, columns in
// that order, so frame * (0, 0, 1) = n.
mat3 onb_frame(vec3 n)
{
    ONB_PRECISE vec3 b1, b2;
    onb_branchless(n, b1, b2);
    return mat3(b1, b2, n);
}

// Local (tangent space, z along n) to world: frame * v.
vec3 onb_to_world(mat3 frame, vec3 v)
{
    ONB_PRECISE vec3 w = frame[0] * v.x + frame[1] * v.y + frame[2] * v.z; // frame * v, in this order
    return w;
}

// World to local: transpose(frame) * v, computed as v * frame (one dot per
// axis), exact inverse of onb_to_world for an orthonormal frame.
vec3 onb_to_local(mat3 frame, vec3 v)
{
    ONB_PRECISE vec3 l = vec3(v.x * frame[0].x + v.y * frame[0].y + v.z * frame[0].z,
                              v.x * frame[1].x + v.y * frame[1].y + v.z * frame[1].z,
                              v.x * frame[2].x + v.y * frame[2].y + v.z * frame[2].z);
    return l;
}

#endif // ONB_GLSL
