// Proves onb.glsl compiles in a fragment shader: a tangent-space normal map
// sample taken to world space through onb_frame / onb_to_world.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"

layout(location = 2) in vec3 in_normal;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = 0) uniform sampler2D normal_map;

void main()
{
    mat3 frame = onb_frame(normalize(in_normal));
    vec3 local = texture(normal_map, gl_FragCoord.xy).xyz * 2.0 - 1.0;
    vec3 world = onb_to_world(frame, local);
    out_color = vec4(world * 0.5 + 0.5, 1.0);
}
