add_executable(bench_step bench_step.cpp)
target_include_directories(bench_step PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(bench_step PRIVATE tfem_runtime benchmark::benchmark)

# bench_step covers every committed stepper of generated/manifest.txt: the list is read
# here (configure time, re-run when the manifest changes), so a new manifest line gets
# its microbenchmark without editing bench_step.cpp.
set(tfem_manifest ${PROJECT_SOURCE_DIR}/generated/manifest.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${tfem_manifest})
file(STRINGS ${tfem_manifest} tfem_manifest_lines REGEX "^[^#]")
set(tfem_manifest_includes "")
set(tfem_manifest_ids "")
foreach(line IN LISTS tfem_manifest_lines)
  separate_arguments(fields UNIX_COMMAND "${line}")
  list(GET fields 0 model_file)
  list(GET fields 1 k)
  list(GET fields 2 quadrature)
  get_filename_component(model ${model_file} NAME_WE)
  string(REGEX REPLACE "[:-]" "_" quadrature_id ${quadrature})
  set(id ${model}_k${k}_${quadrature_id})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/generated/${id}.hpp)
    message(FATAL_ERROR "generated/manifest.txt lists ${line}, but generated/${id}.hpp is missing")
  endif()
  string(APPEND tfem_manifest_includes "#include \"${id}.hpp\"\n")
  string(APPEND tfem_manifest_ids " X(${id})")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bench_step_manifest.hpp
     CONTENT "// Written by bench/CMakeLists.txt from generated/manifest.txt.\n#pragma once\n${tfem_manifest_includes}#define TFEM_MANIFEST_STEPPERS(X)${tfem_manifest_ids}\n")
