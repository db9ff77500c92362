// wrong_rsqrt_frames.comp — a fault only in the two methods that call
// inversesqrt: for hughes-moller and stark, every third frame's b1.y one ulp
// off. That is within the Vulkan bound, so only a check that asks every
// method for the reference's bits on lavapipe and SwiftShader sees it
// (exit_status_test.sh: `onb check` fails those rows, and only those).
#version 450
#extension GL_GOOGLE_include_directive : require
#define ONB_FAULTY(i) ((METHOD == ONB_METHOD_HUGHES_MOLLER || METHOD == ONB_METHOD_STARK) && (i) % 3u == 0u)
#include "wrong_frames_body.glsl"
