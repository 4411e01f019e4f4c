// 1. Stiff: the FPU chain of GNI section I.5.1 (m = 3) with omega = 50 and 1000 and
// h*omega from 0.1 to 50, i.e. from resolving the stiff springs to stepping over 8 of
// their periods per step. The energy-exact cG(1) (eliminated form) and cG(2) schemes
// are solved by Newton, which has no step-size limit from stiffness, and by the
// classical fixed-point iteration (fixed_point.hpp), which diverges from h*omega ~ 2 on.
#include <cmath>
#include <string>

#include "fixed_point.hpp"
#include "output.hpp"
#include "run.hpp"
#include "stress.hpp"
#include "stress_fpu_k1_exact.hpp"
#include "stress_fpu_k2_exact.hpp"

namespace tfem_stress {
namespace {

constexpr int I_total = 3;  // index of the invariant I_total = I1 + I2 + I3 in models/fpu.toml

// The fixed-point iteration of the same scheme over the same steps: up to the first
// element where it does not converge.
template <class Scheme>
std::string fixed_point_run(const typename Scheme::parameters& P, double h, std::size_t n,
                            const tfem::newton_options& tolerances, csv_table& csv, std::vector<std::string> key) {
  fixed_point_stepper<Scheme> fp(P, tolerances);
  typename fixed_point_stepper<Scheme>::state_type z;
  Scheme::initial_state(P, z.data());
  const double H0 = Scheme::hamiltonian(P, z.data());
  double max_dH = 0.0;
  long long iterations = 0;
  std::size_t done = 0;
  fixed_point_report r;
  const double start = now_seconds();
  for (; done < n; ++done) {
    r = fp.do_step(z, h);
    iterations += r.iterations;
    if (!r.converged) break;
    max_dH = std::fmax(max_dH, std::fabs(Scheme::hamiltonian(P, z.data()) - H0));
  }
  const double seconds = seconds_since(start);
  const bool ok = done == n;
  auto row = key;
  row.insert(row.end(), {"fixed-point", ok ? "ok" : r.diverged() ? "diverged" : "stalled", csv_table::cell((long long)done),
                         csv_table::cell(done ? double(iterations) / double(done) : NAN), csv_table::cell(max_dH),
                         "nan", csv_table::cell(seconds)});
  csv.row(row);
  if (ok) return format("fixed point converged, %.1f it/step", double(iterations) / double(n));
  if (r.diverged())
    return format("fixed point DIVERGED in step %zu (no contraction: increment %.1e -> %.1e in %d iterations)", done + 1,
                  r.first_increment, r.last_increment, r.iterations);
  return format("fixed point STALLED in step %zu (residual %.1e after %d iterations, not accepted)", done + 1,
                r.residual_norm, r.iterations);
}

// Newton and the fixed point on the same element equations with the same tolerances.
template <class Scheme>
std::string solve_both(const typename Scheme::parameters& P, double h, std::size_t n,
                       const tfem::newton_options& tolerances, csv_table& csv, const std::vector<std::string>& key) {
  tfem::cg_stepper<Scheme> stepper(P, tolerances);
  typename tfem::cg_stepper<Scheme>::state_type z;
  Scheme::initial_state(P, z.data());
  const auto s = run_steps(stepper, z, h, n);
  auto row = key;
  row.insert(row.end(), {"newton", s.result.ok() ? "ok" : tfem::to_string(s.result.status),
                         csv_table::cell((long long)s.result.steps), csv_table::cell(s.iterations_per_step()),
                         csv_table::cell(s.max_abs_dH), csv_table::cell(s.max_abs_dinv[I_total]),
                         csv_table::cell(s.seconds)});
  csv.row(row);
  const std::string newton =
      s.result.ok() ? format("Newton %.2f it/step, max|H-H0| = %.1e (H0 = %.3g), max|I-I0| = %.2e, %.2f s",
                             s.iterations_per_step(), s.max_abs_dH, s.H0, s.max_abs_dinv[I_total], s.seconds)
                    : format("Newton FAILED after %zu of %zu steps: %s (before: max|H-H0| = %.1e)",
                             s.result.steps, n, s.result.message().c_str(), s.max_abs_dH);
  const std::string fp = fixed_point_run<Scheme>(P, h, n, tolerances, csv, key);
  return newton + "; " + fp;
}

template <class Scheme>
std::string one_case(const char* label, double omega, double h_omega, double T, csv_table& csv) {
  typename Scheme::parameters P;
  P.omega = omega;
  const double h = h_omega / omega;
  const auto n = static_cast<std::size_t>(std::llround(T / h));
  std::string line = format("omega = %g, h*omega = %g (h = %.3g, %zu steps), %s: ", omega, h_omega, h, n, label);
  const tfem::newton_options defaults;
  const std::string plain = solve_both<Scheme>(P, h, n, defaults, csv, {label, csv_table::cell(omega),
                                               csv_table::cell(h_omega), csv_table::cell(h), "1e-10"});
  line += plain;
  // In the eliminated form the residual has the scale of a momentum and its rounding is
  // about eps |q| h |d2V/dq2| = eps |q| h omega^2; both solvers scale their residual floor
  // with the norm of their iteration matrix (K, resp. L) for that reason. Should either
  // still fail or stall, the case is repeated with residual_tol = 1e-8 (still far below
  // the discretisation error) to tell round-off from real non-convergence.
  if (plain.find("FAILED") != std::string::npos || plain.find("STALLED") != std::string::npos) {
    tfem::newton_options loose;
    loose.residual_tol = 1e-8;
    line += " || with residual_tol = 1e-8: " +
            solve_both<Scheme>(P, h, n, loose, csv, {label, csv_table::cell(omega), csv_table::cell(h_omega),
                                                    csv_table::cell(h), "1e-8"});
  }
  return line;
}

}  // namespace

section stiff_fpu(const settings& s) {
  const double T = s.quick ? 20.0 : 200.0;
  section out;
  out.title = "1. Stiff: FPU chain (GNI I.5.1, m = 3)";
  out.setup = format(
      "T = %g, initial values of models/fpu.toml (I(0) = 1), omega set at run time (P.omega). "
      "Energy-exact schemes: cG(1) exact (eliminated form, 2-point Gauss is exact for the quartic H) and "
      "cG(2) exact. I = I1 + I2 + I3 (I_total). Fixed point: x <- x - L^-1 R(x), L = E (x) M / h "
      "(stress/fixed_point.hpp), explicit Euler start, stopping rule and tolerances of Newton, at most 500 iterations. "
      "Data: fpu.csv.",
      T);
  csv_table csv(s.out + "/fpu.csv", {"scheme", "omega", "h_omega", "h", "residual_tol", "solver", "status", "steps",
                                     "iterations_per_step", "max_abs_dH", "max_abs_dI", "seconds"});
  for (double omega : {50.0, 1000.0})
    for (double h_omega : {0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
      out.lines.push_back(one_case<tfem_generated::fpu_k1_exact::scheme>("cG(1) exact", omega, h_omega, T, csv));
      out.lines.push_back(one_case<tfem_generated::fpu_k2_exact::scheme>("cG(2) exact", omega, h_omega, T, csv));
    }
  return out;
}

}  // namespace tfem_stress
