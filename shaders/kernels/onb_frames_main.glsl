// onb_frames_main.glsl — the body of the frames kernel, included by
// onb_frames.comp and by onb_frames_rte.comp, which also declares
// RoundingModeRTE (FramesKernel picks it where the device supports that).
#include "onb.glsl"
#include "onb_method.glsl"

layout(local_size_x_id = 0) in;

layout(std430, set = 0, binding = 0) readonly buffer Normals { float normals[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Frames { float frames[]; };

layout(push_constant) uniform Range {
    uint first; // index of this dispatch's first element in the buffers
    uint count; // elements in the buffers
    uint guard; // words of guard before the first frame in Frames
} range;

void main()
{
    uint i = range.first + gl_GlobalInvocationID.x;
    if (i >= range.count) return;
    vec3 n = vec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    vec3 b1, b2;
    onb_method(n, b1, b2);
    uint o = range.guard + 6 * i;
    frames[o + 0] = b1.x;
    frames[o + 1] = b1.y;
    frames[o + 2] = b1.z;
    frames[o + 3] = b2.x;
    frames[o + 4] = b2.y;
    frames[o + 5] = b2.z;
}
