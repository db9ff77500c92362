// wrong_frames.comp — element 5's b1.y one ulp off in every method:
// `onb check` must mark the rows FAIL and exit 1 (exit_status_test.sh).
#version 450
#extension GL_GOOGLE_include_directive : require
#define ONB_FAULTY(i) ((i) == 5u)
#include "wrong_frames_body.glsl"
