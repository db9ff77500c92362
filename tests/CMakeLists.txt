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

# ===== onb bench (issue 4): runs, writes valid JSON, charts; not timed. =====
add_test(NAME bench_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_test.sh run $<TARGET_FILE:onb_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/bench_test)
add_test(NAME bench_chart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_test.sh chart ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/bench_test)
set_tests_properties(bench_quick PROPERTIES TIMEOUT 300 FIXTURES_SETUP onb_bench_json)
set_tests_properties(bench_chart PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED onb_bench_json)
# ===== end onb bench =====
