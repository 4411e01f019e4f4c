# The generator: a library of pipeline stages (tested one by one) and the
# `tfem` command line on top.
add_library(tfem_generator STATIC
  src/model.cpp
  src/derive.cpp
  src/element.cpp
  src/quadrature.cpp
  src/scheme.cpp
  src/cse.cpp
  src/emit.cpp
  src/emit_kernels.cpp
  src/emit_forms.cpp
  src/emit_tangent.cpp
  src/plan.cpp
  src/pipeline.cpp)
target_include_directories(tfem_generator PUBLIC src)
target_link_libraries(tfem_generator PUBLIC PkgConfig::GINAC)
target_compile_options(tfem_generator PRIVATE -Wall -Wextra)

add_executable(tfem src/main.cpp src/build_cache.cpp)
target_link_libraries(tfem PRIVATE tfem_generator nlohmann_json::nlohmann_json)
target_compile_definitions(tfem PRIVATE
  TFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TFEM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  TFEM_SOURCE_RUNTIME_DIR="${PROJECT_SOURCE_DIR}/runtime"
  TFEM_EIGEN_INCLUDE_DIR="${EIGEN3_INCLUDE_DIR}")
target_compile_options(tfem PRIVATE -Wall -Wextra)
