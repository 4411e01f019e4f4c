// A user's own program with a tfem stepper compiled in: the CMake function
// tfem_add_stepper() generates the header at build time (see CMakeLists.txt
// here); the program integrates the double pendulum with cG(1) and the
// energy-conserving-in-the-limit 3-point Gauss rule and prints the energy drift.
#include <cmath>
#include <cstdio>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>

#include "double_pendulum_gauss3.hpp"

int main() {
  using scheme = tfem_generated::double_pendulum_k1_gauss_3::scheme;
  tfem::cg_stepper<scheme> stepper;  // default parameters from the model file
  tfem::cg_stepper<scheme>::state_type z;
  scheme::initial_state(stepper.parameters(), z.data());
  const double H0 = scheme::hamiltonian(stepper.parameters(), z.data());
  double max_dH = 0.0;
  const auto result = tfem::integrate_const(stepper, z, 0.0, 15.0, 0.05, [&](const auto& s, double) {
    max_dH = std::fmax(max_dH, std::fabs(scheme::hamiltonian(stepper.parameters(), s.data()) - H0));
  });
  if (!result.ok()) {
    std::fprintf(stderr, "error: %s\n", result.message().c_str());
    return 1;
  }
  std::printf("double pendulum, cG(1) gauss:3, h = 0.05, T = 15: %zu steps, %zu Newton iterations, "
              "q = (%.6f, %.6f), max |H - H0| = %.3e\n",
              result.steps, result.newton_iterations, z[0], z[1], max_dH);
  // `tfem run` (the default comparison, the same scene) measures max |H - H0| = 0.049 for
  // this scheme; a stepper built wrongly into an app would show here first.
  if (!(max_dH < 0.06)) {
    std::fprintf(stderr, "error: max |H - H0| = %.3e, expected about 0.049\n", max_dH);
    return 1;
  }
  return 0;
}
