// onb.hlsl — orthonormal bases (tangent frames) from one unit vector: the HLSL
// twin of onb.glsl.
//
// Include it from any shader stage:
//     #include "onb.hlsl"
// and compile with glslang (`glslangValidator -D -V -S <stage> -e <entry>
// -I<folder of this file> ...`) or DXC (`dxc -spirv -T cs_6_0 -E main
// -I<folder of this file> ...`).
//
// Every function here has the name, arguments, contract and operation order of
// its namesake in onb.glsl, whose header comments hold the per-method notes
// (source, cost, measured precision, where it fails, bad input); they are not
// repeated here, so the two files cannot drift apart in what they claim. In
// short, as in onb.glsl:
//   * For a unit input n the result (b1, b2, n) is a right-handed orthonormal
//     frame: cross(b1, b2) = n, cross(b2, n) = b1, cross(n, b1) = b2.
//   * The formulas follow their sources operation for operation, so a driver
//     with correctly rounded division that does not fuse multiply-adds
//     (lavapipe) gives the same bits as onb.glsl and as the C++ reference
//     (src/onb/onb.hpp) built with -ffp-contract=off. `onb check --language
//     hlsl` measures exactly that for every method.
//   * Signed zero: onb_branchless takes its hemisphere from the sign bit of
//     n.z (asuint/asfloat, a true copysign): n.z = -0.0 is the southern
//     hemisphere. onb_revised keeps Listing 2's `n.z < 0.0`, which sends -0.0
//     north.
//   * Non-unit input is not normalised; see onb.glsl for NaN and infinities.
//
// What differs from onb.glsl is HLSL spelling only: float3 for vec3, rsqrt for
// inversesqrt, `c ? q : p` on already computed operands for GLSL's
// mix(p, q, c) (a select, not lerp: lerp is arithmetic and would round), and
// float3x3, whose constructor takes rows (see onb_frame). Literals carry the f
// suffix so that no compiler evaluates anything in double.

#ifndef ONB_HLSL
#define ONB_HLSL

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
// Each method forms its results in precise locals before it assigns its out
// parameters: Slang (onb.slang includes this file) drops `precise` from out
// parameters, so their qualifier alone would not reach Slang's SPIR-V.
#ifndef ONB_PRECISE
#ifdef ONB_ALLOW_CONTRACTION
#define ONB_PRECISE
#else
#define ONB_PRECISE precise
#endif
#endif

// Method ids shared with the host (src/onb/method.hpp) and with onb.glsl.
#define ONB_METHOD_BRANCHLESS    0
#define ONB_METHOD_REVISED       1
#define ONB_METHOD_FRISVAD       2
#define ONB_METHOD_HUGHES_MOLLER 3
#define ONB_METHOD_FRISVAD_MAX   4
#define ONB_METHOD_STARK         5
#define ONB_METHOD_CONTINUOUS    6
#define ONB_METHOD_BRANCHLESS_EXACT 7

// The exact forms' seed, as in onb.glsl: define it first to plant another.
#ifndef ONB_EXACT_SEED
#define ONB_EXACT_SEED(p, q) ((p) / (q))
#endif

// copysign(1.0, x): +1.0 or -1.0 with the sign bit of x, so -0.0 gives -1.0
// (sign(0.0) is 0 in HLSL too). Cost: one AND and one OR.
float onb_copysign_one(float x)
{
    return asfloat((asuint(x) & 0x80000000u) | 0x3f800000u);
}

