// The peers of onb's packed tangent frame, from their public descriptions
// (NOTES: QTangent, Godot 4, DOOM Eternal, vierkant, smallest-three). Their
// arithmetic is done in double and only their stored integers are quantised,
// so each is measured at its best; where a source leaves a choice open (the
// reference built from the decoded normal, rounding to nearest) the kinder
// one is taken and named in `source`.
#include "study/pack_peers.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <glm/geometric.hpp>

#include "study/pack_accuracy.hpp"

namespace onb::study {

namespace {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;       // quaternion (x, y, z, w)
using Frame = dvec3[3]; // (t, b, n)
constexpr double pi = 3.14159265358979323846;

double quantize_snorm(double x, int bits)
{
    const double s = double((1 << (bits - 1)) - 1);
    return std::round(std::clamp(x, -1.0, 1.0) * s) / s;
}

double quantize_unorm(double x, int bits)
{
    const double s = double((1 << bits) - 1);
    return std::round(std::clamp(x, 0.0, 1.0) * s) / s;
}

double sign_not_zero(double x)
{
    return x >= 0 ? 1.0 : -1.0;
}

// Cigolle et al. 2014, in [-1, 1]^2.
dvec2 oct_encode(const dvec3& n)
{
    const double l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    dvec2 p(n.x / l1, n.y / l1);
    if (n.z < 0) p = dvec2((1 - std::abs(p.y)) * sign_not_zero(p.x), (1 - std::abs(p.x)) * sign_not_zero(p.y));
    return p;
}

dvec3 oct_decode(const dvec2& p)
{
    dvec3 v(p.x, p.y, 1 - std::abs(p.x) - std::abs(p.y));
    if (v.z < 0) v = dvec3((1 - std::abs(p.y)) * sign_not_zero(p.x), (1 - std::abs(p.x)) * sign_not_zero(p.y), v.z);
    return glm::normalize(v);
}

dvec3 oct_quantized(const dvec3& n, int bits)
{
    const dvec2 p = oct_encode(n);
    return oct_decode(dvec2(quantize_snorm(p.x, bits), quantize_snorm(p.y, bits)));
}

// Shepperd's method: the unit quaternion of the rotation with columns c.
dvec4 quat_from_frame(const dvec3& c0, const dvec3& c1, const dvec3& c2)
{
    const double tr = c0.x + c1.y + c2.z;
    dvec4 q;
    if (tr > 0) {
        const double s = 2 * std::sqrt(1 + tr);
        q = dvec4((c1.z - c2.y) / s, (c2.x - c0.z) / s, (c0.y - c1.x) / s, s / 4);
    } else if (c0.x > c1.y && c0.x > c2.z) {
        const double s = 2 * std::sqrt(1 + c0.x - c1.y - c2.z);
        q = dvec4(s / 4, (c1.x + c0.y) / s, (c2.x + c0.z) / s, (c1.z - c2.y) / s);
    } else if (c1.y > c2.z) {
        const double s = 2 * std::sqrt(1 + c1.y - c0.x - c2.z);
        q = dvec4((c1.x + c0.y) / s, s / 4, (c2.y + c1.z) / s, (c2.x - c0.z) / s);
    } else {
        const double s = 2 * std::sqrt(1 + c2.z - c0.x - c1.y);
        q = dvec4((c2.x + c0.z) / s, (c2.y + c1.z) / s, s / 4, (c0.y - c1.x) / s);
    }
    return q / glm::length(q);
}

dvec3 rotate(const dvec4& q, const dvec3& v)
{
    const dvec3 u(q.x, q.y, q.z);
    return v + 2.0 * glm::cross(u, glm::cross(u, v) + q.w * v);
}

// The frame from a decoded quaternion and handedness sign.
void frame_from_quat(dvec4 q, double w, Frame& out)
{
    q /= glm::length(q);
    out[0] = rotate(q, dvec3(1, 0, 0));
    out[2] = rotate(q, dvec3(0, 0, 1));
    out[1] = w * glm::cross(out[2], out[0]);
}

// The input frame made orthonormal (as pack_accuracy's ideal frame).
void ideal(const FrameInput& f, Frame& out)
{
    const dvec3 n = glm::normalize(dvec3(f.n));
    const dvec3 t = glm::normalize(dvec3(f.t) - glm::dot(dvec3(f.t), n) * n);
    out[0] = t;
    out[1] = (f.w < 0 ? -1.0 : 1.0) * glm::cross(n, t);
    out[2] = n;
}

// CryEngine's QTangent (SIGGRAPH 2011): quaternion with w >= bias > 0, its
// sign carrying the handedness, `bits` per component (snorm).
void qtangent(const Frame& in, double w, int bits, Frame& out)
{
    dvec4 q = quat_from_frame(in[0], glm::cross(in[2], in[0]), in[2]);
    if (q.w < 0) q = -q;
    const double bias = 1.0 / double((1 << (bits - 1)) - 1);
    if (q.w < bias) {
        const double s = std::sqrt(1 - bias * bias) / glm::length(dvec3(q.x, q.y, q.z));
        q = dvec4(q.x * s, q.y * s, q.z * s, bias);
    }
    if (w < 0) q = -q;
    for (int i = 0; i < 4; ++i) q[i] = quantize_snorm(q[i], bits);
    frame_from_quat(q, q.w < 0 ? -1.0 : 1.0, out);
}

// Smallest three: index of the largest |component| (2 bits), the other three
// in [-1/sqrt 2, 1/sqrt 2] with 10, 10, 9 bits, 1 handedness bit: 32 bits.
void smallest_three(const Frame& in, double w, Frame& out)
{
    dvec4 q = quat_from_frame(in[0], glm::cross(in[2], in[0]), in[2]);
    int big = 0;
    for (int i = 1; i < 4; ++i)
        if (std::abs(q[i]) > std::abs(q[big])) big = i;
    if (q[big] < 0) q = -q;
    const int bits[3] = {10, 10, 9};
    double sum = 0;
    for (int i = 0, k = 0; i < 4; ++i) {
        if (i == big) continue;
        q[i] = (quantize_unorm((q[i] * std::sqrt(2.0) + 1) / 2, bits[k++]) * 2 - 1) / std::sqrt(2.0);
        sum += q[i] * q[i];
    }
    q[big] = std::sqrt(std::max(0.0, 1 - sum));
    frame_from_quat(q, w < 0 ? -1.0 : 1.0, out);
}

// Godot 4: octahedral normal 2 x 16 (unorm) and octahedral tangent 2 x 16
// with the binormal sign folded into its y (y >= bias, mirrored for -1).
void godot(const Frame& in, double w, Frame& out)
{
    const dvec2 pn = oct_encode(in[2]) * 0.5 + 0.5;
    const dvec3 n = oct_decode(dvec2(quantize_unorm(pn.x, 16), quantize_unorm(pn.y, 16)) * 2.0 - 1.0);
    dvec2 pt = oct_encode(in[0]) * 0.5 + 0.5;
    pt.y = std::max(pt.y, 1.0 / 32767.0) * 0.5 + 0.5;
    if (w < 0) pt.y = 1 - pt.y;
    pt = dvec2(quantize_unorm(pt.x, 16), quantize_unorm(pt.y, 16));
    const double sign = pt.y < 0.5 ? -1.0 : 1.0;
    const dvec3 t = oct_decode(dvec2(pt.x * 2 - 1, std::abs(pt.y * 2 - 1) * 2 - 1));
    out[0] = t;
    out[1] = sign * glm::cross(n, t);
    out[2] = n;
}

// An octahedral normal and the tangent's angle, uniform over 2^angle_bits
// codes by atan2, around a reference built from the decoded normal.
void oct_angle(const Frame& in, double w, int normal_bits, int angle_bits,
               const std::function<void(const dvec3&, dvec3&, dvec3&)>& reference, Frame& out)
{
    const dvec3 n = oct_quantized(in[2], normal_bits);
    dvec3 b1, b2;
    reference(n, b1, b2);
    const double steps = double(1 << angle_bits);
    const double a = std::atan2(glm::dot(in[0], b2), glm::dot(in[0], b1));
    const double q = std::round(a / (2 * pi) * steps) / steps * 2 * pi;
    out[0] = std::cos(q) * b1 + std::sin(q) * b2;
    out[1] = (w < 0 ? -1.0 : 1.0) * glm::cross(n, out[0]);
    out[2] = n;
}

// DOOM Eternal's canonical tangent (Hughes-Moller kind): (-y, x, 0) if
// |x| > |z|, else (0, -z, y), normalised; b2 = n x b1.
void doom_reference(const dvec3& n, dvec3& b1, dvec3& b2)
{
    b1 = glm::normalize(std::abs(n.x) > std::abs(n.z) ? dvec3(-n.y, n.x, 0) : dvec3(0, -n.z, n.y));
    b2 = glm::cross(n, b1);
}

// Duff et al.'s branchless basis, in double (vierkant's reference).
void duff_reference(const dvec3& n, dvec3& b1, dvec3& b2)
{
    const double s = std::copysign(1.0, n.z), a = -1 / (s + n.z), b = n.x * n.y * a;
    b1 = dvec3(1 + s * n.x * n.x * a, s * b, -s * n.x);
    b2 = dvec3(b, s + n.y * n.y * a, -n.y);
}

struct Peer {
    std::string name;
    int bits;
    std::string source;
    std::function<void(const FrameInput&, const Frame&, Frame&)> round_trip;
};

std::vector<Peer> peers()
{
    const auto ours = [](TangentBits l) {
        return [l](const FrameInput& f, const Frame&, Frame& out) {
            const TangentFrame d = unpack_tangent_frame(
                default_tangent_reference, l, pack_tangent_frame(default_tangent_reference, l, f.n, f.t, f.w));
            out[0] = dvec3(d.t);
            out[2] = dvec3(d.n);
            out[1] = double(d.w) * glm::cross(out[2], out[0]);
        };
    };
    return {
        {"onb 10:10:11:1", 32, "this project (float twin, continuous reference)", ours(tangent_bits32)},
        {"onb 21:21:21:1", 64, "this project, 64-bit layout", ours(tangent_bits64)},
        {"QTangent 4x16", 64, "CryEngine, SIGGRAPH 2011: quaternion, w >= bias, sign = handedness",
         [](const FrameInput& f, const Frame& in, Frame& out) { qtangent(in, f.w, 16, out); }},
        {"QTangent 4x8", 32, "the same in 4 x 8 bits",
         [](const FrameInput& f, const Frame& in, Frame& out) { qtangent(in, f.w, 8, out); }},
        {"Godot 4 oct+oct", 64, "Godot 4: oct normal 2x16, oct tangent 2x16 with the sign in y",
         [](const FrameInput& f, const Frame& in, Frame& out) { godot(in, f.w, out); }},
        {"DOOM Eternal angle", 32,
         "oct normal 10:10, atan2 angle 11 bits around the Hughes-Moller canonical tangent of the decoded normal "
         "(split assumed equal to ours)",
         [](const FrameInput& f, const Frame& in, Frame& out) { oct_angle(in, f.w, 10, 11, doom_reference, out); }},
        {"vierkant 12:12:7:1", 32, "vierkant: oct normal 12:12, 7-bit atan2 angle around Duff et al.'s basis",
         [](const FrameInput& f, const Frame& in, Frame& out) { oct_angle(in, f.w, 12, 7, duff_reference, out); }},
        {"smallest-three", 32, "quaternion: 2-bit index, 10+10+9 bits, 1 handedness bit",
         [](const FrameInput& f, const Frame& in, Frame& out) { smallest_three(in, f.w, out); }},
    };
}

double angle_between(const dvec3& a, const dvec3& b)
{
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

} // namespace

std::vector<PeerStats> measure_peers(const FrameInputs& frames)
{
    const double degrees = 180.0 / pi;
    std::vector<PeerStats> out;
    for (const Peer& p : peers()) {
        PeerStats s{p.name, p.bits, p.source};
        double sn = 0, sr = 0;
        for (const FrameInput& f : frames) {
            Frame in, got;
            ideal(f, in);
            p.round_trip(f, in, got);
            const double en = angle_between(in[2], got[2]) * degrees;
            const double er = rotation_angle(in, got) * degrees;
            sn += en * en;
            sr += er * er;
            s.normal_max = std::max(s.normal_max, en);
            s.rotation_max = std::max(s.rotation_max, er);
            if (glm::dot(glm::cross(got[0], got[1]), got[2]) * double(f.w < 0 ? -1 : 1) <= 0) s.handedness_errors++;
            s.frames++;
        }
        if (s.frames) {
            s.normal_rms = std::sqrt(sn / double(s.frames));
            s.rotation_rms = std::sqrt(sr / double(s.frames));
        }
        out.push_back(std::move(s));
    }
    return out;
}

} // namespace onb::study
