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
