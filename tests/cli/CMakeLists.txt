# End-to-end tests of the `tfem` binary. The first run compiles a stepper
# (~15 s); the cache under the build tree makes later runs immediate. The flags test
# compiles two runners (native and portable), hence the margin of the timeout.
add_executable(test_cli test_cli.cpp)
tfem_add_end_to_end_test(test_cli)
gtest_discover_tests(test_cli PROPERTIES TIMEOUT 600)

# Run-time inputs and summaries (--set, --initial, --every, warnings): one compile, then
# runs of the cached stepper.
add_executable(test_run_inputs test_run_inputs.cpp)
tfem_add_end_to_end_test(test_run_inputs)
gtest_discover_tests(test_run_inputs PROPERTIES TIMEOUT 600)

# tfem compare and tfem plot (gnuplot for the PNGs).
add_executable(test_compare_plot test_compare_plot.cpp)
tfem_add_end_to_end_test(test_compare_plot)
gtest_discover_tests(test_compare_plot PROPERTIES TIMEOUT 600)

# Model names that clash with C++ or with the generated code's identifiers.
add_executable(test_names test_names.cpp)
tfem_add_end_to_end_test(test_names)
gtest_discover_tests(test_names PROPERTIES TIMEOUT 600)
