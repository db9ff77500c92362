# onb_add_shaders' build step (cmake/onbShaders.cmake run with -P): a module
# that fails validation is deleted, so the next build does not take it for
# up to date; a good one comes with a depfile that names onb.glsl.
# cmake -DSTEP=<onbShaders.cmake> -DGLSLANG=<glslangValidator> -DSPIRV_VAL=<spirv-val> -DENV=<env>
#       -DGLSL_DIR=<onb.glsl folder> -DSOURCE=<shader including onb.glsl> -DWORK_DIR=<folder> -P shader_step_test.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(spv "${WORK_DIR}/shader.spv")
function(step validator out_rc)
  execute_process(
    COMMAND "${CMAKE_COMMAND}" "-DONB_GLSLANG_VALIDATOR=${GLSLANG}" "-DONB_SPIRV_VAL=${validator}"
            "-DONB_TARGET_ENV=${ENV}" "-DONB_INCLUDE_DIRS=${GLSL_DIR}" "-DONB_SOURCE=${SOURCE}" "-DONB_OUTPUT=${spv}"
            -P "${STEP}"
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  set(${out_rc} ${rc} PARENT_SCOPE)
endfunction()

# false(1) stands for a spirv-val that rejects the module.
find_program(false_program false REQUIRED)
step("${false_program}" rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "the step succeeded although validation failed")
endif()
if(EXISTS "${spv}")
  message(FATAL_ERROR "the step left ${spv} behind after validation failed")
endif()

step("${SPIRV_VAL}" rc)
if(NOT rc EQUAL 0 OR NOT EXISTS "${spv}")
  message(FATAL_ERROR "the step failed on a good shader (exit ${rc})")
endif()
file(READ "${spv}.d" depfile)
string(FIND "${depfile}" "${GLSL_DIR}/onb.glsl" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the depfile does not name onb.glsl: ${depfile}")
endif()
