# tools/cpubench — the GLM reference's methods in a plain loop, timed with
# Google Benchmark. Its own project because one CMake build has one compiler:
# the main build configures it once with g++ and once with clang++
# (ExternalProject, see the bench block of ../../CMakeLists.txt), and
# `onb bench` runs the binaries and folds their JSON into its own.
cmake_minimum_required(VERSION 3.25)
project(onb_cpubench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Only the flags below decide the code: no build type's -O2 -g on top.
set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
set(CMAKE_CXX_FLAGS_RELEASE "-DNDEBUG" CACHE STRING "" FORCE)

set(ONB_SRC "" CACHE PATH "the onb src/ folder (onb/*.hpp, vectors/random.hpp)")
option(ONB_WERROR "Treat compiler warnings as errors" OFF)
find_package(glm REQUIRED)
find_package(benchmark REQUIRED)

# Scalar: no loop or SLP vectoriser. Vectorised: whatever the host CPU has.
# Both keep a*b+c unfused, as the reference and lavapipe do, so every build
# computes the same frames.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(scalar_flags -O3 -fno-vectorize -fno-slp-vectorize)
else()
  set(scalar_flags -O3 -fno-tree-vectorize)
endif()
set(vec_flags -O3 -march=native)

foreach(variant scalar vec)
  add_executable(cpubench_${variant} cpubench.cpp)
  target_include_directories(cpubench_${variant} PRIVATE ${ONB_SRC})
  target_compile_options(cpubench_${variant} PRIVATE ${${variant}_flags} -ffp-contract=off -Wall -Wextra
                         $<$<BOOL:${ONB_WERROR}>:-Werror>)
  list(JOIN ${variant}_flags " " flags_text)
  target_compile_definitions(cpubench_${variant} PRIVATE
    "ONB_CPUBENCH_FLAGS=\"${flags_text} -ffp-contract=off\""
    "ONB_CPUBENCH_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"")
  target_link_libraries(cpubench_${variant} PRIVATE glm::glm benchmark::benchmark)
endforeach()
