// onb_render_bench.frag — `onb bench`'s scene pass: one shading point per
// pixel with a procedural normal (pixel -> latitude and longitude -> unit
// vector, so every pass sees the whole sphere), then, when WITH_FRAME is
// set, the chosen method's frame (METHOD) and a local direction taken to
// world space with it. The pass without the frame writes the normal alone,
// so the difference of the two is the frame's cost at a scene's worth of
// shading points.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"

layout(constant_id = 2) const bool WITH_FRAME = true;
layout(push_constant) uniform Size { vec2 inv_size; } size;
layout(location = 0) out vec4 out_colour;

void main()
{
    vec2 uv = gl_FragCoord.xy * size.inv_size;
    float z = 1.0 - 2.0 * uv.y;
    float phi = 6.28318530718 * uv.x;
    float rho = sqrt(max(1.0 - z * z, 0.0));
    vec3 n = vec3(rho * cos(phi), rho * sin(phi), z);
    vec3 c = n;
    if (WITH_FRAME) {
        vec3 b1, b2;
        onb_method(n, b1, b2);
        c = onb_to_world(mat3(b1, b2, n), vec3(0.267261, 0.534522, 0.801784));
    }
    out_colour = vec4(0.5 + 0.5 * c, 1.0);
}
