# How a user compiles a generated stepper into an app: one line per scheme.
tfem_add_stepper(double_pendulum_gauss3
  MODEL ${PROJECT_SOURCE_DIR}/models/double_pendulum.toml K 1 QUADRATURE gauss:3)
add_executable(pendulum_app main.cpp)
target_link_libraries(pendulum_app PRIVATE double_pendulum_gauss3)
add_test(NAME example.pendulum_app COMMAND pendulum_app)
