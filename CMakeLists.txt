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

# Studies and benchmarks (not tests; `tfem study|bench|stress`).
if(TFEM_BUILD_TOOLS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
  foreach(tool study stress)
    if(EXISTS ${PROJECT_SOURCE_DIR}/${tool}/CMakeLists.txt)
      add_subdirectory(${tool})
    endif()
  endforeach()
endif()

if(TFEM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
