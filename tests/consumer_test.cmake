# Builds tests/consumer against onb one way and runs it on lavapipe (and SwiftShader).
# cmake -DVIA=package|subdirectory|fetchcontent -DCONSUMER_DIR=<tests/consumer>
#       -DWORK_DIR=<fresh build folder> -DGENERATOR=<gen> -DCXX_COMPILER=<c++> -DBUILD_TYPE=<cfg>
#       -DWERROR=ON|OFF [-DPREFIX=<installed onb> (package)] [-DONB_SOURCE_DIR=<onb> (the others)]
#       [-DSWIFTSHADER_ICD=<vk_swiftshader_icd.json>]
#       -P consumer_test.cmake
file(REMOVE_RECURSE "${WORK_DIR}")

set(via_args "-DONB_CONSUMER_VIA=${VIA}")
if(VIA STREQUAL "package")
  # Only the prefix under test, never a user's or the system's onb.
  list(APPEND via_args "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
       -DCMAKE_FIND_PACKAGE_NO_SYSTEM_PACKAGE_REGISTRY=ON)
else()
  list(APPEND via_args "-DONB_SOURCE_DIR=${ONB_SOURCE_DIR}")
endif()
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${WORK_DIR}" -G "${GENERATOR}"
          "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
          "-DCMAKE_COMPILE_WARNING_AS_ERROR=${WERROR}" ${via_args}
  COMMAND_ERROR_IS_FATAL ANY)

if(VIA STREQUAL "package")
  file(STRINGS "${WORK_DIR}/CMakeCache.txt" found REGEX "^onb_DIR:")
  if(NOT found STREQUAL "onb_DIR:PATH=${PREFIX}/share/cmake/onb")
    message(FATAL_ERROR "found the wrong onb: '${found}', expected ${PREFIX}/share/cmake/onb")
  endif()
endif()

function(build out_var)
  execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}" --config "${BUILD_TYPE}" -j 2
                  OUTPUT_VARIABLE log ERROR_VARIABLE log RESULT_VARIABLE rc)
  message("${log}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the consumer failed")
  endif()
  set(${out_var} "${log}" PARENT_SCOPE)
endfunction()
# The consumer's three shaders: GLSL compute, HLSL compute, HLSL pixel.
set(shaders "shading_frames.comp" "shading_frames.comp.hlsl" "shade_ps.hlsl")
build(log)
foreach(s IN LISTS shaders)
  if(NOT log MATCHES "onb_add_shaders: ${s} -> ")
    message(FATAL_ERROR "the first build did not compile ${s}")
  endif()
endforeach()

if(VIA STREQUAL "package")
  # The depfile at work: a build with nothing changed leaves the shader
  # alone; a newer onb.glsl (the prefix's own copy, so the source tree is
  # untouched) recompiles it.
  build(log)
  if(log MATCHES "onb_add_shaders: ")
    message(FATAL_ERROR "a build with nothing changed recompiled a shader")
  endif()
  execute_process(COMMAND "${CMAKE_COMMAND}" -E sleep 1.1) # mtimes may count whole seconds
  file(TOUCH "${PREFIX}/share/onb/glsl/onb.glsl")
  build(log)
  if(NOT log MATCHES "onb_add_shaders: shading_frames.comp -> " OR log MATCHES "onb_add_shaders: [a-z_.]+\\.hlsl -> ")
    message(FATAL_ERROR "touching onb.glsl did not recompile shading_frames.comp alone (depfile)")
  endif()
  # The same for onb.hlsl and the two HLSL shaders.
  execute_process(COMMAND "${CMAKE_COMMAND}" -E sleep 1.1)
  file(TOUCH "${PREFIX}/share/onb/hlsl/onb.hlsl")
  build(log)
  if(NOT log MATCHES "onb_add_shaders: shading_frames.comp.hlsl -> " OR NOT log MATCHES "onb_add_shaders: shade_ps.hlsl -> "
     OR log MATCHES "onb_add_shaders: shading_frames.comp -> ")
    message(FATAL_ERROR "touching onb.hlsl did not recompile the HLSL shaders alone (depfile)")
  endif()
endif()

set(program "${WORK_DIR}/onb_consumer")
if(NOT EXISTS "${program}")
  set(program "${WORK_DIR}/${BUILD_TYPE}/onb_consumer") # multi-config generators
endif()
# On lavapipe, then (with SWIFTSHADER_ICD, the loader's list replaced by it) on
# SwiftShader: the consumer takes the first CPU device it is shown, as a user's
# program would, and must name the driver it ran on.
function(run_consumer what driver_files device_pattern)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env ${driver_files} "${program}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "onb_consumer (${VIA}, ${what}) exited ${rc}")
  endif()
  # It ran both kernels, GLSL and HLSL.
  foreach(spv shading_frames.comp.spv shading_frames.comp.hlsl.spv)
    if(NOT out MATCHES "onb_consumer on ${device_pattern}[^\n]*/${spv}: [0-9]+ samples, 0 mismatches")
      message(FATAL_ERROR "onb_consumer (${VIA}, ${what}) did not run ${spv} on ${device_pattern} without mismatches")
    endif()
  endforeach()
endfunction()
run_consumer(lavapipe "" "llvmpipe")
if(SWIFTSHADER_ICD)
  run_consumer(swiftshader "VK_DRIVER_FILES=${SWIFTSHADER_ICD}" "SwiftShader")
endif()
