# onb.hlsl in every stage glslang's HLSL front end compiles: each module the
# build made from tests/stages/*.hlsl (and the HLSL kernel) exists, passes
# spirv-val for its target environment, and has the entry point of its stage,
# so a shader that compiled to the wrong stage, or to nothing, fails here.
# cmake -DSPIRV_VAL=<spirv-val> -DSPIRV_DIS=<spirv-dis>
#       "-DMODULES=<a.spv>|<env>|<execution model>;..." -P hlsl_stages_test.cmake
list(LENGTH MODULES n)
if(n EQUAL 0)
  message(FATAL_ERROR "no HLSL modules to check")
endif()
foreach(entry IN LISTS MODULES)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 spv)
  list(GET parts 1 env)
  list(GET parts 2 model)
  if(NOT EXISTS "${spv}")
    message(FATAL_ERROR "${spv} was not built")
  endif()
  execute_process(COMMAND "${SPIRV_VAL}" --target-env "${env}" "${spv}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "spirv-val --target-env ${env} rejected ${spv}")
  endif()
  execute_process(COMMAND "${SPIRV_DIS}" "${spv}" OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT text MATCHES "OpEntryPoint ${model} %[A-Za-z_0-9]+ \"main\"")
    message(FATAL_ERROR "${spv} has no ${model} entry point named main")
  endif()
  # It was compiled through onb.hlsl (the HLSL front end inlines every call,
  # so the module keeps no onb_ names; glslang's depfile lists the include).
  file(READ "${spv}.d" deps)
  if(NOT deps MATCHES "/onb\\.hlsl")
    message(FATAL_ERROR "${spv} was not compiled through onb.hlsl (${spv}.d: ${deps})")
  endif()
  message(STATUS "${spv}: ${model}, valid for ${env}")
endforeach()
message(STATUS "onb.hlsl: ${n} HLSL modules valid, each in its stage")
