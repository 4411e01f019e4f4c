cmake_minimum_required(VERSION 3.18)
project(tfem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TFEM_BUILD_TESTS "Build the test suite" ON)
option(TFEM_BUILD_EXAMPLES "Build the example app" ON)
option(TFEM_BUILD_TOOLS "Build tfem study, bench and stress" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)

if(TFEM_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(runtime)
add_subdirectory(generator)
if(TFEM_FUZZ)
  add_subdirectory(fuzz)
endif()

# tfem_add_stepper() for this build and for users (cmake/TfemStepper.cmake).
set(TFEM_EXECUTABLE $<TARGET_FILE:tfem>)
include(cmake/TfemStepper.cmake)

if(TFEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# Studies and benchmarks (not tests; `tfem study|bench|stress`). Not part of the default
# build: `tfem study|bench|stress` builds its program on first use (and whenever its
# sources changed); `cmake --build build --target tools` builds them all.
if(TFEM_BUILD_TOOLS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench EXCLUDE_FROM_ALL)
  endif()
  foreach(tool study stress)
    if(EXISTS ${PROJECT_SOURCE_DIR}/${tool}/CMakeLists.txt)
      add_subdirectory(${tool} EXCLUDE_FROM_ALL)
    endif()
  endforeach()
  add_custom_target(tools)
  foreach(t tfem_study tfem_stress tfem_bench bench_step bench_wp_profile bench_handwritten_profile)
    if(TARGET ${t})
      add_dependencies(tools ${t})
    endif()
  endforeach()
endif()

if(TFEM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
