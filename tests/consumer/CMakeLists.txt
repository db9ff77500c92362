# A small project outside onb that uses it as a renderer would: its own
# compute shader includes onb.glsl, its HLSL twin onb.hlsl (both compiled by
# onb_add_shaders), its own Vulkan host runs both, and onb's GLM headers
# (onb::onb) check the results. An HLSL pixel shader is compiled too.
# onb's test suite builds it each way a user can take onb in:
#   -DONB_CONSUMER_VIA=package       find_package(onb) from an installed prefix (CMAKE_PREFIX_PATH)
#   -DONB_CONSUMER_VIA=subdirectory  add_subdirectory(<ONB_SOURCE_DIR>)
#   -DONB_CONSUMER_VIA=fetchcontent  FetchContent from the local path <ONB_SOURCE_DIR>
cmake_minimum_required(VERSION 3.20)
project(onb_consumer LANGUAGES CXX)

set(ONB_CONSUMER_VIA package CACHE STRING "How to take onb in: package, subdirectory or fetchcontent")
set(ONB_SOURCE_DIR "" CACHE PATH "onb's source tree, for subdirectory and fetchcontent")

if(ONB_CONSUMER_VIA STREQUAL "package")
  # 0.1: the version this was written against; SameMajorVersion accepts any 0.x from 0.1 on.
  find_package(onb 0.1 CONFIG REQUIRED)
elseif(ONB_CONSUMER_VIA STREQUAL "subdirectory")
  # EXCLUDE_FROM_ALL: build only what this project uses from onb.
  add_subdirectory(${ONB_SOURCE_DIR} onb EXCLUDE_FROM_ALL)
elseif(ONB_CONSUMER_VIA STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(onb SOURCE_DIR ${ONB_SOURCE_DIR})
  FetchContent_MakeAvailable(onb)
else()
  message(FATAL_ERROR "ONB_CONSUMER_VIA is '${ONB_CONSUMER_VIA}': use package, subdirectory or fetchcontent")
endif()
if(NOT EXISTS "${ONB_GLSL_DIR}/onb.glsl")
  message(FATAL_ERROR "onb gave ONB_GLSL_DIR '${ONB_GLSL_DIR}', which has no onb.glsl")
endif()
if(NOT EXISTS "${ONB_HLSL_DIR}/onb.hlsl")
  message(FATAL_ERROR "onb gave ONB_HLSL_DIR '${ONB_HLSL_DIR}', which has no onb.hlsl")
endif()
if(NOT EXISTS "${ONB_WGSL_DIR}/onb.wgsl")
  message(FATAL_ERROR "onb gave ONB_WGSL_DIR '${ONB_WGSL_DIR}', which has no onb.wgsl")
endif()

find_package(Vulkan REQUIRED)

add_executable(onb_consumer main.cpp)
target_link_libraries(onb_consumer PRIVATE onb::onb Vulkan::Vulkan)
# The GLM reference matches lavapipe bit for bit only if a*b+c is not fused.
target_compile_options(onb_consumer PRIVATE -ffp-contract=off -Wall -Wextra)

onb_add_shaders(onb_consumer SOURCES shading_frames.comp OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/spirv)
get_target_property(consumer_spirv onb_consumer ONB_SPIRV_FILES)
target_compile_definitions(onb_consumer PRIVATE CONSUMER_SPIRV="${consumer_spirv}")
# HLSL: the compute kernel's stage and entry (comp, main) from its compound
# suffix, at the HLSL default target (vulkan1.1); the pixel shader's from
# STAGE and ENTRY.
onb_add_shaders(onb_consumer SOURCES shading_frames.comp.hlsl OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/spirv)
onb_add_shaders(onb_consumer SOURCES shade_ps.hlsl STAGE frag ENTRY shade TARGET_ENV vulkan1.2
                OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/spirv)
target_compile_definitions(onb_consumer PRIVATE
  CONSUMER_HLSL_SPIRV="${CMAKE_CURRENT_BINARY_DIR}/spirv/shading_frames.comp.hlsl.spv")
