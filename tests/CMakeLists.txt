add_subdirectory(generator)
add_subdirectory(runtime)
add_subdirectory(numerics)
add_subdirectory(cli)
