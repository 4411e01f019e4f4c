// Reference solutions z_*(t) for the error norms (36) and (53).
//  - Pendulum (section 4): the exact solution in Jacobi elliptic functions
//    (tests/numerics/pendulum_exact.hpp), so the norms see the scheme's error only,
//    unlike the paper's reference (cG(1) exact quadrature, h = 1e-4; ERRATA.md).
//  - Double pendulum (section 5.2): no closed form; a cG(6) gauss:6 run whose element
//    polynomials (43) give z_*(t) everywhere, not only at its nodes.
#pragma once
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <vector>

#include "pendulum_exact.hpp"

namespace tfem_study {

// z_*(t) = (q, p) of the pendulum released at rest from its initial q (pi/2 in the model).
template <class Parameters>
struct pendulum_reference {
  tfem_test::pendulum_exact exact;
  pendulum_reference(const Parameters& P, double q0) : exact{P.m, P.l, P.g, q0} {}
  void operator()(double t, double* z) const {
    z[0] = exact.q(t);
    z[1] = exact.p(t);
  }
};

// The element polynomials of a uniform-step run of Scheme over [0, T]: z(t) on element n
// (t in [n h, (n+1) h]) is sum_J M_J(alpha) z_J with alpha = t/h - n, (43).
template <class Scheme>
class dense_solution {
 public:
  using stepper_type = tfem::cg_stepper<Scheme>;
  using element_type = typename stepper_type::element_type;
  static constexpr int n_state = Scheme::n_state;

  // Runs with N = round(T / h) steps of exactly T / N. ok() is false if Newton failed.
  dense_solution(double T, double h_target, const typename Scheme::parameters& P = {}) {
    const auto n = static_cast<std::size_t>(std::llround(T / h_target));
    h_ = T / double(n);
    stepper_type stepper(P);
    typename stepper_type::state_type z;
    Scheme::initial_state(P, z.data());
    elements_.reserve(n);
    const auto r = tfem::integrate_n_steps(stepper, z, 0.0, h_, n, [&](const auto&, double t) {
      if (t > 0) elements_.push_back(stepper.last_element());
    });
    ok_ = r.ok();
    message_ = r.message();
  }

  void operator()(double t, double* z) const {
    const double s = t / h_;
    auto n = static_cast<std::ptrdiff_t>(std::floor(s));
    n = std::clamp<std::ptrdiff_t>(n, 0, static_cast<std::ptrdiff_t>(elements_.size()) - 1);
    double M[Scheme::k + 1];
    Scheme::shape(s - double(n), M);
    Eigen::Map<Eigen::Matrix<double, n_state, 1>> out(z);
    out.setZero();
    for (int J = 0; J <= Scheme::k; ++J) out += M[J] * elements_[n].col(J);
  }

  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  double h() const { return h_; }
  std::size_t steps() const { return elements_.size(); }

 private:
  std::vector<element_type> elements_;
  double h_ = 0;
  bool ok_ = false;
  std::string message_;
};

}  // namespace tfem_study