target_include_directories(bench_step PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# tfem_bench: the work-precision study (`tfem bench`), against Boost.Odeint (headers) and
# SUNDIALS CVODE (libsundials-dev 6.x). Its steppers are generated at build time like a
# user's, from the model files: cG(k) + gauss:k for k = 1..8 (1..6 for the solar system) and
# the k = 1 variants.
find_package(Boost 1.70 QUIET)
find_path(SUNDIALS_CVODE_INCLUDE cvode/cvode.h)
find_library(SUNDIALS_CVODE_LIB sundials_cvode)
find_library(SUNDIALS_NVECSERIAL_LIB sundials_nvecserial)
if(Boost_FOUND AND SUNDIALS_CVODE_INCLUDE AND SUNDIALS_CVODE_LIB AND SUNDIALS_NVECSERIAL_LIB)
  set(wp_steppers "")
  foreach(model pendulum double_pendulum)
    foreach(k 1 2 3 4 5 6 7 8)
      tfem_add_stepper(wp_${model}_k${k}_gauss_${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k} QUADRATURE gauss:${k})
      list(APPEND wp_steppers wp_${model}_k${k}_gauss_${k})
    endforeach()
    foreach(rule midpoint discrete-gradient)
      string(REPLACE "-" "_" rule_id ${rule})
      tfem_add_stepper(wp_${model}_k1_${rule_id} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K 1 QUADRATURE ${rule})
      list(APPEND wp_steppers wp_${model}_k1_${rule_id})
    endforeach()
  endforeach()
  # The double pendulum's higher orders also with their stage gradients in SIMD lanes
  # (SIMD_STAGES, fixed point only: docs/iterations.md), which is why tfem_bench is built for
  # the host's instruction set (below).
  if(TARGET tfem::batch)
    foreach(k 4 5 6 7 8)
      tfem_add_stepper(wp_double_pendulum_k${k}_gauss_${k}_simd MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml
                       K ${k} QUADRATURE gauss:${k} ITERATION fixed-point SIMD_STAGES)
      list(APPEND wp_steppers wp_double_pendulum_k${k}_gauss_${k}_simd)
    endforeach()
  endif()
  # Kepler (e = 0.6) and the outer solar system: Gauss only. The solar system's k = 2 is the
  # stepper of `--only fixed-point` below (each solar system header compiles in ~10 s).
  foreach(k 1 2 3 4 5 6 7 8)
    tfem_add_stepper(wp_kepler_k${k}_gauss_${k} MODEL ${PROJECT_SOURCE_DIR}/models/kepler.toml K ${k} QUADRATURE gauss:${k})
    list(APPEND wp_steppers wp_kepler_k${k}_gauss_${k})
  endforeach()
  # The solar system also in the full form for k >= 3: the eliminated form's momentum update
  # loses ~1e-13 relative per step there (bench/tfem_solar_system.cpp).
  foreach(k 3 4 5 6)
    tfem_add_stepper(wp_solar_system_k${k}_gauss_${k} MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K ${k} QUADRATURE gauss:${k})
    tfem_add_stepper(wp_solar_system_k${k}_gauss_${k}_full MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K ${k} QUADRATURE gauss:${k} FORM full)
    list(APPEND wp_steppers wp_solar_system_k${k}_gauss_${k} wp_solar_system_k${k}_gauss_${k}_full)
  endforeach()
  # ... and the full form's k = 4..6 with SIMD stages (fixed point only).
  if(TARGET tfem::batch)
    foreach(k 4 5 6)
      tfem_add_stepper(wp_solar_system_k${k}_gauss_${k}_simd MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K ${k}
                       QUADRATURE gauss:${k} ITERATION fixed-point SIMD_STAGES)
      list(APPEND wp_steppers wp_solar_system_k${k}_gauss_${k}_simd)
    endforeach()
  endif()
  # `--only adaptive`: Kepler e = 0.99 (the Gauss steppers above, e set at run time) and the
  # Pleiades problem, with step size control; the energy-exact discrete gradient for both.
  tfem_add_stepper(wp_kepler_k1_discrete_gradient MODEL ${PROJECT_SOURCE_DIR}/models/kepler.toml K 1 QUADRATURE discrete-gradient)
  list(APPEND wp_steppers wp_kepler_k1_discrete_gradient)
  # Pleiades also in the full form: in the eliminated form the error and the estimate stop
  # falling at tight tolerances, likely because its momentum update divides the q increments
  # by h (bench/tfem_adaptive.cpp); above that floor the eliminated form is the cheaper one
  # (half the unknowns, fewer sweeps per step).
  foreach(k 2 4 6)
    tfem_add_stepper(wp_pleiades_k${k}_gauss_${k} MODEL ${PROJECT_SOURCE_DIR}/models/pleiades.toml K ${k} QUADRATURE gauss:${k})
    list(APPEND wp_steppers wp_pleiades_k${k}_gauss_${k})
  endforeach()
  foreach(k 2 4 6)
    tfem_add_stepper(wp_pleiades_k${k}_gauss_${k}_full MODEL ${PROJECT_SOURCE_DIR}/models/pleiades.toml K ${k} QUADRATURE gauss:${k} FORM full)
    list(APPEND wp_steppers wp_pleiades_k${k}_gauss_${k}_full)
  endforeach()
  tfem_add_stepper(wp_pleiades_k1_discrete_gradient MODEL ${PROJECT_SOURCE_DIR}/models/pleiades.toml K 1 QUADRATURE discrete-gradient)
  list(APPEND wp_steppers wp_pleiades_k1_discrete_gradient)

  # `--only energy-exact`: discrete-gradient for k = 2..6 (k = 1 and `exact` are above), the
  # fixed point only (the correction's one iteration: no Hessian or tangent to compile).
  foreach(model pendulum double_pendulum)
    foreach(k 2 3 4 5 6)
      tfem_add_stepper(wp_${model}_k${k}_discrete_gradient MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k}
                       QUADRATURE discrete-gradient ITERATION fixed-point)
      list(APPEND wp_steppers wp_${model}_k${k}_discrete_gradient)
    endforeach()
  endforeach()
  if(TARGET tfem::batch)
    foreach(k 4 5 6)
      tfem_add_stepper(wp_double_pendulum_k${k}_discrete_gradient_simd MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml
                       K ${k} QUADRATURE discrete-gradient ITERATION fixed-point SIMD_STAGES)
      list(APPEND wp_steppers wp_double_pendulum_k${k}_discrete_gradient_simd)
    endforeach()
  endif()

  # `exact` needs a separable H = T(p) + V(q): the pendulum only.
  tfem_add_stepper(wp_pendulum_k1_exact MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.toml K 1 QUADRATURE exact)
  list(APPEND wp_steppers wp_pendulum_k1_exact)

  # `--only fixed-point`: cG(2) gauss:2 on the pendulum (both forms) and the outer solar system.
  # ITERATION auto (the default): the headers hold every iteration's functions, and the
  # benchmark selects the fixed point at run time.
  foreach(model pendulum_natural solar_system)
    tfem_add_stepper(wp_${model}_k2_gauss_2 MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K 2 QUADRATURE gauss:2)
    list(APPEND wp_steppers wp_${model}_k2_gauss_2)
  endforeach()
  # The Hamiltonian pendulum eliminated on request (H = p^2/(2 m l^2) + V(q): M = m l^2), the
  # q-only form the hand-written stepper runs.
  tfem_add_stepper(wp_pendulum_k2_gauss_2_eliminated MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.toml K 2 QUADRATURE gauss:2 FORM eliminated)
  list(APPEND wp_steppers wp_pendulum_k2_gauss_2_eliminated)
  # The solar system also in the full form (stage increments of (q, p)), whose residual is
  # already in fixed-point form.
  tfem_add_stepper(wp_solar_system_k2_gauss_2_full MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K 2 QUADRATURE gauss:2 FORM full)
  list(APPEND wp_steppers wp_solar_system_k2_gauss_2_full)

  add_executable(tfem_bench
    main.cpp sweeps.cpp timing.cpp reference.cpp
    tfem_pendulum.cpp tfem_double_pendulum.cpp tfem_kepler.cpp tfem_solar_system.cpp tfem_adaptive.cpp tfem_energy_exact.cpp
    peers_odeint.cpp peers_cvode.cpp
    handwritten_compare.cpp fixed_point_compare.cpp
    scaling.cpp scaling_models.cpp
    output_csv_plot.cpp output_summary.cpp)
  target_include_directories(tfem_bench PRIVATE ${SUNDIALS_CVODE_INCLUDE})
  target_link_libraries(tfem_bench PRIVATE ${wp_steppers} nlohmann_json::nlohmann_json Boost::headers ${SUNDIALS_CVODE_LIB} ${SUNDIALS_NVECSERIAL_LIB})
  # The host's instruction set for tfem and the peers alike, as `tfem run` compiles its
  # steppers (the SIMD stages need it to fill more than two lanes).
  target_compile_options(tfem_bench PRIVATE -march=native -Wno-maybe-uninitialized -Wno-uninitialized)
  if(TARGET tfem::batch)
    target_link_libraries(tfem_bench PRIVATE tfem::batch)
    target_compile_definitions(tfem_bench PRIVATE TFEM_BENCH_SIMD_STAGES=1)
  endif()
  # `--only scaling` generates models, runs `tfem gen` and compiles bench/scaling_driver.cpp
  # against the runtime at run time, with the flags of the runner cache.
  target_compile_definitions(tfem_bench PRIVATE
    TFEM_BENCH_TFEM="$<TARGET_FILE:tfem>"
    TFEM_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TFEM_BENCH_EIGEN_INCLUDE="${EIGEN3_INCLUDE_DIR}")

  # The step size controllers of integrate_adaptive on Pleiades by their counts (docs/adaptive.md).
  add_executable(bench_adaptive_controllers adaptive_controllers.cpp)
  target_link_libraries(bench_adaptive_controllers PRIVATE
    wp_pleiades_k4_gauss_4 wp_pleiades_k6_gauss_6 wp_pleiades_k6_gauss_6_full)

  # One run of the work-precision study per process, for callgrind or perf
  # (docs/bench/profile_work_precision.md); -g for the split by source file.
  add_executable(bench_wp_profile wp_profile.cpp)
  target_compile_options(bench_wp_profile PRIVATE -g)
  target_link_libraries(bench_wp_profile PRIVATE Boost::headers
    wp_pendulum_k5_gauss_5 wp_pendulum_k6_gauss_6 wp_double_pendulum_k4_gauss_4 wp_double_pendulum_k5_gauss_5
    wp_kepler_k4_gauss_4 wp_kepler_k5_gauss_5 wp_kepler_k6_gauss_6
    wp_solar_system_k4_gauss_4_full wp_solar_system_k5_gauss_5_full wp_solar_system_k6_gauss_6_full)

  # One leg of the generated / hand-written comparison per run, for callgrind
  # (tools/profile-handwritten.sh).
  add_executable(bench_handwritten_profile handwritten_profile.cpp)
  target_link_libraries(bench_handwritten_profile PRIVATE wp_double_pendulum_k1_midpoint wp_double_pendulum_k2_gauss_2)
