# libFuzzer targets (ONB_FUZZ=ON, clang only; the `fuzz` preset): the
# vector-file reader, the .npy reader and the flag parser, with ASan and
# UBSan. The preset instruments all our code (-fsanitize=fuzzer-no-link); only
# these link the fuzzer's main. run_fuzz.sh runs them for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ONB_FUZZ needs clang++ (libFuzzer); use `cmake --preset fuzz`")
endif()

set(onb_fuzz_link -fsanitize=fuzzer,address,undefined)

add_executable(fuzz_vectors fuzz_vectors.cpp)
target_link_libraries(fuzz_vectors PRIVATE onb_io)
target_link_options(fuzz_vectors PRIVATE ${onb_fuzz_link})

add_executable(fuzz_npy fuzz_npy.cpp)
target_link_libraries(fuzz_npy PRIVATE onb_io)
target_link_options(fuzz_npy PRIVATE ${onb_fuzz_link})

# The command line without main(): every source of onb_cli except main.cpp,
# so subcommands added to onb_cli are fuzzed too.
get_target_property(onb_cli_sources onb_cli SOURCES)
set(fuzz_cli_sources)
foreach(s IN LISTS onb_cli_sources)
  if(NOT s MATCHES "main\\.cpp$")
    if(NOT IS_ABSOLUTE ${s})
      set(s ${PROJECT_SOURCE_DIR}/${s})
    endif()
    list(APPEND fuzz_cli_sources ${s})
  endif()
endforeach()
add_executable(fuzz_cli fuzz_cli.cpp ${fuzz_cli_sources})
# Built as onb_cli is: its libraries and definitions.
get_target_property(onb_cli_libraries onb_cli LINK_LIBRARIES)
get_target_property(onb_cli_definitions onb_cli COMPILE_DEFINITIONS)
target_link_libraries(fuzz_cli PRIVATE ${onb_cli_libraries})
target_compile_definitions(fuzz_cli PRIVATE ${onb_cli_definitions})
target_link_options(fuzz_cli PRIVATE ${onb_fuzz_link})
# onb_study and onb_gpu are here only for the subcommands' actions, which
# fuzz_cli links but never runs (no subcommand runs, no device is opened):
# unoptimised, they compile faster (clang with the preset's sanitizers, CPU
# seconds at -O2 -> -O0, load ~1: bench_machine.cpp 15.6 -> 6.9, device.cpp
# 8.6 -> 4.7, accuracy.cpp 7.9 -> 4.9; render.cpp 10.1 -> 5.8 at load ~8).
# Still instrumented, should a parse ever reach them.
# onb_io (the readers fuzz_vectors and fuzz_npy run) keeps the preset's -O2.
target_compile_options(onb_study PRIVATE -O0)
target_compile_options(onb_gpu PRIVATE -O0)

add_custom_target(onb_fuzz DEPENDS fuzz_vectors fuzz_npy fuzz_cli)
