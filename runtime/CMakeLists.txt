# Header-only runtime that drives a generated cG(k) scheme header, and the runner source
# that `tfem run` compiles per scheme (runner/runner.cpp, not built here).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG QUIET)  # header-only; without its config the system include path serves

add_library(tfem_runtime INTERFACE)
target_include_directories(tfem_runtime INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tfem_runtime INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(tfem_runtime INTERFACE CLI11::CLI11)
endif()
target_compile_features(tfem_runtime INTERFACE cxx_std_17)
