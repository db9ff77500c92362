find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(onb_tests
  test_reference.cpp
  test_vectors.cpp
  test_device.cpp)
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
