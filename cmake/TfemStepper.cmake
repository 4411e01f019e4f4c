# tfem_add_stepper(<target> MODEL <file.toml> K <k> QUADRATURE <rule> [FORM auto|full|eliminated]
#                  [ITERATION auto|fixed-point|simplified-newton|newton])
#
# Generates the cG(k) stepper header for a model at build time and makes it
# available as the INTERFACE library <target>: link it and
# `#include "<target>.hpp"`. The header is regenerated when the model file or
# the generator changes. Needs TFEM_EXECUTABLE (set by tfem's CMakeLists, or
# point it at an installed `tfem`). ITERATION (default auto) decides what the header
# holds (a fixed-point header has no Hessian and no tangent, and compiles faster) and is
# the default iteration of tfem::cg_stepper for it.
function(tfem_add_stepper target)
  cmake_parse_arguments(ARG "" "MODEL;K;QUADRATURE;FORM;ITERATION" "" ${ARGN})
  if(NOT ARG_FORM)
    set(ARG_FORM auto)
  endif()
  if(NOT ARG_ITERATION)
    set(ARG_ITERATION auto)
  endif()
  if(NOT ARG_ITERATION MATCHES "^(auto|fixed-point|simplified-newton|newton)$")
    message(FATAL_ERROR "tfem_add_stepper(${target}): ITERATION must be auto, fixed-point, simplified-newton or newton, got '${ARG_ITERATION}'")
  endif()
  if(NOT ARG_MODEL OR NOT ARG_K OR NOT ARG_QUADRATURE)
    message(FATAL_ERROR "tfem_add_stepper(${target}): MODEL, K and QUADRATURE are required")
  endif()
  get_filename_component(model "${ARG_MODEL}" ABSOLUTE)
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/tfem_generated/${target}")
  set(header "${dir}/${target}.hpp")
  set(deps "${model}")
  if(TARGET tfem)
    list(APPEND deps tfem)
  endif()
  add_custom_command(
    OUTPUT "${header}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${dir}"
    COMMAND ${TFEM_EXECUTABLE} gen "${model}" --k ${ARG_K} --quadrature ${ARG_QUADRATURE} --form ${ARG_FORM} --iteration ${ARG_ITERATION} -o "${header}"
    DEPENDS ${deps}
    COMMENT "tfem: generating ${target}.hpp (cG(${ARG_K}), ${ARG_QUADRATURE}, ${ARG_ITERATION}) from ${ARG_MODEL}"
    VERBATIM)
  add_custom_target(${target}_header DEPENDS "${header}")
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_header)
  target_include_directories(${target} INTERFACE "${dir}")
  target_link_libraries(${target} INTERFACE tfem_runtime)
endfunction()
