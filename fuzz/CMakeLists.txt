# libFuzzer target for the model reader (fuzz_model.cpp). Configured only with
# -DTFEM_FUZZ=ON (default OFF: the top-level CMakeLists adds this directory only then)
# and only with clang; tools/fuzz.sh sets up such a build (build-fuzz/) and runs it.
# The rest of the build should be compiled with -fsanitize=fuzzer-no-link,address,undefined
# (tools/fuzz.sh passes that in CMAKE_CXX_FLAGS) so that the generator library is
# instrumented for coverage and sanitized like the target.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TFEM_FUZZ: the fuzz target needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}, not building it")
  return()
endif()
add_executable(fuzz_model fuzz_model.cpp)
target_link_libraries(fuzz_model PRIVATE tfem_generator)
target_compile_options(fuzz_model PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(fuzz_model PRIVATE -fsanitize=fuzzer,address,undefined)
