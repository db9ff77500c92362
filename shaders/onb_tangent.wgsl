// onb_tangent.wgsl — a whole tangent frame (normal, tangent, handedness) in
// one 32-bit word, or in 64 bits: the WGSL twin of onb_tangent.glsl.
//
// It uses onb.wgsl: put onb.wgsl, then this file, in front of your shader
// (docs/wgsl.md). The C++ twin is src/onb/tangent.hpp, the same operations in
// the same order. onb_tangent.glsl's header describes the format (10:10:11:1,
// 64 bits as 21:21:21:1), its bad-input rules and its measured precision;
// they are not repeated here. Every function has the name and operation order
// of its GLSL namesake; what differs is WGSL spelling:
//   * no out parameters: onb_unpack_tangent_frame returns an OnbTangentFrame,
//     onb_tangent_encode an OnbTangentCodes;
//   * no overloading: onb_tangent_sign_i and onb_tangent_sign_f;
//   * the 64-bit word is a vec2u(low word, high word);
//   * WGSL has no isnan or isinf (and lets an implementation assume that no
//     NaN or infinity occurs), so onb_tangent_scale tests the exponent bits:
//     a NaN or infinite component gives the same word as in the C++ twin
//     whatever the compiler assumes;
//   * the reference basis is the pipeline-overridable constant
//     ONB_TANGENT_REFERENCE (an ONB_METHOD_* id, by default continuous), set
//     like a specialization constant: `constants: { ONB_TANGENT_REFERENCE: 0 }`
//     in the compute or render stage of the pipeline descriptor.

override ONB_TANGENT_REFERENCE: i32 = ONB_METHOD_CONTINUOUS;

const ONB_TANGENT_NORMAL_BITS: i32 = 10;   // per octahedral axis, 32-bit word
const ONB_TANGENT_ANGLE_BITS: i32 = 11;
const ONB_TANGENT64_NORMAL_BITS: i32 = 21; // 64-bit layout
const ONB_TANGENT64_ANGLE_BITS: i32 = 21;

// An unpacked frame: unit n, unit t perpendicular to it, w = +1 or -1; the
// bitangent is w cross(n, t) (glTF's TANGENT.w).
struct OnbTangentFrame {
    n: vec3f,
    t: vec3f,
    w: f32,
}

// The codes of a frame: octahedral (kx, ky), the angle, the handedness bit.
struct OnbTangentCodes {
    k: vec2i,
    angle: u32,
    negative_w: bool,
}

// The reference basis: onb_basis of the id ONB_TANGENT_REFERENCE.
fn onb_tangent_reference(n: vec3f) -> OnbBasis {
    return onb_basis(ONB_TANGENT_REFERENCE, n);
}

