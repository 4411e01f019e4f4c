# An app that compiles a generated stepper in: the double pendulum, cG(1) with 3-point
# Gauss. Built here as part of tfem, and on its own against tfem in either of two ways:
#   installed:        cmake -S examples/pendulum_app -B B -DCMAKE_PREFIX_PATH=<tfem prefix>
#   from the sources: cmake -S examples/pendulum_app -B B -DTFEM_SOURCE_DIR=<tfem source tree>
# (tools/test-outside-tree.sh does both, as CI runs them).
cmake_minimum_required(VERSION 3.18)
project(pendulum_app LANGUAGES CXX)

if(NOT TARGET tfem::runtime)
  set(TFEM_SOURCE_DIR "" CACHE PATH "tfem's source tree, to build tfem with this project; empty: find an installed tfem")
  if(TFEM_SOURCE_DIR)
    add_subdirectory(${TFEM_SOURCE_DIR} tfem)
  else()
    find_package(tfem 0.1 CONFIG REQUIRED)
  endif()
endif()

# One line per scheme; TFEM_MODELS_DIR holds the models that come with tfem.
tfem_add_stepper(double_pendulum_gauss3 MODEL ${TFEM_MODELS_DIR}/double_pendulum.toml K 1 QUADRATURE gauss:3)
add_executable(pendulum_app main.cpp)
target_link_libraries(pendulum_app PRIVATE double_pendulum_gauss3)
add_test(NAME example.pendulum_app COMMAND pendulum_app)
