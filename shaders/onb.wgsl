// onb.wgsl — orthonormal bases (tangent frames) from one unit vector: the WGSL
// twin of onb.glsl, for WebGPU (wgpu/naga, Dawn/Tint, Bevy, browsers).
//
// WGSL has no include: put this file in front of your own shader source
// (plain wgpu, a web page), or import it with naga_oil (Bevy); docs/wgsl.md
// shows all three. It declares only onb_-prefixed functions, constants and
// structs: no `enable`, no bindings, no entry points.
//
// Every function here has the name, contract and operation order of its
// namesake in onb.glsl, whose header comments hold the per-method notes
// (source, cost, measured precision, where it fails, bad input); they are not
// repeated here, so the two files cannot drift apart in what they claim. In
// short, as in onb.glsl:
//   * For a unit input n the result (b1, b2, n) is a right-handed orthonormal
//     frame: cross(b1, b2) = n, cross(b2, n) = b1, cross(n, b1) = b2.
//   * The formulas follow their sources operation for operation, so an
//     implementation with correctly rounded division that does not fuse
//     multiply-adds gives the bits of the C++ reference (src/onb/onb.hpp,
//     built with -ffp-contract=off). tools/wgsl/ (the wgsl_* tests)
//     measures exactly that in wgpu on lavapipe and in Chromium (Dawn) on
//     SwiftShader; docs/wgsl.md has the figures.
//   * Signed zero: onb_branchless takes its hemisphere from the sign bit of
//     n.z (bitcast, a true copysign): n.z = -0.0 is the southern hemisphere.
//     onb_revised keeps Listing 2's `n.z < 0.0`, which sends -0.0 north.
//   * Non-unit input is not normalised; see onb.glsl for NaN and infinities.
//     WGSL lets an implementation assume that no NaN or infinity occurs, so
//     for such input the WGSL frames are whatever the compiler made of them.
//
// What differs from onb.glsl is WGSL spelling only: no out parameters, so
// each method returns an OnbBasis; select(p, q, c) for GLSL's mix(p, q, c)
// (a select, both operands computed first); inverseSqrt for inversesqrt; the
// thresholds as hexadecimal f32 literals, so that no compiler rounds a decimal
// in another way (the decimal is beside each).

// What every method returns: the two tangents, n itself being the third axis.
struct OnbBasis {
    b1: vec3f,
    b2: vec3f,
}

// Method ids shared with the host (src/onb/method.hpp), onb.glsl and onb.hlsl.
// The version of onb these functions belong to, equal to the CMake project's
// (tests/parity_test.py); see docs/api.md, "What is stable".
const ONB_VERSION_MAJOR: i32 = 0;
const ONB_VERSION_MINOR: i32 = 1;
const ONB_VERSION_PATCH: i32 = 0;

const ONB_METHOD_BRANCHLESS: i32 = 0;
const ONB_METHOD_REVISED: i32 = 1;
const ONB_METHOD_FRISVAD: i32 = 2;
const ONB_METHOD_HUGHES_MOLLER: i32 = 3;
const ONB_METHOD_FRISVAD_MAX: i32 = 4;
const ONB_METHOD_STARK: i32 = 5;
const ONB_METHOD_CONTINUOUS: i32 = 6;
const ONB_METHOD_BRANCHLESS_EXACT: i32 = 7;

// copysign(1.0, x): +1.0 or -1.0 with the sign bit of x, so -0.0 gives -1.0
// (sign(0.0) is 0 in WGSL too). Cost: one AND and one OR.
fn onb_copysign_one(x: f32) -> f32 {
    return bitcast<f32>((bitcast<u32>(x) & 0x80000000u) | 0x3f800000u);
}

