# The iteration contract of generated headers (fixed_point_map, what each iteration's
# header contains, loop-based tangents): headers written at build time by write_headers
# (the generator library's stages) plus the committed ones.
add_executable(tfem_forms_write_headers write_headers.cpp)
target_link_libraries(tfem_forms_write_headers PRIVATE tfem_generator)

set(forms_dir ${CMAKE_CURRENT_BINARY_DIR}/headers)
set(forms_headers)
foreach(h fp_pendulum_k2_gauss_2 fp_pendulum_k1_trapezoidal fp_henon_heiles_k3_exact fp_fpu_k2_gauss_2
          fp_pendulum_k1_exact fp_double_pendulum_k1_discrete_gradient fp_double_pendulum_k1_midpoint
          fp_coupled_masses_k2_gauss_2 sn_kepler_k2_gauss_2 sn_henon_heiles_k3_exact loop_kepler_k2_gauss_2
          loop_henon_heiles_k3_exact loop_double_pendulum_k1_gauss_3 coupled_masses_k2_gauss_2)
  list(APPEND forms_headers ${forms_dir}/${h}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${forms_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${forms_dir}
  COMMAND tfem_forms_write_headers ${PROJECT_SOURCE_DIR} ${forms_dir}
  DEPENDS tfem_forms_write_headers ${CMAKE_CURRENT_SOURCE_DIR}/coupled_masses.toml
  COMMENT "tfem: writing the forms test headers"
  VERBATIM)
add_custom_target(tfem_forms_headers DEPENDS ${forms_headers})

add_executable(test_forms test_forms.cpp)
add_dependencies(test_forms tfem_forms_headers)
target_include_directories(test_forms PRIVATE ${PROJECT_SOURCE_DIR}/generated ${forms_dir})
target_link_libraries(test_forms PRIVATE tfem_runtime GTest::gtest_main)
target_compile_options(test_forms PRIVATE -Wall -Wextra)
gtest_discover_tests(test_forms)