else()
  message(STATUS "tfem_bench not built: needs libboost-dev and libsundials-dev (cvode, nvecserial)")
endif()

# bench_batch_throughput: tfem::batch_stepper, W = 1, 2, 4, 8 lanes against cg_stepper on the
# pendulum, the double pendulum and the outer solar system (docs/batch.md). -march=native: the
# lanes of 4 and 8 doubles are AVX2 and AVX-512 registers (tfem run compiles so too).
if(TARGET tfem::batch)
  foreach(model pendulum double_pendulum solar_system)
    tfem_add_stepper(bench_batch_${model} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K 2 QUADRATURE gauss:2
                     ITERATION fixed-point BATCH 8)
  endforeach()
  add_executable(bench_batch_throughput batch_throughput.cpp timing.cpp)
  target_link_libraries(bench_batch_throughput PRIVATE bench_batch_pendulum bench_batch_double_pendulum
                                                       bench_batch_solar_system tfem::batch)
  # -Wno-(maybe-)uninitialized: GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_pd
  # in the rounding intrinsics xsimd's sin reduction uses), a known false positive.
  target_compile_options(bench_batch_throughput PRIVATE -march=native -Wall -Wextra -Wno-maybe-uninitialized -Wno-uninitialized)

  # bench_stage_lanes: one trajectory, the k stage gradients of each sweep in SIMD lanes
  # (SIMD_STAGES) against the plain header of the same scheme (docs/iterations.md).
  foreach(case double_pendulum:5 double_pendulum:7 solar_system:4)
    string(REPLACE ":" ";" parts "${case}")
    list(GET parts 0 model)
    list(GET parts 1 k)
    tfem_add_stepper(lanes_speed_${model}_k${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k}
                     QUADRATURE gauss:${k} ITERATION fixed-point SIMD_STAGES)
    tfem_add_stepper(plain_speed_${model}_k${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k}
                     QUADRATURE gauss:${k} ITERATION fixed-point FORM full)
    list(APPEND stage_lane_speed_steppers lanes_speed_${model}_k${k} plain_speed_${model}_k${k})
  endforeach()
  add_executable(bench_stage_lanes stage_lanes_speed.cpp timing.cpp)
  target_link_libraries(bench_stage_lanes PRIVATE ${stage_lane_speed_steppers} tfem::batch)
  target_compile_options(bench_stage_lanes PRIVATE -O3 -march=native -Wall -Wextra -Wno-maybe-uninitialized -Wno-uninitialized)
endif()
