// Work-precision tasks for the peer libraries, built into the same program.
#pragma once
#include "study.hpp"

namespace bench {

// Boost.Odeint: runge_kutta4 at fixed steps, runge_kutta_dopri5 and runge_kutta_fehlberg78
// with step-size control, and (separable H) symplectic_rkn_sb3a_mclachlan.
void add_odeint_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);

// SUNDIALS CVODE, BDF and Adams, Newton with a dense linear solver and analytic Jacobian.
void add_cvode_tasks(const test_case& c, const sweep_options& opt, std::vector<task>& out);

}  // namespace bench
