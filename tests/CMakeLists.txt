find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(onb_tests
  test_reference.cpp
  test_vectors.cpp
  test_device.cpp
  test_accuracy.cpp
  test_tolerance.cpp)
target_link_libraries(onb_tests PRIVATE onb_core GTest::gtest_main)
# Device tests run on lavapipe with the validation layer on.
gtest_discover_tests(onb_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "ONB_TEST_VALIDATION=1")

# The command line as a user runs it.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:onb_cli>
                  ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Every module the build made passes spirv-val (the build runs it too; this
# makes it visible as a test).
add_test(NAME spirv_val COMMAND ${CMAKE_COMMAND} -DSPIRV_VAL=${SPIRV_VAL} -DDIR=${ONB_SPIRV_DIR}
                        -DENV=${ONB_SPIRV_ENV} -P ${CMAKE_CURRENT_SOURCE_DIR}/spirv_val.cmake)

# --- Stability reports (issue 3): onb disc, seams, bad-inputs, and the charts.
add_executable(onb_stability_tests test_stability.cpp)
target_link_libraries(onb_stability_tests PRIVATE onb_core GTest::gtest_main)
gtest_discover_tests(onb_stability_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "ONB_TEST_VALIDATION=1")
# The charts use Debian's python3-matplotlib, so the system interpreter.
find_program(ONB_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ONB_SYSTEM_PYTHON3)
  find_package(Python3 COMPONENTS Interpreter)
  set(ONB_SYSTEM_PYTHON3 ${Python3_EXECUTABLE})
endif()
add_test(NAME stability_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability_cli_test.sh $<TARGET_FILE:onb_cli>
                 ${ONB_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/charts.py)
# --- end stability
# --- onb as other projects take it in (install, package, subproject).
set(onb_prefix ${CMAKE_CURRENT_BINARY_DIR}/install-prefix)
add_test(NAME install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${onb_prefix} -DCONFIG=$<CONFIG>
                 -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install PROPERTIES FIXTURES_SETUP onb_installed)

add_test(NAME installed_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_cli_test.sh ${onb_prefix})
set_tests_properties(installed_cli PROPERTIES FIXTURES_REQUIRED onb_installed)

# onb_add_shaders' build step on its own: a module failing validation is removed.
add_test(NAME shader_step
         COMMAND ${CMAKE_COMMAND} -DSTEP=${PROJECT_SOURCE_DIR}/cmake/onbShaders.cmake -DGLSLANG=${GLSLANG_VALIDATOR}
                 -DSPIRV_VAL=${SPIRV_VAL} -DENV=${ONB_SPIRV_ENV} -DGLSL_DIR=${ONB_GLSL_DIR}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/shading_frames.comp
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/shader-step -P ${CMAKE_CURRENT_SOURCE_DIR}/shader_step_test.cmake)

# tests/consumer, built against the installed package and as a subproject,
# then run on lavapipe with the validation layer on.
foreach(via package subdirectory fetchcontent)
  add_test(NAME consumer_${via}
           COMMAND ${CMAKE_COMMAND} -DVIA=${via} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-${via} "-DGENERATOR=${CMAKE_GENERATOR}"
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=$<CONFIG> -DWERROR=${ONB_WERROR}
                   -DPREFIX=${onb_prefix} -DONB_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  # One consumer build at a time: each already builds with two jobs.
  set_tests_properties(consumer_${via} PROPERTIES ENVIRONMENT "ONB_TEST_VALIDATION=1"
                       RESOURCE_LOCK onb_consumer_build TIMEOUT 300)
endforeach()
set_tests_properties(consumer_package PROPERTIES FIXTURES_REQUIRED onb_installed)

# --- onb.glsl under other compilers and include directives.
find_program(GLSLC glslc)
add_test(NAME glslc
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/glslc_test.sh "${GLSLC}" ${SPIRV_VAL} ${ONB_SPIRV_ENV} ${ONB_GLSL_DIR}
                 ${ONB_KERNELS} ${ONB_GLSL_DIR}/stages/onb_shading.vert ${ONB_GLSL_DIR}/stages/onb_shading.frag
                 ${ONB_GLSL_DIR}/stages/onb_shading.rchit ${CMAKE_CURRENT_SOURCE_DIR}/consumer/shading_frames.comp)
add_test(NAME arb_include
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/arb_include_test.sh ${GLSLANG_VALIDATOR} "${GLSLC}" ${SPIRV_VAL}
                 ${ONB_SPIRV_ENV} ${ONB_GLSL_DIR})
set_tests_properties(glslc arb_include PROPERTIES SKIP_RETURN_CODE 77)
