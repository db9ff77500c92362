// onb_bench_alu_contracted.comp — onb_bench_alu.comp with onb.glsl included
// under ONB_ALLOW_CONTRACTION: the same kernel without NoContraction, so that
// `onb bench` measures what `precise` costs (the body: onb_bench_alu.glsl).
#version 450
#extension GL_GOOGLE_include_directive : require
#define ONB_ALLOW_CONTRACTION
#include "onb.glsl"
#include "onb_method.glsl"
#include "onb_bench_alu.glsl"
