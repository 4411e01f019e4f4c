# Runtime tests against a hand-written pendulum scheme (mock_pendulum_k1_midpoint.hpp).
# Expects GTest to be found by the including project (find_package(GTest)).
set(TFEM_MOCK_SCHEME_HEADER ${CMAKE_CURRENT_SOURCE_DIR}/mock_pendulum_k1_midpoint.hpp)

add_executable(test_runtime test_runtime.cpp test_fixed_size_lu.cpp)
target_link_libraries(test_runtime PRIVATE tfem_runtime GTest::gtest_main)
target_compile_options(test_runtime PRIVATE -Wall -Wextra)
# The sanitized build (tools/test-sanitized.sh) tests fixed_size_lu at fewer sizes: each
# unrolled size is its own set of template instances, slow to compile under ASan/UBSan.
option(TFEM_LU_TEST_FEW_SIZES "Test fixed_size_lu at a subset of the sizes (faster to compile)" OFF)
if(TFEM_LU_TEST_FEW_SIZES)
  set_property(SOURCE test_fixed_size_lu.cpp APPEND PROPERTY COMPILE_DEFINITIONS TFEM_LU_TEST_FEW_SIZES)
endif()
include(GoogleTest)
gtest_discover_tests(test_runtime)

# The Boost.Odeint adaptor (tfem/odeint.hpp, the one runtime header that includes Boost),
# driven by odeint's loops on a committed generated header, against the exact pendulum
# (tests/numerics/pendulum_exact.hpp, Boost.Math). Boost is header-only here; the numerics
# tests need it already (Boost.Math), hence REQUIRED.
find_package(Boost 1.70 REQUIRED)
add_executable(test_odeint test_odeint.cpp)
target_include_directories(test_odeint PRIVATE ${PROJECT_SOURCE_DIR}/generated ${PROJECT_SOURCE_DIR}/tests/numerics)
target_link_libraries(test_odeint PRIVATE tfem_runtime Boost::headers GTest::gtest_main)
target_compile_options(test_odeint PRIVATE -Wall -Wextra)
gtest_discover_tests(test_odeint)

# The runner built for the same scheme, as `tfem run` would: a smoke test of the runner
# library with a scheme translation unit.
add_executable(tfem_runner_mock ${PROJECT_SOURCE_DIR}/runtime/runner/scheme_main.cpp)
target_link_libraries(tfem_runner_mock PRIVATE tfem_runtime tfem_runner)
target_compile_definitions(tfem_runner_mock PRIVATE
  TFEM_SCHEME_HEADER="${TFEM_MOCK_SCHEME_HEADER}"
  TFEM_SCHEME=tfem_generated::pendulum_k1_midpoint::scheme)
add_test(NAME runner_mock.runs
         COMMAND tfem_runner_mock --h 0.1 --T 8 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/runner_mock_out)
add_test(NAME runner_mock.rejects_bad_step COMMAND tfem_runner_mock --h -1 --T 8 --quiet)
set_tests_properties(runner_mock.rejects_bad_step PROPERTIES WILL_FAIL TRUE)

# The runtime refuses -ffast-math at compile time (cg_stepper.hpp): the compile must fail
# with that message, not for any other reason.
add_test(NAME runtime.refuses_fast_math
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -ffast-math -fsyntax-only -I${PROJECT_SOURCE_DIR}/runtime
                 -I${EIGEN3_INCLUDE_DIR} -x c++ ${PROJECT_SOURCE_DIR}/runtime/tfem/cg_stepper.hpp)
set_tests_properties(runtime.refuses_fast_math PROPERTIES PASS_REGULAR_EXPRESSION "needs IEEE arithmetic")
