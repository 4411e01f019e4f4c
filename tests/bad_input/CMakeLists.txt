# Bad input end to end (tests/bad_input/*.toml and command_lines.txt, run through the
# real `tfem` under timeout(1)) and the determinism of `tfem run`.
add_executable(test_bad_input test_bad_input.cpp)
target_link_libraries(test_bad_input PRIVATE GTest::gtest_main)
add_dependencies(test_bad_input tfem)
target_compile_definitions(test_bad_input PRIVATE
  TFEM_BINARY="$<TARGET_FILE:tfem>"
  TFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TFEM_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work)
# The cases are read from the source tree when the test binary lists them; PRE_TEST
# discovery does that at ctest time, so a new corpus file needs no rebuild.
gtest_discover_tests(test_bad_input DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600)
