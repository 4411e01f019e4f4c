// Section 4.2: quadratic elements (k = 2) on the pendulum with N-point Gauss rules. Fig. 6:
// L2 error (36) of q; Fig. 7: energy error (37). No exact quadrature exists for k = 2
// (the divided difference (26) is for k = 1), so gauss:8 stands in for it: it
// integrates polynomials of degree 15 exactly, and its energy error sits at round-off.
#include "pendulum_sweep.hpp"
#include "study_pendulum_k2_gauss_1.hpp"
#include "study_pendulum_k2_gauss_2.hpp"
#include "study_pendulum_k2_gauss_3.hpp"
#include "study_pendulum_k2_gauss_4.hpp"
#include "study_pendulum_k2_gauss_8.hpp"

namespace tfem_study {

std::vector<figure> pendulum_k2(const settings& s) {
  namespace g = tfem_generated;
  using g1 = g::pendulum_k2_gauss_1::scheme;
  const auto r1 = pendulum_sweep<g1>(s);
  const auto r2 = pendulum_sweep<g::pendulum_k2_gauss_2::scheme>(s);
  const auto r3 = pendulum_sweep<g::pendulum_k2_gauss_3::scheme>(s);
  const auto r4 = pendulum_sweep<g::pendulum_k2_gauss_4::scheme>(s);
  const auto r8 = pendulum_sweep<g::pendulum_k2_gauss_8::scheme>(s);

  figure f6 = convergence_figure("fig6", "Fig. 6: pendulum, cG(2), L2 error (36) of q", "||q_h - q_*||_{L2(0,8)}",
                                 s.pendulum_h, floor_relative * pendulum_reference_norm<g1>(s, 0));
  f6.curves.push_back(make_curve("gauss:1", "1 Gauss point", r1, &run_errors::l2_q, &run_errors::l2_q_nodes));
  f6.curves.push_back(make_curve("gauss:2", "2 Gauss points", r2, &run_errors::l2_q, &run_errors::l2_q_nodes));
  f6.curves.push_back(make_curve("gauss:3", "3 Gauss points", r3, &run_errors::l2_q, &run_errors::l2_q_nodes));

  figure f7 = convergence_figure("fig7", "Fig. 7: pendulum, cG(2), energy error (37)", "e_H", s.pendulum_h,
                                 floor_relative * pendulum_energy_scale<g1>());
  f7.curves.push_back(make_curve("gauss:1", "1 Gauss point", r1, &run_errors::e_H));
  f7.curves.push_back(make_curve("gauss:2", "2 Gauss points", r2, &run_errors::e_H));
  f7.curves.push_back(make_curve("gauss:3", "3 Gauss points", r3, &run_errors::e_H));
  f7.curves.push_back(make_curve("gauss:4", "4 Gauss points", r4, &run_errors::e_H));
  f7.curves.push_back(make_curve("gauss:8", "8 Gauss points (stand-in for exact)", r8, &run_errors::e_H));
  return {f6, f7};
}

}  // namespace tfem_study
