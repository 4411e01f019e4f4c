# The header-only runtime (tfem/, Eigen only) that drives a generated cG(k) scheme header,
# and the runner library: the prebuilt half of the program `tfem run` builds per scheme
# (runner/runner_main.cpp; the per-scheme half is runner/scheme_main.cpp).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG QUIET)  # header-only; without its config the system include path serves

add_library(tfem_runtime INTERFACE)
add_library(tfem::runtime ALIAS tfem_runtime)  # the name users link, here and installed
set_target_properties(tfem_runtime PROPERTIES EXPORT_NAME runtime)
target_include_directories(tfem_runtime INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tfem_runtime INTERFACE Eigen3::Eigen)
target_compile_features(tfem_runtime INTERFACE cxx_std_17)
install(TARGETS tfem_runtime EXPORT tfemTargets)
install(DIRECTORY tfem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")

add_library(tfem_runner STATIC runner/runner_main.cpp runner/ensemble.cpp runner/ensemble_members.cpp
                               runner/lyapunov.cpp)
target_link_libraries(tfem_runner PRIVATE tfem_runtime nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(tfem_runner PRIVATE CLI11::CLI11)
endif()
# The ensemble runs its members on std::threads (runner/ensemble.cpp).
find_package(Threads REQUIRED)
target_link_libraries(tfem_runner PUBLIC Threads::Threads)
target_compile_options(tfem_runner PRIVATE -Wall -Wextra)
# An installed `tfem run` compiles runner/scheme_main.cpp against the installed runtime and
# links this library (generator/cli/installation.cpp finds them from the executable's place).
install(TARGETS tfem_runner ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES runner/scheme_main.cpp runner/scheme_adapter.hpp runner/scheme_runner.hpp runner/runner_pch.hpp
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tfem/runner)
