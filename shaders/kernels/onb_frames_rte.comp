// onb_frames_rte.comp — onb_frames.comp declaring RoundingModeRTE for 32-bit
// floats (OpExecutionMode 4462, capability 4467, SPV_KHR_float_controls), so
// a conforming driver must round + - * to nearest even: what the exact forms
// need (docs/tolerance.md, "The exact forms"). FramesKernel loads it for the
// GLSL kernel on a device with shaderRoundingModeRTEFloat32.
#version 450
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_spirv_intrinsics : require
spirv_execution_mode(extensions = ["SPV_KHR_float_controls"], capabilities = [4467], 4462, 32);
#include "onb_frames_main.glsl"
