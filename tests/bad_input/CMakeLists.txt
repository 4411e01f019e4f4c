# Bad input end to end (tests/bad_input/*.toml and command_lines.txt, run through the
# real `tfem` under timeout(1)) and the determinism of `tfem run`.
add_executable(test_bad_input test_bad_input.cpp)
target_link_libraries(test_bad_input PRIVATE GTest::gtest)
add_dependencies(test_bad_input tfem)
target_compile_definitions(test_bad_input PRIVATE
  TFEM_BINARY="$<TARGET_FILE:tfem>"
  TFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TFEM_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work)
# The test binary lists one test per corpus file and command line, read from the source
# tree; it is rebuilt (and its tests rediscovered) when a case is added or changed.
file(GLOB bad_input_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.toml ${CMAKE_CURRENT_SOURCE_DIR}/command_lines.txt)
set_property(SOURCE test_bad_input.cpp APPEND PROPERTY OBJECT_DEPENDS ${bad_input_cases})
gtest_discover_tests(test_bad_input PROPERTIES TIMEOUT 600)
