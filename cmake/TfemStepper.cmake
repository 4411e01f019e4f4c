# tfem_add_stepper(<target> MODEL <file.toml> K <k> QUADRATURE <rule> [FORM auto|full|eliminated]
#                  [ITERATION auto|fixed-point|simplified-newton|newton] [BATCH <W>] [SIMD_STAGES])
#
# Generates the cG(k) stepper header for a model at build time and makes it
# available as the INTERFACE library <target>: link it and
# `#include "<target>.hpp"`. The header is regenerated when the model file or
# the generator changes. ITERATION (default auto) decides what the header
# holds (a fixed-point header has no Hessian and no tangent, and compiles faster) and is
# the default iteration of tfem::cg_stepper for it. BATCH W (tfem gen --batch W) makes the
# header usable by tfem::batch_stepper too, W trajectories in SIMD lanes (the full stage form
# of gauss:k; tfem/batch_stepper.hpp needs xsimd: link tfem::batch; docs/batch.md).
# SIMD_STAGES (tfem gen --simd-stages) evaluates the k stage gradients of each sweep side by
# side in SIMD lanes (full stage form of gauss:k); the target then links tfem::batch (xsimd),
# and its users should compile with -march=native (docs/iterations.md).
#
# The generator is the executable target tfem::tfem and the runtime the INTERFACE target
# tfem::runtime: both exist after find_package(tfem CONFIG) (imported from an installed
# tfem) and after add_subdirectory(<tfem source tree>) (built with the project). Targets
# are global, unlike variables, so the function works from any directory of the project.
function(tfem_add_stepper target)
  cmake_parse_arguments(ARG "SIMD_STAGES" "MODEL;K;QUADRATURE;FORM;ITERATION;BATCH" "" ${ARGN})
  if(NOT ARG_FORM)
    set(ARG_FORM auto)
  endif()
  if(NOT ARG_ITERATION)
    set(ARG_ITERATION auto)
  endif()
  if(NOT ARG_ITERATION MATCHES "^(auto|fixed-point|simplified-newton|newton)$")
    message(FATAL_ERROR "tfem_add_stepper(${target}): ITERATION must be auto, fixed-point, simplified-newton or newton, got '${ARG_ITERATION}'")
  endif()
  set(batch_args)
  if(ARG_BATCH)
    if(NOT ARG_BATCH MATCHES "^[1-9][0-9]*$")
      message(FATAL_ERROR "tfem_add_stepper(${target}): BATCH must be a number of lanes, got '${ARG_BATCH}'")
    endif()
    set(batch_args --batch ${ARG_BATCH})
  endif()
  if(ARG_SIMD_STAGES)
    if(NOT TARGET tfem::batch)
      message(FATAL_ERROR "tfem_add_stepper(${target}): SIMD_STAGES needs xsimd (Debian libxsimd-dev), which was not found")
    endif()
    list(APPEND batch_args --simd-stages)
  endif()
  if(NOT ARG_MODEL OR NOT ARG_K OR NOT ARG_QUADRATURE)
    message(FATAL_ERROR "tfem_add_stepper(${target}): MODEL, K and QUADRATURE are required")
  endif()
  if(NOT TARGET tfem::tfem OR NOT TARGET tfem::runtime)
    message(FATAL_ERROR "tfem_add_stepper(${target}): the targets tfem::tfem and tfem::runtime are missing; "
                        "use find_package(tfem CONFIG REQUIRED) or add_subdirectory(<tfem source tree>) first")
  endif()
  get_filename_component(model "${ARG_MODEL}" ABSOLUTE)
  if(NOT EXISTS "${model}")
    message(FATAL_ERROR "tfem_add_stepper(${target}): MODEL ${model}: no such file")
  endif()
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/tfem_generated/${target}")
  set(header "${dir}/${target}.hpp")
  # A file-level dependency on the generator's binary (imported or built here), so that a
  # new tfem regenerates the header; a target built in this project is also built first.
  set(deps "${model}" "$<TARGET_FILE:tfem::tfem>")
  if(TARGET tfem)
    get_target_property(imported tfem IMPORTED)
    if(NOT imported)
      list(APPEND deps tfem)
    endif()
  endif()
  add_custom_command(
    OUTPUT "${header}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${dir}"
    COMMAND "$<TARGET_FILE:tfem::tfem>" gen "${model}" --k ${ARG_K} --quadrature ${ARG_QUADRATURE} --form ${ARG_FORM} --iteration ${ARG_ITERATION} ${batch_args} -o "${header}"
    DEPENDS ${deps}
    COMMENT "tfem: generating ${target}.hpp (cG(${ARG_K}), ${ARG_QUADRATURE}, ${ARG_ITERATION}) from ${ARG_MODEL}"
    VERBATIM)
  add_custom_target(${target}_header DEPENDS "${header}")
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_header)
  target_include_directories(${target} INTERFACE "${dir}")
  target_link_libraries(${target} INTERFACE tfem::runtime)
  if(ARG_SIMD_STAGES)
    target_link_libraries(${target} INTERFACE tfem::batch)
  endif()
endfunction()
