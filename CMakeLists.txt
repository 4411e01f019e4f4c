cmake_minimum_required(VERSION 3.18)
project(tfem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests, the example and the tools are for tfem's own build; a project that adds tfem with
# add_subdirectory() gets the generator and the runtime only (it can switch them on).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(tfem_is_top_level ON)
else()
  set(tfem_is_top_level OFF)
endif()
option(TFEM_BUILD_TESTS "Build the test suite" ${tfem_is_top_level})
option(TFEM_BUILD_EXAMPLES "Build the example app" ${tfem_is_top_level})
option(TFEM_BUILD_TOOLS "Build tfem study, bench and stress" ${tfem_is_top_level})
include(GNUInstallDirs)
# Where the example models go when installed (TFEM_MODELS_DIR in tfemConfig.cmake).
set(TFEM_INSTALL_MODELSDIR ${CMAKE_INSTALL_DATADIR}/tfem/models)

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

# tfem_add_stepper() for this build and for a project that adds tfem with add_subdirectory()
# (cmake/TfemStepper.cmake; the function is global, and so are the targets it uses).
include(cmake/TfemStepper.cmake)
# The example models, for the example app wherever it is built from.
set(TFEM_MODELS_DIR ${PROJECT_SOURCE_DIR}/models CACHE INTERNAL "tfem's example models")

# Install: the tfem executable, the runtime headers, the runner `tfem run` builds on, the
# example models and a CMake package (find_package(tfem CONFIG)).
include(CMakePackageConfigHelpers)
set(TFEM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/tfem)
install(EXPORT tfemTargets NAMESPACE tfem:: DESTINATION ${TFEM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/tfemConfig.cmake.in ${PROJECT_BINARY_DIR}/tfemConfig.cmake
                              INSTALL_DESTINATION ${TFEM_INSTALL_CMAKEDIR}
                              PATH_VARS TFEM_INSTALL_MODELSDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tfemConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tfemConfig.cmake ${PROJECT_BINARY_DIR}/tfemConfigVersion.cmake
              cmake/TfemStepper.cmake DESTINATION ${TFEM_INSTALL_CMAKEDIR})
install(DIRECTORY models/ DESTINATION ${TFEM_INSTALL_MODELSDIR} FILES_MATCHING PATTERN "*.toml")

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
