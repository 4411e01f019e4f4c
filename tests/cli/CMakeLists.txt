# End-to-end tests of the `tfem` binary. The first run compiles a stepper
# (~15 s); the cache under the build tree makes later runs immediate.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(test_cli tfem)
target_compile_definitions(test_cli PRIVATE
  TFEM_BINARY="$<TARGET_FILE:tfem>"
  TFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TFEM_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work)
gtest_discover_tests(test_cli PROPERTIES TIMEOUT 300)
