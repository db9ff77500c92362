// Proves onb_tangent.glsl compiles in a vertex shader, used as a renderer
// would: one 32-bit attribute per vertex instead of a float normal and a
// float tangent with TANGENT.w (the README's example).
#version 450
#extension GL_GOOGLE_include_directive : require
#define ONB_TANGENT_REFERENCE ONB_METHOD_CONTINUOUS // the default, said out loud
#include "onb_tangent.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in uint in_tangent_frame; // VK_FORMAT_R32_UINT
layout(location = 0) out vec3 out_tangent;
layout(location = 1) out vec3 out_bitangent;
layout(location = 2) out vec3 out_normal;

layout(push_constant) uniform Transform {
    mat4 model_view_projection;
    mat3 normal_matrix; // columns padded to vec4 by std430 rules
} transform;

void main()
{
    mat3 tbn = onb_unpack_tbn(in_tangent_frame); // (t, b, n), b = w cross(n, t)
    out_tangent = transform.normal_matrix * tbn[0];
    out_bitangent = transform.normal_matrix * tbn[1];
    out_normal = transform.normal_matrix * tbn[2];
    gl_Position = transform.model_view_projection * vec4(in_position, 1.0);
}
