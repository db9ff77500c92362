# onb_add_shaders with HLSL sources.
# 1. The build step (cmake/onbShaders.cmake run with -P) compiles an HLSL
#    compute shader with storage buffers at vulkan1.1, with a depfile naming
#    onb.hlsl. At vulkan1.2, glslang 12 emits BufferBlock, spirv-val rejects
#    it, and the step says why and leaves no module behind.
# 2. Configuring: a .hlsl source without STAGE or compound suffix is an error
#    naming the file; STAGE fixes it.
# cmake -DSTEP=<onbShaders.cmake> -DGLSLANG=<glslangValidator> -DSPIRV_VAL=<spirv-val>
#       -DSHADERS_DIR=<onb.glsl and onb.hlsl folder> -DSOURCE=<compute shader including onb.hlsl>
#       -DWORK_DIR=<folder> -P hlsl_step_test.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(spv "${WORK_DIR}/shader.spv")
function(step env out_rc out_log)
  execute_process(
    COMMAND "${CMAKE_COMMAND}" "-DONB_GLSLANG_VALIDATOR=${GLSLANG}" "-DONB_SPIRV_VAL=${SPIRV_VAL}"
            "-DONB_TARGET_ENV=${env}" "-DONB_INCLUDE_DIRS=${SHADERS_DIR}" "-DONB_STAGE=comp" "-DONB_HLSL_ENTRY=main"
            "-DONB_SOURCE=${SOURCE}" "-DONB_OUTPUT=${spv}" -P "${STEP}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_log} "${log}" PARENT_SCOPE)
endfunction()

step(vulkan1.1 rc log)
if(NOT rc EQUAL 0 OR NOT EXISTS "${spv}")
  message(FATAL_ERROR "the HLSL step failed at vulkan1.1 (exit ${rc}): ${log}")
endif()
file(READ "${spv}.d" depfile)
string(FIND "${depfile}" "${SHADERS_DIR}/onb.hlsl" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the depfile does not name onb.hlsl: ${depfile}")
endif()

file(REMOVE "${spv}")
step(vulkan1.2 rc log)
if(rc EQUAL 0)
  # A glslang with the fix (KhronosGroup/glslang PR 3121, after 12.0) decorates
  # them Block in StorageBuffer: then HLSL could default to vulkan1.2 too.
  message(STATUS "this glslang's HLSL storage buffers validate at vulkan1.2 (no BufferBlock)")
else()
  if(EXISTS "${spv}")
    message(FATAL_ERROR "the step left ${spv} behind after spirv-val rejected it")
  endif()
  if(NOT log MATCHES "BufferBlock" OR NOT log MATCHES "TARGET_ENV vulkan1.1")
    message(FATAL_ERROR "the vulkan1.2 failure does not say why (BufferBlock, TARGET_ENV vulkan1.1): ${log}")
  endif()
  message(STATUS "glslang's HLSL storage buffers are BufferBlock: rejected at vulkan1.2, as expected")
endif()

# Configure-time stage rules, in a project of their own.
function(configure name sources_args out_rc out_log)
  set(dir "${WORK_DIR}/${name}")
  file(MAKE_DIRECTORY "${dir}")
  file(WRITE "${dir}/shade.hlsl" "float4 main() : SV_Target0 { return float4(1, 1, 1, 1); }\n")
  file(WRITE "${dir}/CMakeLists.txt"
       "cmake_minimum_required(VERSION 3.20)\nproject(hlsl_stage NONE)\n"
       "set(ONB_GLSL_DIR \"${SHADERS_DIR}\")\ninclude(\"${STEP}\")\n"
       "add_custom_target(shaders ALL)\nonb_add_shaders(shaders ${sources_args})\n")
  execute_process(COMMAND "${CMAKE_COMMAND}" -S "${dir}" -B "${dir}/build"
                  "-DONB_GLSLANG_VALIDATOR=${GLSLANG}" "-DONB_SPIRV_VAL=${SPIRV_VAL}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_log} "${log}" PARENT_SCOPE)
endfunction()
configure(no_stage "SOURCES shade.hlsl" rc log)
if(rc EQUAL 0 OR NOT log MATCHES "no stage for shade.hlsl")
  message(FATAL_ERROR "a .hlsl source without a stage configured (exit ${rc}): ${log}")
endif()
configure(with_stage "SOURCES shade.hlsl STAGE frag" rc log)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "STAGE frag did not configure: ${log}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/with_stage/build"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK_DIR}/with_stage/build/spirv/shade.hlsl.spv")
  message(FATAL_ERROR "STAGE frag did not build shade.hlsl.spv: ${log}")
endif()
