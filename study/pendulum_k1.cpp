// Section 4.1: linear elements (k = 1) on the pendulum. Figs. 3 and 4 compare the L2
// errors (36) of q and p for the quadratures (26) exact, (29) midpoint, (31) trapezoidal
// and (33) two-point Gauss; Fig. 5 the energy error (37), with three-point Gauss added.
#include <tuple>

#include "pendulum_sweep.hpp"
#include "study_pendulum_k1_exact.hpp"
#include "study_pendulum_k1_gauss_2.hpp"
#include "study_pendulum_k1_gauss_3.hpp"
#include "study_pendulum_k1_midpoint.hpp"
#include "study_pendulum_k1_trapezoidal.hpp"

namespace tfem_study {

std::vector<figure> pendulum_k1(const settings& s) {
  namespace g = tfem_generated;
  using exact = g::pendulum_k1_exact::scheme;
  const auto r_exact = pendulum_sweep<exact>(s);
  const auto r_mid = pendulum_sweep<g::pendulum_k1_midpoint::scheme>(s);
  const auto r_trap = pendulum_sweep<g::pendulum_k1_trapezoidal::scheme>(s);
  const auto r_g2 = pendulum_sweep<g::pendulum_k1_gauss_2::scheme>(s);
  const auto r_g3 = pendulum_sweep<g::pendulum_k1_gauss_3::scheme>(s);
  const double q_floor = floor_relative * pendulum_reference_norm<exact>(s, 0);
  const double H_floor = floor_relative * pendulum_energy_scale<exact>();

  figure f3 = convergence_figure("fig3", "Fig. 3: pendulum, cG(1), L2 error (36) of q", "||q_h - q_*||_{L2(0,8)}",
                                 s.pendulum_h, q_floor);
  figure f4 = convergence_figure("fig4", "Fig. 4: pendulum, cG(1), L2 error (36) of p", "||p_h - p_*||_{L2(0,8)}",
                                 s.pendulum_h, floor_relative * pendulum_reference_norm<exact>(s, 1));
  using member = double run_errors::*;
  for (auto [f, field, nodal] : {std::tuple<figure*, member, member>{&f3, &run_errors::l2_q, &run_errors::l2_q_nodes},
                                 std::tuple<figure*, member, member>{&f4, &run_errors::l2_p, &run_errors::l2_p_nodes}}) {
    f->curves.push_back(make_curve("exact", "exact (26)", r_exact, field, nodal));
    f->curves.push_back(make_curve("midpoint", "midpoint (29)", r_mid, field, nodal));
    f->curves.push_back(make_curve("trapezoidal", "trapezoidal (31)", r_trap, field, nodal));
    f->curves.push_back(make_curve("gauss:2", "2-point Gauss (33)", r_g2, field, nodal));
  }

  figure f5 = convergence_figure("fig5", "Fig. 5: pendulum, cG(1), energy error (37)", "e_H", s.pendulum_h, H_floor);
  f5.curves.push_back(make_curve("midpoint", "midpoint (29)", r_mid, &run_errors::e_H));
  f5.curves.push_back(make_curve("trapezoidal", "trapezoidal (31)", r_trap, &run_errors::e_H));
  f5.curves.push_back(make_curve("gauss:2", "2-point Gauss", r_g2, &run_errors::e_H));
  f5.curves.push_back(make_curve("gauss:3", "3-point Gauss", r_g3, &run_errors::e_H));
  f5.curves.push_back(make_curve("exact", "exact (26)", r_exact, &run_errors::e_H));
  return {f3, f4, f5};
}

}  // namespace tfem_study
