# tfem::batch_stepper (docs/batch.md): W lanes against cg_stepper, lane by lane, on steppers
# generated with BATCH (tfem gen --batch). Built only where xsimd is found (tfem::batch).
# -march=native: the lane types of 4 and 8 doubles need AVX2 / AVX-512 (the scalar stepper it
# is compared with is compiled with the same flags, so both use the same FMA contractions).
if(NOT TARGET tfem::batch)
  message(STATUS "tests/batch: xsimd not found, batch_stepper tests skipped")
  return()
endif()
tfem_add_stepper(batch_pendulum MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.toml K 2 QUADRATURE gauss:2
                 ITERATION fixed-point BATCH 8)
tfem_add_stepper(batch_double_pendulum MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml K 2 QUADRATURE gauss:2
                 ITERATION fixed-point BATCH 8)
tfem_add_stepper(batch_solar_system MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K 2 QUADRATURE gauss:2
                 ITERATION fixed-point BATCH 8)
include(GoogleTest)
# Two builds of the same test: -ffp-contract=off, where every lane must be cg_stepper's bit for
# bit wherever the math functions agree (GCC's default, -ffp-contract=fast, fuses a * b + c
# into FMAs in different places in the scalar and the SIMD code), and the default flags of
# an ordinary build, where the lanes are held to 1e-15 relative per step instead.
foreach(variant exact contracted)
  add_executable(test_batch_stepper_${variant} test_batch_stepper.cpp)
  target_link_libraries(test_batch_stepper_${variant} PRIVATE batch_pendulum batch_double_pendulum batch_solar_system
                                                              tfem::batch GTest::gtest_main)
  target_include_directories(test_batch_stepper_${variant} PRIVATE ${PROJECT_SOURCE_DIR}/generated)
  # -Wno-(maybe-)uninitialized: GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_pd
  # in the rounding intrinsics xsimd's sin reduction uses), a known false positive.
  target_compile_options(test_batch_stepper_${variant} PRIVATE -march=native -Wall -Wextra -Wno-maybe-uninitialized -Wno-uninitialized)
  if(variant STREQUAL "exact")
    target_compile_options(test_batch_stepper_${variant} PRIVATE -ffp-contract=off)
    target_compile_definitions(test_batch_stepper_${variant} PRIVATE TFEM_TEST_BITWISE=1)
  else()
    target_compile_definitions(test_batch_stepper_${variant} PRIVATE TFEM_TEST_BITWISE=0)
  endif()
  gtest_discover_tests(test_batch_stepper_${variant} TEST_PREFIX "${variant}.")
endforeach()

# --simd-stages (tfem/forms/stage_lanes.hpp): the k stage gradients of a sweep in SIMD lanes,
# against the plain header of the same scheme under cg_stepper.
foreach(case double_pendulum:5 pendulum:3 solar_system:2)
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 model)
  list(GET parts 1 k)
  tfem_add_stepper(lanes_${model}_k${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k} QUADRATURE gauss:${k}
                   ITERATION fixed-point SIMD_STAGES)
  tfem_add_stepper(plain_${model}_k${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k} QUADRATURE gauss:${k}
                   ITERATION fixed-point FORM full)
  list(APPEND stage_lane_steppers lanes_${model}_k${k} plain_${model}_k${k})
endforeach()
# discrete-gradient with k points: the energy correction's sweeps in lanes.
tfem_add_stepper(lanes_dg_double_pendulum_k3 MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml K 3
                 QUADRATURE discrete-gradient ITERATION fixed-point SIMD_STAGES)
tfem_add_stepper(plain_dg_double_pendulum_k3 MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml K 3
                 QUADRATURE discrete-gradient ITERATION fixed-point FORM full)
list(APPEND stage_lane_steppers lanes_dg_double_pendulum_k3 plain_dg_double_pendulum_k3)
add_executable(test_stage_lanes test_stage_lanes.cpp)
target_link_libraries(test_stage_lanes PRIVATE ${stage_lane_steppers} tfem::batch GTest::gtest_main)
target_compile_options(test_stage_lanes PRIVATE -march=native -Wall -Wextra -Wno-maybe-uninitialized -Wno-uninitialized)
gtest_discover_tests(test_stage_lanes)
