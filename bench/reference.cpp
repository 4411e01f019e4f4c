// Reference solution: Boost.Odeint's Runge-Kutta-Fehlberg 7(8) with step-size control on
// boost::multiprecision::cpp_bin_float_quad (113-bit mantissa, eps ~ 1e-34). Double
// precision cannot serve: the double pendulum over T = 15 is chaotic and amplifies
// every rounding error, and the best double runs reach ~1e-13. Two runs with
// tolerances 1000 tol and tol (test_case::reference_tolerance, 1e-27 unless the case says
// otherwise) must agree far below the smallest error plotted; the gap is printed and kept,
// so a bad reference shows up instead of bending the curves.
#include "reference.hpp"

#include <array>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "problems.hpp"
#include "timing.hpp"

using quad = boost::multiprecision::cpp_bin_float_quad;

// odeint finds the scalar of a state by following value_type, and a multiprecision number
// names itself as its value_type, so the chain never ends: say where it does.
namespace boost::numeric::odeint {
template <std::size_t N>
struct norm_result_type<std::array<quad, N>> {
  using type = quad;
};
}  // namespace boost::numeric::odeint

namespace bench {
namespace {

namespace odeint = boost::numeric::odeint;

template <class Problem>
std::vector<quad> integrate_quad(const Problem& problem, double T, double tol, long& steps) {
  using state = std::array<quad, Problem::n_state>;
  const auto z0 = problem.initial_state();
  state z;
  for (int i = 0; i < Problem::n_state; ++i) z[i] = quad(z0[i]);
  auto system = [&](const state& x, state& dx, quad) { problem.rhs(x.data(), dx.data()); };
  auto stepper = odeint::make_controlled(quad(tol), quad(tol), odeint::runge_kutta_fehlberg78<state, quad>());
  steps = long(odeint::integrate_adaptive(stepper, system, z, quad(0), quad(T), quad(1e-3)));
  return std::vector<quad>(z.begin(), z.end());
}

template <class Problem>
reference_solution reference_for(const Problem& problem, double T, double tol) {
  reference_solution ref;
  const double start = cpu_now();
  long coarse_steps = 0;
  const auto coarse = integrate_quad(problem, T, 1000 * tol, coarse_steps);
  const auto fine = integrate_quad(problem, T, tol, ref.steps);
  ref.cpu_seconds = cpu_now() - start;
  ref.tolerance = tol;
  for (std::size_t i = 0; i < fine.size(); ++i) {
    ref.z_end.push_back(static_cast<double>(fine[i]));
    ref.refinement_gap = std::fmax(ref.refinement_gap, static_cast<double>(abs(fine[i] - coarse[i])));
  }
  return ref;
}

}  // namespace

reference_solution compute_reference(const test_case& c) {
  const double tol = c.reference_tolerance;
  switch (c.kind) {
    case problem_kind::pendulum: return reference_for(pendulum{}, c.T, tol);
    case problem_kind::double_pendulum: return reference_for(double_pendulum{}, c.T, tol);
    case problem_kind::kepler: return reference_for(kepler{}, c.T, tol);
    case problem_kind::solar_system: return reference_for(solar_system{}, c.T, tol);
  }
  return {};
}

}  // namespace bench