// Duff et al. 2017, Listing 3. The default. See onb.glsl.
void onb_branchless(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    ONB_PRECISE float sgn = onb_copysign_one(n.z);
    ONB_PRECISE float a = -1.0f / (sgn + n.z);
    ONB_PRECISE float b = n.x * n.y * a;
    ONB_PRECISE float3 r1 = float3(1.0f + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    ONB_PRECISE float3 r2 = float3(b, sgn + n.y * n.y * a, -n.y);
    b1 = r1;
    b2 = r2;
}

// Duff et al. 2017, Listing 2 (a branch on n.z < 0). See onb.glsl.
void onb_revised(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    ONB_PRECISE float3 r1, r2;
    if (n.z < 0.0f) {
        ONB_PRECISE float a = 1.0f / (1.0f - n.z);
        ONB_PRECISE float b = n.x * n.y * a;
        r1 = float3(1.0f - n.x * n.x * a, -b, n.x);
        r2 = float3(b, n.y * n.y * a - 1.0f, -n.y);
    } else {
        ONB_PRECISE float a = 1.0f / (1.0f + n.z);
        ONB_PRECISE float b = -n.x * n.y * a;
        r1 = float3(1.0f - n.x * n.x * a, b, -n.x);
        r2 = float3(b, 1.0f - n.y * n.y * a, -n.y);
    }
    b1 = r1;
    b2 = r2;
}

// Frisvad's formula with its special case for n.z < threshold; the two
// Frisvad variants below differ only in the threshold.
void onb_frisvad_threshold(float3 n, float threshold, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    if (n.z < threshold) {
        b1 = float3(0.0f, -1.0f, 0.0f);
        b2 = float3(-1.0f, 0.0f, 0.0f);
        return;
    }
    ONB_PRECISE float a = 1.0f / (1.0f + n.z);
    ONB_PRECISE float b = -n.x * n.y * a;
    ONB_PRECISE float3 r1 = float3(1.0f - n.x * n.x * a, b, -n.x);
    ONB_PRECISE float3 r2 = float3(b, 1.0f - n.y * n.y * a, -n.y);
    b1 = r1;
    b2 = r2;
}

// Frisvad 2012 (Duff et al. 2017, Listing 1). See onb.glsl.
void onb_frisvad(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    onb_frisvad_threshold(n, -0.9999999f, b1, b2);
}

// Frisvad's formula with Nelson Max's threshold (JCGT 6(1) 2017). See onb.glsl.
void onb_frisvad_max(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    onb_frisvad_threshold(n, -0.99998796f, b1, b2);
}

// Hughes & Moller 1999. See onb.glsl. rsqrt, like GLSL's inversesqrt, is not
// correctly rounded on most drivers (Vulkan allows 2 ULP).
void onb_hughes_moller(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    ONB_PRECISE float3 p;
    if (abs(n.x) > abs(n.z)) {
        p = float3(-n.y, n.x, 0.0f);
    } else {
        p = float3(0.0f, -n.z, n.y);
    }
    // dot and cross written out (glm's order): one fixed order of + and *.
    ONB_PRECISE float l2 = p.x * p.x + p.y * p.y + p.z * p.z;
    ONB_PRECISE float3 r2 = p * rsqrt(l2);
    ONB_PRECISE float3 r1 = r2.yzx * n.zxy - r2.zxy * n.yzx;
    b1 = r1;
    b2 = r2;
}

// Stark 2009 with Falcor's selection (ties go to the later axis). See onb.glsl.
void onb_stark(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    ONB_PRECISE float3 m = abs(n);
    bool x_smallest = m.x < m.y && m.x < m.z;
    bool y_smallest = !x_smallest && m.y < m.z;
    ONB_PRECISE float3 e = float3(x_smallest ? 1.0f : 0.0f, y_smallest ? 1.0f : 0.0f,
                                  (x_smallest || y_smallest) ? 0.0f : 1.0f);
    ONB_PRECISE float3 v = n.yzx * e.zxy - n.zxy * e.yzx; // cross(n, e), written out
    ONB_PRECISE float l2 = v.x * v.x + v.y * v.y + v.z * v.z;
    ONB_PRECISE float3 r1 = v * rsqrt(l2);
    ONB_PRECISE float3 r2 = n.yzx * r1.zxy - n.zxy * r1.yzx;
    b1 = r1;
    b2 = r2;
}

// onb's own continuous frame: Frisvad's field without its cancellation in the
// south. See onb.glsl for the derivation, cost and precision. Each select's
// operands are computed first, as GLSL's mix(p, q, c) evaluates both.
void onb_continuous(float3 n, out ONB_PRECISE float3 b1, out ONB_PRECISE float3 b2)
{
    bool south = n.z < 0.0f;
    ONB_PRECISE float xx = n.x * n.x;
    ONB_PRECISE float yy = n.y * n.y;
    ONB_PRECISE float d_north = 1.0f + n.z;
    ONB_PRECISE float d_south = xx + yy;
    ONB_PRECISE float d = south ? d_south : d_north;
    ONB_PRECISE float m = south ? n.z - 1.0f : -1.0f;
    // d < 2^-100 only in the south, where x^2 and y^2 no longer say which
    // way the frame turns (or underflow).
    ONB_PRECISE float q = m / d;
    ONB_PRECISE float a = (d < 7.88860905e-31f) ? 0.0f : q;
    ONB_PRECISE float b = n.x * n.y * a;
    bool xbig = xx > yy;
    ONB_PRECISE float v = (xbig ? yy : xx) * a;
    ONB_PRECISE float r = 1.0f + v;
    ONB_PRECISE float o_north = 1.0f + (xbig ? xx : yy) * a;
    ONB_PRECISE float o_south = n.z - v;
    ONB_PRECISE float o = south ? o_south : o_north;
    ONB_PRECISE float3 r1 = float3(xbig ? o : r, b, -n.x);
    ONB_PRECISE float3 r2 = float3(b, xbig ? r : o, -n.y);
    b1 = r1;
    b2 = r2;
}

// ---- The exact forms (onb.glsl's, operation for operation) ----
// Always `precise`, ONB_ALLOW_CONTRACTION or not (see onb.glsl).
float onb_exact_flush(float v)
{
    return abs(v) < 8.67361738e-19f ? asfloat(asuint(v) & 0x80000000u) : v;
}

void onb_exact_split(float x, out precise float hi, out precise float lo)
{
    precise float c = 4097.0f * x;
    precise float h = c - (c - x);
    precise float l = x - h;
    hi = h;
    lo = l;
}

float onb_exact_residual(float p, float qh, float ql, float q, float s)
{
    precise float sh, sl;
    onb_exact_split(s, sh, sl);
    precise float h = q * s;
    precise float l = ((qh * sh - h) + qh * sl + ql * sh) + ql * sl;
    precise float r = (p - h) - l;
    return r;
}

float onb_exact_quotient(float p, float q, float seed, float y)
{
    precise float qh, ql;
    onb_exact_split(q, qh, ql);
    precise float q1 = seed + onb_exact_residual(p, qh, ql, q, seed) * y;
    precise float r1 = onb_exact_residual(p, qh, ql, q, q1);
    bool away = (r1 < 0.0f) == ((q < 0.0f) != (q1 < 0.0f)) && r1 != 0.0f;
    precise float step = q1 * 5.96046519e-8f;
    precise float up = q1 + step;
    precise float down = q1 - step;
    precise float nb = away ? up : down;
    precise float half_gap = 0.5f * q * (nb - q1);
    precise float r = abs(r1) > abs(half_gap) ? nb : q1;
    return r;
}

void onb_branchless_exact(float3 n_in, out precise float3 b1, out precise float3 b2)
{
    float3 n = float3(onb_exact_flush(n_in.x), onb_exact_flush(n_in.y), onb_exact_flush(n_in.z));
    precise float sgn = onb_copysign_one(n.z);
    precise float d = sgn + n.z;
    precise float seed = ONB_EXACT_SEED(-1.0f, d);
    precise float a = onb_exact_quotient(-1.0f, d, seed, -seed);
    precise float b = n.x * n.y * a;
    precise float3 r1 = float3(1.0f + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    precise float3 r2 = float3(b, sgn + n.y * n.y * a, -n.y);
    b1 = r1;
    b2 = r2;
}

float3x3 onb_frame_exact(float3 n)
{
    precise float3 b1, b2;
    onb_branchless_exact(n, b1, b2);
    return float3x3(b1, b2, n);
}

// The default shading frame from onb_branchless. HLSL's float3x3 constructor
// takes rows, so the rows are b1, b2, n: mul(frame, v) takes world to local
// and mul(v, frame) local to world, and mul(float3(0, 0, 1), frame) = n.
// (In SPIR-V this is onb.glsl's mat3(b1, b2, n): glslang and DXC both store
// HLSL rows as SPIR-V columns.)
float3x3 onb_frame(float3 n)
{
    ONB_PRECISE float3 b1, b2;
    onb_branchless(n, b1, b2);
    return float3x3(b1, b2, n);
}

// Local (tangent space, z along n) to world: v.x b1 + v.y b2 + v.z n
// (mul(v, frame)), written out in onb.glsl's order. frame[i] is row i here.
float3 onb_to_world(float3x3 frame, float3 v)
{
    ONB_PRECISE float3 w = frame[0] * v.x + frame[1] * v.y + frame[2] * v.z;
    return w;
}

// World to local: one dot per axis (b1.v, b2.v, n.v; mul(frame, v)), written
// out in onb.glsl's order; the exact inverse of onb_to_world for an
// orthonormal frame.
float3 onb_to_local(float3x3 frame, float3 v)
{
    ONB_PRECISE float3 l = float3(v.x * frame[0].x + v.y * frame[0].y + v.z * frame[0].z,
                                  v.x * frame[1].x + v.y * frame[1].y + v.z * frame[1].z,
                                  v.x * frame[2].x + v.y * frame[2].y + v.z * frame[2].z);
    return l;
}

#endif // ONB_HLSL
