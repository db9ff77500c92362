// onb_bench_alu.comp — `onb bench` ALU-bound kernel, onb's operations
// precise as users get them (the body: onb_bench_alu.glsl).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "onb.glsl"
#include "onb_method.glsl"
#include "onb_bench_alu.glsl"
