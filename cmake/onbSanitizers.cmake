# Sanitizer builds (the asan and fuzz presets): onb_sanitized(<target>) links
# tests/sanitizer/runtime.cpp into an executable, which keeps the libraries
# the Vulkan loader unloads mapped and carries the LeakSanitizer suppressions.
# Every executable of ours that can open a Vulkan device calls it, so the
# script tests' `onb` runs see what the gtests see (issue 18).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(onb_supp_file ${PROJECT_SOURCE_DIR}/tests/sanitizer/lsan.supp)
  file(READ ${onb_supp_file} ONB_LSAN_SUPPRESSIONS)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${onb_supp_file})
  configure_file(${PROJECT_SOURCE_DIR}/tests/sanitizer/runtime.cpp.in
                 ${PROJECT_BINARY_DIR}/generated/sanitizer_runtime.cpp @ONLY)
  add_library(onb_sanitizer_runtime OBJECT ${PROJECT_BINARY_DIR}/generated/sanitizer_runtime.cpp)
  target_compile_options(onb_sanitizer_runtime PRIVATE -fno-sanitize=all)
endif()

function(onb_sanitized target)
  if(TARGET onb_sanitizer_runtime)
    target_link_libraries(${target} PRIVATE onb_sanitizer_runtime)
    # A PIE exports nothing by default; both must be found by name.
    target_link_options(${target} PRIVATE "LINKER:--export-dynamic-symbol=dlclose"
                        "LINKER:--export-dynamic-symbol=__lsan_default_suppressions"
                        "LINKER:--export-dynamic-symbol=__lsan_default_options")
  endif()
endfunction()
