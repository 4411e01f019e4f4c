add_executable(test_faults test_faults.cpp)
target_link_libraries(test_faults PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(test_faults tfem)
target_compile_definitions(test_faults PRIVATE
  TFEM_BINARY="$<TARGET_FILE:tfem>"
  TFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TFEM_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work)
gtest_discover_tests(test_faults PROPERTIES TIMEOUT 300)
