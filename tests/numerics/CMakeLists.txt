# Numerical tests of generated steppers: orders, energy errors, the natural form.
# The committed headers in generated/ are used as they are; further schemes are
# generated at build time with tfem_add_stepper (which tests that function too).
tfem_add_stepper(pendulum_k1_gauss_2 MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.toml K 1 QUADRATURE gauss:2)
# The full form of a scheme the generator would eliminate, to compare the two.
tfem_add_stepper(fpu_k2_gauss_2_full MODEL ${PROJECT_SOURCE_DIR}/models/fpu.toml K 2 QUADRATURE gauss:2 FORM full)
# Hamiltonian models with H = 1/2 p' K p + V(q), K constant, eliminated on request (the
# generator recognises them as natural systems with M = K^-1).
tfem_add_stepper(pendulum_k2_gauss_2_eliminated MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.toml K 2 QUADRATURE gauss:2 FORM eliminated)
tfem_add_stepper(henon_heiles_k3_exact_eliminated MODEL ${PROJECT_SOURCE_DIR}/models/henon_heiles.toml K 3 QUADRATURE exact FORM eliminated)
tfem_add_stepper(kepler_k2_gauss_2_eliminated MODEL ${PROJECT_SOURCE_DIR}/models/kepler.toml K 2 QUADRATURE gauss:2 FORM eliminated)
# The outer solar system, for the iterations' agreement on an N-body problem.
tfem_add_stepper(solar_system_k2_gauss_2 MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K 2 QUADRATURE gauss:2)
# Its full form: a natural system with constant M, swept Gauss-Seidel style.
tfem_add_stepper(solar_system_k2_gauss_2_full MODEL ${PROJECT_SOURCE_DIR}/models/solar_system.toml K 2 QUADRATURE gauss:2 FORM full)
# The quadruple pendulum: a natural model with n = 4 > 3 and M(q), i.e. the Eigen (LLT) kernels
# of the natural form, for every form they feed (test_quadruple_pendulum.cpp).
tfem_add_stepper(quadruple_pendulum_k1_discrete_gradient MODEL ${PROJECT_SOURCE_DIR}/models/quadruple_pendulum.toml K 1 QUADRATURE discrete-gradient)
tfem_add_stepper(quadruple_pendulum_k1_gauss_1 MODEL ${PROJECT_SOURCE_DIR}/models/quadruple_pendulum.toml K 1 QUADRATURE gauss:1)
tfem_add_stepper(quadruple_pendulum_k2_gauss_2 MODEL ${PROJECT_SOURCE_DIR}/models/quadruple_pendulum.toml K 2 QUADRATURE gauss:2)
tfem_add_stepper(quadruple_pendulum_k3_gauss_3 MODEL ${PROJECT_SOURCE_DIR}/models/quadruple_pendulum.toml K 3 QUADRATURE gauss:3)
# discrete-gradient for k > 1 (test_energy_exact.cpp).
set(dg_steppers "")
foreach(case pendulum:2 pendulum:3 pendulum:4 kepler:2 double_pendulum:2 double_pendulum:3 solar_system:2)
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 model)
  list(GET parts 1 k)
  tfem_add_stepper(dg_${model}_k${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k} QUADRATURE discrete-gradient)
  list(APPEND dg_steppers dg_${model}_k${k})
endforeach()
# gauss:k beside discrete-gradient:k on the double pendulum (the cost per step, test_energy_exact.cpp).
foreach(k 2 3)
  tfem_add_stepper(double_pendulum_k${k}_gauss_${k} MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml K ${k}
                   QUADRATURE gauss:${k})
  list(APPEND dg_steppers double_pendulum_k${k}_gauss_${k})
