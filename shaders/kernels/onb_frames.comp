// onb_frames.comp — one frame per input normal, for `onb frames` and `onb check`.
// Input: tightly packed float triples; output: six floats per frame
// (b1x b1y b1z b2x b2y b2z). The method is a specialization constant, so each
// pipeline holds one method's code and no runtime branch on it.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb_frames_main.glsl"
