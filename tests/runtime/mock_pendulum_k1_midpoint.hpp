// Hand-written stand-in for a generated header (pendulum, cG(1), midpoint), used only
// as a fixture for the runtime tests, independent of the generator. Follows docs/generated-interface.md.
#pragma once
#include <array>
#include <cmath>
namespace tfem_generated::pendulum_k1_midpoint {
struct scheme {
  static constexpr int ndof = 1, n_state = 2, k = 1, n_unknowns = 2, n_quad = 1, n_invariants = 0;
  static constexpr const char* model_name = "pendulum";
  static constexpr const char* quadrature_name = "midpoint";
  static constexpr const char* form = "full";
  static constexpr std::array<const char*, 2> state_names{"q", "p"};
  static constexpr std::array<const char*, 0> invariant_names{};
  static constexpr std::array<double, 2> nodes{0.0, 1.0};
  struct parameters { double m = 1.0; double l = 1.0; double g = 9.81; };
  static void initial_state(const parameters&, double* z) { z[0] = 1.5707963267948966; z[1] = 0.0; }
  static double hamiltonian(const parameters& P, const double* z) {
    return z[1] * z[1] / (2.0 * P.m * P.l * P.l) - P.m * P.g * P.l * std::cos(z[0]);
  }
  static void invariants(const parameters&, const double*, double*) {}
  static void shape(double a, double* M) { M[0] = 1.0 - a; M[1] = a; }
  static int vector_field(const parameters& P, const double* z, double* f) {
    f[0] = z[1] / (P.m * P.l * P.l);
    f[1] = -P.m * P.g * P.l * std::sin(z[0]);
    return 0;
  }
  static int nodes_from_unknowns(const parameters&, const double*, const double* x, double, double* dz) {
    dz[0] = x[0];
    dz[1] = x[1];
    return 0;
  }
  static void unknowns_from_nodes(const double* dz, double* x) { x[0] = dz[0]; x[1] = dz[1]; }
  static int residual(const parameters& P, const double* z1, const double* d, double h, double* R) {
    const double q = z1[0] + 0.5 * d[0], p = z1[1] + 0.5 * d[1];
    R[0] = d[0] - h * p / (P.m * P.l * P.l);
    R[1] = d[1] + h * P.m * P.g * P.l * std::sin(q);
    return 0;
  }
  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h,
                              double* R, double* K) {
    residual(P, z1, d, h, R);
    const double q = z1[0] + 0.5 * d[0];
    K[0] = 1.0;                                          // (0,0)
    K[1] = 0.5 * h * P.m * P.g * P.l * std::cos(q);      // (1,0)
    K[2] = -0.5 * h / (P.m * P.l * P.l);                 // (0,1)
    K[3] = 1.0;                                          // (1,1)
    return 0;
  }
};
}  // namespace tfem_generated::pendulum_k1_midpoint
