// Section 4.3: cubic elements (k = 3) on the pendulum with N-point Gauss rules. Fig. 8:
// L2 error (36) of q; Fig. 9: energy error (37), with gauss:8 as the stand-in for exact
// quadrature (none exists for k = 3) to compare gauss:5 with.
#include "pendulum_sweep.hpp"
#include "study_pendulum_k3_gauss_1.hpp"
#include "study_pendulum_k3_gauss_2.hpp"
#include "study_pendulum_k3_gauss_3.hpp"
#include "study_pendulum_k3_gauss_4.hpp"
#include "study_pendulum_k3_gauss_5.hpp"
#include "study_pendulum_k3_gauss_8.hpp"

namespace tfem_study {

std::vector<figure> pendulum_k3(const settings& s) {
  namespace g = tfem_generated;
  using g1 = g::pendulum_k3_gauss_1::scheme;
  const auto r1 = pendulum_sweep<g1>(s);
  const auto r2 = pendulum_sweep<g::pendulum_k3_gauss_2::scheme>(s);
  const auto r3 = pendulum_sweep<g::pendulum_k3_gauss_3::scheme>(s);
  const auto r4 = pendulum_sweep<g::pendulum_k3_gauss_4::scheme>(s);
  const auto r5 = pendulum_sweep<g::pendulum_k3_gauss_5::scheme>(s);
  const auto r8 = pendulum_sweep<g::pendulum_k3_gauss_8::scheme>(s);

  figure f8 = convergence_figure("fig8", "Fig. 8: pendulum, cG(3), L2 error (36) of q", "||q_h - q_*||_{L2(0,8)}",
                                 s.pendulum_h, floor_relative * pendulum_reference_norm<g1>(s, 0));
  f8.curves.push_back(make_curve("gauss:1", "1 Gauss point", r1, &run_errors::l2_q, &run_errors::l2_q_nodes));
  f8.curves.push_back(make_curve("gauss:2", "2 Gauss points", r2, &run_errors::l2_q, &run_errors::l2_q_nodes));
  f8.curves.push_back(make_curve("gauss:3", "3 Gauss points", r3, &run_errors::l2_q, &run_errors::l2_q_nodes));

  figure f9 = convergence_figure("fig9", "Fig. 9: pendulum, cG(3), energy error (37)", "e_H", s.pendulum_h,
                                 floor_relative * pendulum_energy_scale<g1>());
  f9.curves.push_back(make_curve("gauss:1", "1 Gauss point", r1, &run_errors::e_H));
  f9.curves.push_back(make_curve("gauss:2", "2 Gauss points", r2, &run_errors::e_H));
  f9.curves.push_back(make_curve("gauss:3", "3 Gauss points", r3, &run_errors::e_H));
  f9.curves.push_back(make_curve("gauss:4", "4 Gauss points", r4, &run_errors::e_H));
  f9.curves.push_back(make_curve("gauss:5", "5 Gauss points", r5, &run_errors::e_H));
  f9.curves.push_back(make_curve("gauss:8", "8 Gauss points (stand-in for exact)", r8, &run_errors::e_H));
  return {f8, f9};
}

}  // namespace tfem_study
