# tfem ensemble end to end: the Lyapunov indicator against known orbits, 1 and 2 threads
# byte-identical, failed members reported alone, a killed run resumed. Two runners compiled
# (~5 s each), then small grids and short times (a few seconds in all).
add_executable(test_ensemble test_ensemble.cpp)
tfem_add_end_to_end_test(test_ensemble)
gtest_discover_tests(test_ensemble PROPERTIES TIMEOUT 300)

# Under mpirun with 2 ranks (oversubscribed: the CI machine has 2 cores): the same bytes as
# one process, a killed rank named and resumed. Built without MPI, each test skips with a
# message (GTEST_SKIP) rather than vanishing from the list.
add_executable(test_ensemble_mpi test_ensemble_mpi.cpp)
tfem_add_end_to_end_test(test_ensemble_mpi)
if(TARGET tfem_runner_mpi)
  target_compile_definitions(test_ensemble_mpi PRIVATE TFEM_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(test_ensemble_mpi PRIVATE TFEM_TEST_MPIEXEC="")
endif()
gtest_discover_tests(test_ensemble_mpi PROPERTIES TIMEOUT 120 LABELS mpi)
