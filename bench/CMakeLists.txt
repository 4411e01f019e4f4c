add_executable(bench_step bench_step.cpp)
target_include_directories(bench_step PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(bench_step PRIVATE tfem_runtime benchmark::benchmark)
