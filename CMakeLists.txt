cmake_minimum_required(VERSION 3.25)
project(onb VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Orthonormal bases from one unit vector: GLSL include, GLM reference, Vulkan compute checks")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ONB_BUILD_TESTS "Build the test suite" ON)
option(ONB_WERROR "Treat compiler warnings as errors" OFF)

include(GNUInstallDirs)
find_package(glm REQUIRED)
find_package(VulkanHeaders CONFIG QUIET)
find_package(CLI11 CONFIG REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

# The header-only GLM reference, for this project and for users (onb::onb).
add_library(onb INTERFACE)
add_library(onb::onb ALIAS onb)
target_include_directories(onb INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(onb INTERFACE glm::glm)

# Flags for everything compiled here: the reference must not contract a*b+c
# into fma, or it stops matching a driver that does not either.
add_library(onb_flags INTERFACE)
target_compile_options(onb_flags INTERFACE -ffp-contract=off -Wall -Wextra $<$<BOOL:${ONB_WERROR}>:-Werror>)

# --- Shaders: GLSL -> SPIR-V with glslangValidator, validated with spirv-val.
set(ONB_GLSL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
set(ONB_SPIRV_ENV vulkan1.2)
set(ONB_SPIRV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spirv)
file(MAKE_DIRECTORY ${ONB_SPIRV_DIR})

function(onb_compile_shader src out_var)
  get_filename_component(name ${src} NAME)
  set(spv ${ONB_SPIRV_DIR}/${name}.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env ${ONB_SPIRV_ENV} -I${ONB_GLSL_DIR}
            --depfile ${spv}.d ${src} -o ${spv}
    COMMAND ${SPIRV_VAL} --target-env ${ONB_SPIRV_ENV} ${spv}
    MAIN_DEPENDENCY ${src}
    DEPFILE ${spv}.d
    COMMENT "SPIR-V ${name} (glslangValidator, spirv-val)"
    VERBATIM)
  set(${out_var} ${spv} PARENT_SCOPE)
endfunction()

# Every compute kernel in shaders/ is compiled and embedded in the host.
file(GLOB ONB_KERNELS CONFIGURE_DEPENDS ${ONB_GLSL_DIR}/*.comp)
set(kernel_spv)
foreach(k IN LISTS ONB_KERNELS)
  onb_compile_shader(${k} spv)
  list(APPEND kernel_spv ${spv})
endforeach()
# Not run: they prove onb.glsl compiles in other stages.
set(stage_spv)
foreach(s onb_shading.vert onb_shading.frag onb_shading.rchit)
  onb_compile_shader(${ONB_GLSL_DIR}/stages/${s} spv)
  list(APPEND stage_spv ${spv})
endforeach()
add_custom_target(onb_stage_shaders ALL DEPENDS ${stage_spv})

set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${gen}/spirv.cpp ${gen}/spirv.hpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${gen}/spirv.cpp -DHEADER=${gen}/spirv.hpp "-DINPUTS=${kernel_spv}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_spirv.cmake
  DEPENDS ${kernel_spv} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_spirv.cmake
  COMMENT "Embedding SPIR-V kernels"
  VERBATIM)

# --- The host: device layer, vector sets, runner, reports.
add_library(onb_core STATIC
  src/device.cpp
  src/vectors.cpp
  src/runner.cpp
  src/tolerance.cpp
  src/check.cpp
  ${gen}/spirv.cpp)
target_include_directories(onb_core PUBLIC src ${gen})
target_link_libraries(onb_core PUBLIC onb::onb onb_flags PRIVATE ${CMAKE_DL_LIBS})
if(TARGET Vulkan::Headers)
  target_link_libraries(onb_core PRIVATE Vulkan::Headers)
endif()
# Vulkan-Hpp loads libvulkan at run time, so a missing loader is an error
# message, not a failure to start.
target_compile_definitions(onb_core PRIVATE VULKAN_HPP_DISPATCH_LOADER_DYNAMIC=1)

add_executable(onb_cli src/main.cpp src/cmd_basic.cpp)
set_target_properties(onb_cli PROPERTIES OUTPUT_NAME onb)
target_link_libraries(onb_cli PRIVATE onb_core CLI11::CLI11)
target_compile_definitions(onb_cli PRIVATE ONB_VERSION="${PROJECT_VERSION}")

if(ONB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ===== onb bench (issue 4): `onb bench` and the CPU benchmark it runs. =====
find_package(nlohmann_json REQUIRED)
target_sources(onb_cli PRIVATE src/bench.cpp src/cmd_bench.cpp)
target_link_libraries(onb_cli PRIVATE nlohmann_json::nlohmann_json)
# tools/cpubench, built once per compiler as its own project (one CMake build
# has one compiler). Nothing is downloaded: both use Debian's packages.
include(ExternalProject)
set(ONB_CPUBENCH_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpubench)
find_program(ONB_GXX NAMES g++ g++-12)
find_program(ONB_CLANGXX NAMES clang++ clang++-14)
foreach(c gcc clang)
  if(c STREQUAL "gcc")
    set(cxx ${ONB_GXX})
  else()
    set(cxx ${ONB_CLANGXX})
  endif()
  if(NOT cxx)
    message(STATUS "onb bench: no ${c} C++ compiler, its CPU benchmark is left out")
    continue()
  endif()
  ExternalProject_Add(onb_cpubench_${c}
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tools/cpubench
    BINARY_DIR ${ONB_CPUBENCH_DIR}/${c}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${cxx} -DONB_SRC=${CMAKE_CURRENT_SOURCE_DIR}/src -DONB_WERROR=${ONB_WERROR}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON  # the sub-build tracks its own sources; this only asks it
    USES_TERMINAL_BUILD OFF)
  add_dependencies(onb_cli onb_cpubench_${c})
endforeach()
target_compile_definitions(onb_cli PRIVATE ONB_CPUBENCH_DIR="${ONB_CPUBENCH_DIR}")
# ===== end onb bench =====
