// Proves onb.glsl compiles in a vertex shader: builds the tangent frame per
// vertex and passes it on, as a renderer's normal-mapping path would.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec3 out_tangent;
layout(location = 1) out vec3 out_bitangent;
layout(location = 2) out vec3 out_normal;

void main()
{
    vec3 n = normalize(in_normal);
    onb_branchless(n, out_tangent, out_bitangent);
    out_normal = n;
    gl_Position = vec4(in_position, 1.0);
}