endforeach()
# The slopes for k = 5, 6 and discrete-gradient:N with N = k + 1 on the pendulum: fixed-point
# headers only (the only iteration the correction has), which have no Hessian or tangent to
# compile.
# gauss:5 beside them: the same slope measured for the uncorrected rule.
foreach(case 5:discrete-gradient 6:discrete-gradient 1:discrete-gradient:2 2:discrete-gradient:3 5:gauss:5)
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 k)
  list(SUBLIST parts 1 -1 rule)
  string(REPLACE ";" ":" rule "${rule}")
  string(REGEX REPLACE "[:-]" "_" rule_id "${rule}")
  tfem_add_stepper(dg_pendulum_k${k}_${rule_id} MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.toml K ${k} QUADRATURE ${rule}
                   ITERATION fixed-point)
  list(APPEND dg_steppers dg_pendulum_k${k}_${rule_id})
endforeach()
# equip (test_equip.cpp, its own executable): headers with gradient_hessian, from which the
# runtime takes alpha's slope for k >= 3 (forms/equip.hpp); the fixed point is still the
# only iteration offered.
set(equip_steppers "")
foreach(case kepler:2 solar_system:2 pendulum:2 pendulum:3 pendulum:4)
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 model)
  list(GET parts 1 k)
  tfem_add_stepper(equip_${model}_k${k} MODEL ${PROJECT_SOURCE_DIR}/models/${model}.toml K ${k} QUADRATURE equip)
  list(APPEND equip_steppers equip_${model}_k${k})
endforeach()
add_executable(test_equip test_equip.cpp)
target_include_directories(test_equip PRIVATE ${PROJECT_SOURCE_DIR}/generated)
# The outer solar system over 1e5 steps of 10 days (2.4 s for equip, gauss:2, discrete-gradient).
set(TFEM_EQUIP_SOLAR_STEPS 100000 CACHE STRING "steps of the outer solar system in test_equip")
target_compile_definitions(test_equip PRIVATE SOLAR_STEPS=${TFEM_EQUIP_SOLAR_STEPS})
target_link_libraries(test_equip PRIVATE tfem_runtime solar_system_k2_gauss_2 dg_kepler_k2 dg_solar_system_k2
                      ${equip_steppers} GTest::gtest_main)
target_compile_options(test_equip PRIVATE -Wall -Wextra)
gtest_discover_tests(test_equip)

# The Pleiades problem with step size control (test_pleiades.cpp).
tfem_add_stepper(pleiades_k4_gauss_4 MODEL ${PROJECT_SOURCE_DIR}/models/pleiades.toml K 4 QUADRATURE gauss:4)
tfem_add_stepper(pleiades_k1_discrete_gradient MODEL ${PROJECT_SOURCE_DIR}/models/pleiades.toml K 1 QUADRATURE discrete-gradient)

add_executable(test_numerics test_convergence.cpp test_natural_form.cpp test_tangent.cpp test_conservation.cpp
                             test_refinement.cpp test_iterations.cpp test_quadruple_pendulum.cpp
                             test_dense_output.cpp test_adaptive.cpp test_reversible.cpp
                             test_energy_exact.cpp test_pleiades.cpp test_events.cpp)
target_include_directories(test_numerics PRIVATE ${PROJECT_SOURCE_DIR}/generated)
option(TFEM_ITERATION_TEST_FEW_SCHEMES "Test the iterations on one scheme of each form only (faster to compile)" OFF)
if(TFEM_ITERATION_TEST_FEW_SCHEMES)
  set_property(SOURCE test_iterations.cpp APPEND PROPERTY COMPILE_DEFINITIONS TFEM_ITERATION_TEST_FEW_SCHEMES)
endif()
target_link_libraries(test_numerics PRIVATE tfem_runtime pendulum_k1_gauss_2 pendulum_k2_gauss_2_eliminated
                      kepler_k2_gauss_2_eliminated henon_heiles_k3_exact_eliminated fpu_k2_gauss_2_full solar_system_k2_gauss_2
                      solar_system_k2_gauss_2_full
                      quadruple_pendulum_k1_discrete_gradient quadruple_pendulum_k1_gauss_1
                      quadruple_pendulum_k2_gauss_2 quadruple_pendulum_k3_gauss_3 pleiades_k4_gauss_4
                      pleiades_k1_discrete_gradient ${dg_steppers} GTest::gtest_main)
target_compile_options(test_numerics PRIVATE -Wall -Wextra)
gtest_discover_tests(test_numerics)