// a.b written out, so no compiler may reorder it differently from the C++ twin.
fn onb_tangent_dot(a: vec3f, b: vec3f) -> f32 {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// |a x b|^2, written out.
fn onb_tangent_cross_norm2(a: vec3f, b: vec3f) -> f32 {
    let x = a.y * b.z - a.z * b.y;
    let y = a.z * b.x - a.x * b.z;
    let z = a.x * b.y - a.y * b.x;
    return x * x + y * y + z * z;
}

// max |component|, or 0 when v has a NaN or Inf (all exponent bits set) or is
// below 2^-126 (zero).
fn onb_tangent_scale(v: vec3f) -> f32 {
    let e = bitcast<vec3u>(v) & vec3u(0x7f800000u);
    if (any(e == vec3u(0x7f800000u))) {
        return 0.0;
    }
    let m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    return select(m, 0.0, m < 0x1p-126f); // 1.17549435e-38
}

fn onb_tangent_sign_i(k: i32) -> i32 {
    return select(-1, 1, k >= 0);
}

fn onb_tangent_sign_f(x: f32) -> f32 {
    return select(-1.0, 1.0, x >= 0.0);
}

// The octahedral lattice point (kx, ky), |k| <= m, as a unit normal, the
// southern fold on integers. See onb_oct_decode in onb_tangent.glsl.
fn onb_oct_decode(kx_in: i32, ky_in: i32, m: i32) -> vec3f {
    var kx = kx_in;
    var ky = ky_in;
    let ax = abs(kx);
    let ay = abs(ky);
    let z = m - ax - ay;
    if (z < 0) {
        let fx = (m - ay) * onb_tangent_sign_i(kx);
        ky = (m - ax) * onb_tangent_sign_i(ky);
        kx = fx;
    }
    let v = vec3f(f32(kx), f32(ky), f32(z));
    return v / sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

// The octahedral code of n (largest |component| 1): Cigolle et al.'s map,
// then the nearest of the 4 surrounding lattice points.
fn onb_oct_encode(n: vec3f, m: i32) -> vec2i {
    let l1 = abs(n.x) + abs(n.y) + abs(n.z);
    var p = vec2f(n.x / l1, n.y / l1);
    if (n.z < 0.0) {
        p = vec2f((1.0 - abs(p.y)) * onb_tangent_sign_f(p.x), (1.0 - abs(p.x)) * onb_tangent_sign_f(p.y));
    }
    let fm = f32(m);
    let lx = min(max(i32(floor(p.x * fm)), -m), m - 1);
    let ly = min(max(i32(floor(p.y * fm)), -m), m - 1);
    // Nearest by |decoded x n|^2 (see onb_tangent.glsl).
    var best = 0.0;
    var k = vec2i(lx, ly);
    for (var i = 0; i < 4; i++) {
        let c = vec2i(lx + (i & 1), ly + (i >> 1u));
        let e = onb_tangent_cross_norm2(onb_oct_decode(c.x, c.y, m), n);
        if (i == 0 || e < best) {
            best = e;
            k = c;
        }
    }
    return k;
}

// cos(pi/4) as an f32 (0.70710678118654752) and 1 - cos(pi/4) (exact).
const ONB_OCT_C: f32 = 0x1.6a09e6p-1f;
const ONB_OCT_K: f32 = 1.0 - ONB_OCT_C;

// Angle code k (`bits` bits) as a unit direction (cos, sin) in the reference
// plane: linear along the edges of the regular octagon. See onb_tangent.glsl.
fn onb_angle_decode(k: u32, bits: i32) -> vec2f {
    let h = bits - 3;
    let quadrant = k >> u32(bits - 2);
    let j = i32(k & ((1u << u32(bits - 2)) - 1u));
    var e: vec2f;
    if (j <= (1 << u32(h))) {
        let f = ldexp(f32(j), -h);
        e = vec2f(1.0 - f * ONB_OCT_K, f * ONB_OCT_C);
    } else {
        let g = ldexp(f32((2 << u32(h)) - j), -h);
        e = vec2f(g * ONB_OCT_C, 1.0 - g * ONB_OCT_K);
    }
    if (quadrant == 1u) { e = vec2f(-e.y, e.x); }
    if (quadrant == 2u) { e = vec2f(-e.x, -e.y); }
    if (quadrant == 3u) { e = vec2f(e.y, -e.x); }
    return e / sqrt(e.x * e.x + e.y * e.y);
}

// The code of direction (u, v) != (0, 0): the octagon's edge parameter, then
// the better of the two neighbouring codes.
fn onb_angle_encode(u: f32, v: f32, bits: i32) -> u32 {
    var quadrant: u32;
    var r: vec2f;
    if (u > 0.0 && v >= 0.0) { quadrant = 0u; r = vec2f(u, v); }
    else if (u <= 0.0 && v > 0.0) { quadrant = 1u; r = vec2f(v, -u); }
    else if (u < 0.0 && v <= 0.0) { quadrant = 2u; r = vec2f(-u, -v); }
    else { quadrant = 3u; r = vec2f(-v, u); }
    let h = bits - 3;
    var s: f32;
    if (r.y <= r.x) { s = r.y / (r.x * ONB_OCT_C + r.y * ONB_OCT_K); }
    else { s = 2.0 - r.x / (r.y * ONB_OCT_C + r.x * ONB_OCT_K); }
    let lo = min(i32(floor(ldexp(s, h))), (2 << u32(h)) - 1);
    let mask = (1u << u32(bits)) - 1u;
    let c0 = ((quadrant << u32(bits - 2)) + u32(lo)) & mask;
    let c1 = (c0 + 1u) & mask;
    let d0 = onb_angle_decode(c0, bits);
    let d1 = onb_angle_decode(c1, bits);
    return select(c0, c1, abs(d1.x * v - d1.y * u) < abs(d0.x * v - d0.y * u));
}

// The codes of (n, t, w) in a layout of `nbits` per octahedral axis and
// `abits` of angle. Cost: 6 oct decodes, 1 reference basis, 2 angle decodes.
fn onb_tangent_encode(n: vec3f, t: vec3f, w: f32, nbits: i32, abits: i32) -> OnbTangentCodes {
    let m = (1 << u32(nbits - 1)) - 1;
    let sn = onb_tangent_scale(n);
    var ns = vec3f(0.0, 0.0, 1.0);
    if (sn > 0.0) { ns = n / sn; }
    var c = OnbTangentCodes(onb_oct_encode(ns, m), 0u, w < 0.0);
    let st = onb_tangent_scale(t);
    if (st > 0.0) {
        let ts = t / st;
        let nu = ns / sqrt(onb_tangent_dot(ns, ns));
        let tp = ts - nu * onb_tangent_dot(ts, nu);
        let r = onb_tangent_reference(onb_oct_decode(c.k.x, c.k.y, m));
        let u = onb_tangent_dot(tp, r.b1);
        let v = onb_tangent_dot(tp, r.b2);
        if (max(abs(u), abs(v)) > 0x1p-20f) { // 9.53674316e-7
            c.angle = onb_angle_encode(u, v, abits);
        }
    }
    return c;
}

// The frame of codes c: n, t = e.x b1 + e.y b2 from the reference basis of n,
// w = +-1. For codes with |k| <= m.
fn onb_tangent_decode(c: OnbTangentCodes, nbits: i32, abits: i32) -> OnbTangentFrame {
    let m = (1 << u32(nbits - 1)) - 1;
    let n = onb_oct_decode(c.k.x, c.k.y, m);
    let r = onb_tangent_reference(n);
    let e = onb_angle_decode(c.angle, abits);
    return OnbTangentFrame(n, r.b1 * e.x + r.b2 * e.y, select(1.0, -1.0, c.negative_w));
}

// Packs a tangent frame into 32 bits. n: the normal, t: the tangent (need not
// be unit or perpendicular), w: the handedness, b = w cross(n, t).
fn onb_pack_tangent_frame(n: vec3f, t: vec3f, w: f32) -> u32 {
    let c = onb_tangent_encode(n, t, w, ONB_TANGENT_NORMAL_BITS, ONB_TANGENT_ANGLE_BITS);
    const m = (1 << u32(ONB_TANGENT_NORMAL_BITS - 1)) - 1;
    var p = u32(c.k.x + m) | (u32(c.k.y + m) << 10u);
    p |= c.angle << 20u;
    return p | select(0u, 0x80000000u, c.negative_w);
}

// Unpacks a word of onb_pack_tangent_frame. Every word gives a finite frame.
fn onb_unpack_tangent_frame(p: u32) -> OnbTangentFrame {
    const m = (1 << u32(ONB_TANGENT_NORMAL_BITS - 1)) - 1;
    let k = vec2i(min(i32(extractBits(p, 0u, 10u)), 2 * m) - m, min(i32(extractBits(p, 10u, 10u)), 2 * m) - m);
    let c = OnbTangentCodes(k, extractBits(p, 20u, 11u), (p & 0x80000000u) != 0u);
    return onb_tangent_decode(c, ONB_TANGENT_NORMAL_BITS, ONB_TANGENT_ANGLE_BITS);
}

// mat3x3f(t, b, n) with b = w cross(n, t): tangent space to world for a
// normal map sample, as glTF defines TANGENT.w.
fn onb_unpack_tbn(p: u32) -> mat3x3f {
    let f = onb_unpack_tangent_frame(p);
    return mat3x3f(f.t, f.w * cross(f.n, f.t), f.n);
}

// Bits [offset, offset + count) of a 64-bit value held as vec2u(low, high).
fn onb_tangent_get64(p: vec2u, offset: i32, count: i32) -> u32 {
    if (offset >= 32) { return extractBits(p.y, u32(offset - 32), u32(count)); }
    if (offset + count <= 32) { return extractBits(p.x, u32(offset), u32(count)); }
    let hi = extractBits(p.y, 0u, u32(offset + count - 32));
    return (p.x >> u32(offset)) | (hi << u32(32 - offset));
}

fn onb_tangent_put64(p: vec2u, value: u32, offset: i32) -> vec2u {
    if (offset >= 32) { return vec2u(p.x, p.y | (value << u32(offset - 32))); }
    var q = p;
    q.x |= value << u32(offset);
    if (offset > 0) { q.y |= value >> u32(32 - offset); }
    return q;
}

// The 64-bit layout, 21:21:21:1, as vec2u(low word, high word); the C++
// twin's std::uint64_t.
fn onb_pack_tangent_frame64(n: vec3f, t: vec3f, w: f32) -> vec2u {
    let c = onb_tangent_encode(n, t, w, ONB_TANGENT64_NORMAL_BITS, ONB_TANGENT64_ANGLE_BITS);
    const m = (1 << u32(ONB_TANGENT64_NORMAL_BITS - 1)) - 1;
    var p = vec2u(0u);
    p = onb_tangent_put64(p, u32(c.k.x + m), 0);
    p = onb_tangent_put64(p, u32(c.k.y + m), 21);
    p = onb_tangent_put64(p, c.angle, 42);
    return vec2u(p.x, p.y | select(0u, 0x80000000u, c.negative_w));
}

fn onb_unpack_tangent_frame64(p: vec2u) -> OnbTangentFrame {
    const m = (1 << u32(ONB_TANGENT64_NORMAL_BITS - 1)) - 1;
    let k = vec2i(min(i32(onb_tangent_get64(p, 0, 21)), 2 * m) - m, min(i32(onb_tangent_get64(p, 21, 21)), 2 * m) - m);
    let c = OnbTangentCodes(k, onb_tangent_get64(p, 42, 21), (p.y & 0x80000000u) != 0u);
    return onb_tangent_decode(c, ONB_TANGENT64_NORMAL_BITS, ONB_TANGENT64_ANGLE_BITS);
}

fn onb_unpack_tbn64(p: vec2u) -> mat3x3f {
    let f = onb_unpack_tangent_frame64(p);
    return mat3x3f(f.t, f.w * cross(f.n, f.t), f.n);
}
