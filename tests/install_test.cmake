# Installs the build into a fresh prefix, as a user would, and checks what
# came out: the headers, onb.glsl, onb.hlsl, onb.wgsl, the onb command and the CMake package.
# cmake -DBUILD_DIR=<build> -DPREFIX=<prefix> -DCONFIG=<cfg> -DVERSION=<project version> -P install_test.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}" --config "${CONFIG}"
                OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)

foreach(f include/onb/onb.hpp include/onb/method.hpp include/onb/metrics.hpp share/onb/glsl/onb.glsl
          share/onb/hlsl/onb.hlsl share/onb/hlsl/onb_tangent.hlsl share/onb/wgsl/onb.wgsl
          share/onb/wgsl/onb_tangent.wgsl bin/onb
          share/cmake/onb/onbConfig.cmake share/cmake/onb/onbConfigVersion.cmake share/cmake/onb/onbTargets.cmake
          share/cmake/onb/onbShaders.cmake)
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# The kernels' method switch is not part of the public include.
# Nor is the WGSL check's harness, nor its tool.
foreach(f share/onb/glsl/onb_method.glsl share/onb/hlsl/onb_method.hlsl share/onb/glsl/onb.hlsl
          share/onb/wgsl/harness.wgsl bin/onb_wgsl)
  if(EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "${f} was installed")
  endif()
endforeach()
# Nothing of the build tree may leak into the package.
file(GLOB package_files "${PREFIX}/share/cmake/onb/*.cmake")
foreach(f IN LISTS package_files)
  file(READ "${f}" text)
  string(FIND "${text}" "${BUILD_DIR}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "${f} names the build folder ${BUILD_DIR}")
  endif()
endforeach()

# The version file, asked the way find_package(onb <version>) asks it.
function(compatible requested out_var)
  set(PACKAGE_FIND_VERSION ${requested})
  string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" _ "${requested}")
  set(PACKAGE_FIND_VERSION_MAJOR ${CMAKE_MATCH_1})
  set(PACKAGE_FIND_VERSION_MINOR ${CMAKE_MATCH_2})
  include("${PREFIX}/share/cmake/onb/onbConfigVersion.cmake")
  if(NOT PACKAGE_VERSION STREQUAL VERSION)
    message(FATAL_ERROR "onbConfigVersion.cmake says ${PACKAGE_VERSION}, the project is ${VERSION}")
  endif()
  set(${out_var} ${PACKAGE_VERSION_COMPATIBLE} PARENT_SCOPE)
endfunction()
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" _ "${VERSION}")
set(major ${CMAKE_MATCH_1})
set(minor ${CMAKE_MATCH_2})
math(EXPR next_major "${major} + 1")
math(EXPR next_minor "${minor} + 1")
foreach(case "${VERSION};TRUE" "${major}.0;TRUE" "${major}.${next_minor};FALSE" "${next_major}.0;FALSE")
  list(GET case 0 requested)
  list(GET case 1 expected)
  compatible(${requested} got)
  if((got AND NOT expected) OR (NOT got AND expected))
    message(FATAL_ERROR "find_package(onb ${requested}) against ${VERSION}: compatible=${got}, expected ${expected}")
  endif()
endforeach()
message(STATUS "installed into ${PREFIX}; version file: SameMajorVersion ${VERSION}")