// Duff et al. 2017, Listing 3. The default. See onb.glsl.
fn onb_branchless(n: vec3f) -> OnbBasis {
    let sign = onb_copysign_one(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    return OnbBasis(vec3f(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
                    vec3f(b, sign + n.y * n.y * a, -n.y));
}

// Duff et al. 2017, Listing 2 (a branch on n.z < 0). See onb.glsl.
fn onb_revised(n: vec3f) -> OnbBasis {
    if (n.z < 0.0) {
        let a = 1.0 / (1.0 - n.z);
        let b = n.x * n.y * a;
        return OnbBasis(vec3f(1.0 - n.x * n.x * a, -b, n.x), vec3f(b, n.y * n.y * a - 1.0, -n.y));
    }
    let a = 1.0 / (1.0 + n.z);
    let b = -n.x * n.y * a;
    return OnbBasis(vec3f(1.0 - n.x * n.x * a, b, -n.x), vec3f(b, 1.0 - n.y * n.y * a, -n.y));
}

// Frisvad's formula with its special case for n.z < threshold; the two
// Frisvad variants below differ only in the threshold.
fn onb_frisvad_threshold(n: vec3f, threshold: f32) -> OnbBasis {
    if (n.z < threshold) {
        return OnbBasis(vec3f(0.0, -1.0, 0.0), vec3f(-1.0, 0.0, 0.0));
    }
    let a = 1.0 / (1.0 + n.z);
    let b = -n.x * n.y * a;
    return OnbBasis(vec3f(1.0 - n.x * n.x * a, b, -n.x), vec3f(b, 1.0 - n.y * n.y * a, -n.y));
}

// Frisvad 2012 (Duff et al. 2017, Listing 1). See onb.glsl.
fn onb_frisvad(n: vec3f) -> OnbBasis {
    return onb_frisvad_threshold(n, -0x1.fffffcp-1f); // -0.9999999
}

// Frisvad's formula with Nelson Max's threshold (JCGT 6(1) 2017). See onb.glsl.
fn onb_frisvad_max(n: vec3f) -> OnbBasis {
    return onb_frisvad_threshold(n, -0x1.fffe6cp-1f); // -0.99998796
}

// Hughes & Moller 1999. See onb.glsl. inverseSqrt is not correctly rounded on
// most implementations (WGSL, like Vulkan, allows 2 ULP).
fn onb_hughes_moller(n: vec3f) -> OnbBasis {
    var b2: vec3f;
    if (abs(n.x) > abs(n.z)) {
        b2 = vec3f(-n.y, n.x, 0.0);
    } else {
        b2 = vec3f(0.0, -n.z, n.y);
    }
    b2 *= inverseSqrt(dot(b2, b2));
    return OnbBasis(cross(b2, n), b2);
}

// Stark 2009 with Falcor's selection (ties go to the later axis). See onb.glsl.
fn onb_stark(n: vec3f) -> OnbBasis {
    let m = abs(n);
    let x_smallest = m.x < m.y && m.x < m.z;
    let y_smallest = !x_smallest && m.y < m.z;
    let e = vec3f(select(0.0, 1.0, x_smallest), select(0.0, 1.0, y_smallest),
                  select(1.0, 0.0, x_smallest || y_smallest));
    let v = cross(n, e);
    let b1 = v * inverseSqrt(dot(v, v));
    return OnbBasis(b1, cross(n, b1));
}

// onb's own continuous frame: Frisvad's field without its cancellation in the
// south. See onb.glsl for the derivation, cost and precision.
fn onb_continuous(n: vec3f) -> OnbBasis {
    let south = n.z < 0.0;
    let xx = n.x * n.x;
    let yy = n.y * n.y;
    let d = select(1.0 + n.z, xx + yy, south);
    let m = select(-1.0, n.z - 1.0, south);
    // d < 2^-100 only in the south, where x^2 and y^2 no longer say which
    // way the frame turns (or underflow).
    let a = select(m / d, 0.0, d < 0x1p-100f);
    let b = n.x * n.y * a;
    let xbig = xx > yy;
    let v = select(xx, yy, xbig) * a;
    let r = 1.0 + v;
    let o = select(1.0 + select(yy, xx, xbig) * a, n.z - v, south);
    return OnbBasis(vec3f(select(r, o, xbig), b, -n.x), vec3f(b, select(o, r, xbig), -n.y));
}

// The method of id `method` (an ONB_METHOD_* value; a constant or an
// `override` lets the compiler keep one case). An id that is no method gives
// ---- The exact forms (onb.glsl's, operation for operation) ----
// WGSL has no macros: the seed is the division itself, and WGSL neither
// forbids contraction nor names a rounding mode (docs/tolerance.md, "The
// exact forms"): what these promise there is said there.
fn onb_exact_flush(v: f32) -> f32 {
    return select(v, bitcast<f32>(bitcast<u32>(v) & 0x80000000u), abs(v) < 8.67361738e-19);
}

fn onb_exact_split(x: f32) -> vec2f {
    let c = 4097.0 * x;
    let hi = c - (c - x);
    return vec2f(hi, x - hi);
}

fn onb_exact_residual(p: f32, qs: vec2f, q: f32, s: f32) -> f32 {
    let ss = onb_exact_split(s);
    let h = q * s;
    let l = ((qs.x * ss.x - h) + qs.x * ss.y + qs.y * ss.x) + qs.y * ss.y;
    return (p - h) - l;
}

fn onb_exact_quotient(p: f32, q: f32, seed: f32, y: f32) -> f32 {
    let qs = onb_exact_split(q);
    let q1 = seed + onb_exact_residual(p, qs, q, seed) * y;
    let r1 = onb_exact_residual(p, qs, q, q1);
    let away = (r1 < 0.0) == ((q < 0.0) != (q1 < 0.0)) && r1 != 0.0;
    let step = q1 * 5.96046519e-8;
    let nb = select(q1 - step, q1 + step, away);
    let half_gap = 0.5 * q * (nb - q1);
    return select(q1, nb, abs(r1) > abs(half_gap));
}

fn onb_branchless_exact(n_in: vec3f) -> OnbBasis {
    let n = vec3f(onb_exact_flush(n_in.x), onb_exact_flush(n_in.y), onb_exact_flush(n_in.z));
    let sign = onb_copysign_one(n.z);
    let d = sign + n.z;
    let seed = -1.0 / d;
    let a = onb_exact_quotient(-1.0, d, seed, -seed);
    let b = n.x * n.y * a;
    return OnbBasis(vec3f(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
                    vec3f(b, sign + n.y * n.y * a, -n.y));
}

fn onb_frame_exact(n: vec3f) -> mat3x3f {
    let f = onb_branchless_exact(n);
    return mat3x3f(f.b1, f.b2, n);
}

// branchless, the default method, as in every language.
fn onb_basis(method: i32, n: vec3f) -> OnbBasis {
    switch (method) {
        case ONB_METHOD_BRANCHLESS: { return onb_branchless(n); }
        case ONB_METHOD_REVISED: { return onb_revised(n); }
        case ONB_METHOD_FRISVAD: { return onb_frisvad(n); }
        case ONB_METHOD_HUGHES_MOLLER: { return onb_hughes_moller(n); }
        case ONB_METHOD_FRISVAD_MAX: { return onb_frisvad_max(n); }
        case ONB_METHOD_STARK: { return onb_stark(n); }
        case ONB_METHOD_CONTINUOUS: { return onb_continuous(n); }
        case ONB_METHOD_BRANCHLESS_EXACT: { return onb_branchless_exact(n); }
        default: { return onb_branchless(n); } // an id that is no method: the default method, as everywhere
    }
}

// The default shading frame: mat3x3f(b1, b2, n) from onb_branchless, columns
// in that order (WGSL's matrix constructor takes columns, as GLSL's does), so
// frame * vec3f(0, 0, 1) = n.
fn onb_frame(n: vec3f) -> mat3x3f {
    let f = onb_branchless(n);
    return mat3x3f(f.b1, f.b2, n);
}

// Local (tangent space, z along n) to world: frame * v.
fn onb_to_world(frame: mat3x3f, v: vec3f) -> vec3f {
    return frame * v;
}

// World to local: transpose(frame) * v, computed as v * frame (one dot per
// axis), exact inverse of onb_to_world for an orthonormal frame.
fn onb_to_local(frame: mat3x3f, v: vec3f) -> vec3f {
    return v * frame;
}
