# tfem ensemble end to end: the Lyapunov indicator against known orbits, 1 and 2 threads
# byte-identical, failed members reported alone. Two runners compiled (~5 s each), then
# small grids and short times (a few seconds in all).
add_executable(test_ensemble test_ensemble.cpp)
tfem_add_end_to_end_test(test_ensemble)
gtest_discover_tests(test_ensemble PROPERTIES TIMEOUT 300)
