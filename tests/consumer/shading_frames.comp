// shading_frames.comp — the consumer's own kernel: the shading frame of each
// normal, a local direction taken to world space and back, and the
// continuous frame, as a renderer's shader would use onb.glsl.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"

layout(local_size_x = 64) in;

struct Sample {
    vec4 normal;    // xyz: unit normal
    vec4 local_dir; // xyz: a direction in the frame of the normal (z along it)
};
struct Result {
    vec4 b1, b2;             // onb_frame(n) columns 0 and 1
    vec4 world, back;        // onb_to_world(frame, local_dir), onb_to_local(frame, world)
    vec4 cont_b1, cont_b2;   // onb_continuous(n)
};

layout(std430, set = 0, binding = 0) readonly buffer Samples { Sample samples[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Results { Result results[]; };
layout(push_constant) uniform Count { uint count; };

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) return;
    vec3 n = samples[i].normal.xyz;
    mat3 frame = onb_frame(n);
    vec3 world = onb_to_world(frame, samples[i].local_dir.xyz);
    vec3 back = onb_to_local(frame, world);
    vec3 c1, c2;
    onb_continuous(n, c1, c2);
    results[i] = Result(vec4(frame[0], 0.0), vec4(frame[1], 0.0), vec4(world, 0.0), vec4(back, 0.0),
                        vec4(c1, 0.0), vec4(c2, 0.0));
}
