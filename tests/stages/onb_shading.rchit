// Proves onb.glsl compiles in a ray-tracing closest-hit shader: a bounce
// direction made in the local frame of the facing normal, taken to world space.
#version 460
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"

layout(location = 0) rayPayloadInEXT vec3 payload;
hitAttributeEXT vec2 barycentrics;

void main()
{
    vec3 n = normalize(-gl_WorldRayDirectionEXT);
    vec3 b1, b2;
    onb_continuous(n, b1, b2);
    vec3 local = vec3(barycentrics, sqrt(max(0.0, 1.0 - dot(barycentrics, barycentrics))));
    payload = onb_to_world(mat3(b1, b2, n), local);
}
