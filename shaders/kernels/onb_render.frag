// onb_render.frag — shades `onb render`'s sphere: Lambert diffuse under an
// anisotropic GGX lobe (Burley 2012, "Physically-Based Shading at Disney",
// Appendix B: D with alpha_x along b1 and alpha_y along b2, and the matching
// anisotropic Smith masking), b1 and b2 from the chosen method (METHOD, as
// in the compute kernels). The lobe is stretched along b1, so where b1 jumps
// the highlight creases.
// Outputs: location 0 the shaded colour (alpha 1 on the sphere), location 1
// the tangent field 0.5 + 0.5 b1. Each pixel also stores its normal and frame
// (9 floats) and counts its fragments, so the host can recompute the frame
// from the same normal and check that each pixel was shaded exactly once.
// With PACKED the frame is the interpolated vertex tangent instead (see
// onb_render.vert), orthonormalised against n.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#include "onb_render_view.glsl"

layout(constant_id = 4) const bool PACKED = false;

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_tangent; // PACKED: the decoded vertex tangent, interpolated
layout(location = 2) flat in float v_w;
layout(location = 0) out vec4 out_shaded;
layout(location = 1) out vec4 out_tangent;

layout(std430, set = 0, binding = 0) writeonly buffer Records { float records[]; };
layout(std430, set = 0, binding = 1) buffer Counts { uint counts[]; };

const float ONB_PI = 3.14159265358979;
// Burley's roughness 0.45, anisotropic 0.95: aspect = sqrt(1 - 0.9 * 0.95).
const float ALPHA_X = 0.2025 / 0.380789;  // along b1
const float ALPHA_Y = 0.2025 * 0.380789;  // along b2

// Burley 2012, (13): anisotropic GGX normal distribution.
float ggx_aniso_d(vec3 h_local)
{
    vec3 s = vec3(h_local.x / ALPHA_X, h_local.y / ALPHA_Y, h_local.z);
    float q = dot(s, s);
    return 1.0 / (ONB_PI * ALPHA_X * ALPHA_Y * q * q);
}

// Smith's Lambda for anisotropic GGX (Heitz 2014, (86)), w in local space.
float ggx_aniso_lambda(vec3 w)
{
    float t2 = (ALPHA_X * ALPHA_X * w.x * w.x + ALPHA_Y * ALPHA_Y * w.y * w.y) / max(w.z * w.z, 1e-12);
    return 0.5 * (sqrt(1.0 + t2) - 1.0);
}

vec3 shade(mat3 frame, vec3 n)
{
    vec3 v = -view.forward.xyz;
    vec3 l = view.light.xyz;
    float nl = max(dot(n, l), 0.0), nv = max(dot(n, v), 1e-4);
    vec3 albedo = vec3(0.10, 0.17, 0.32);
    vec3 f0 = vec3(0.95, 0.80, 0.45); // a gold-like conductor tint
    vec3 colour = albedo * (0.15 + nl * view.light.w / ONB_PI);
    if (nl > 0.0) {
        vec3 h = normalize(l + v);
        vec3 hl = onb_to_local(frame, h);
        float d = ggx_aniso_d(hl);
        float g = 1.0 / (1.0 + ggx_aniso_lambda(onb_to_local(frame, l)) + ggx_aniso_lambda(onb_to_local(frame, v)));
        vec3 f = f0 + (1.0 - f0) * pow(1.0 - max(dot(h, v), 0.0), 5.0);
        colour += f * (d * g / (4.0 * nv)) * view.light.w;
    }
    // Reinhard, then the sRGB curve's gamma.
    return pow(colour / (1.0 + colour), vec3(1.0 / 2.2));
}

void main()
{
    vec3 n = normalize(v_normal);
    vec3 b1, b2;
    if (PACKED) {
        // The stored tangent, made perpendicular to n again (Gram-Schmidt).
        b1 = normalize(v_tangent - n * dot(n, v_tangent));
        b2 = v_w * cross(n, b1);
    } else {
        onb_method(n, b1, b2);
    }
    uint pixel = uint(gl_FragCoord.y) * view.width + uint(gl_FragCoord.x);
    uint o = 9u * pixel;
    records[o + 0u] = n.x;
    records[o + 1u] = n.y;
    records[o + 2u] = n.z;
    records[o + 3u] = b1.x;
    records[o + 4u] = b1.y;
    records[o + 5u] = b1.z;
    records[o + 6u] = b2.x;
    records[o + 7u] = b2.y;
    records[o + 8u] = b2.z;
    atomicAdd(counts[pixel], 1u);
    out_shaded = vec4(shade(mat3(b1, b2, n), n), 1.0);
    out_tangent = vec4(0.5 + 0.5 * b1, 1.0);
}
