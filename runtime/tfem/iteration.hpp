// The iterations that solve the nonlinear system of one time element, and how a user
// names them (`tfem run --iteration`, tfem_add_stepper(... ITERATION ...)).
#pragma once
#include <cstring>

namespace tfem {

// fixed_point: x <- Phi(x), gradients only (the system written as x = Phi(x), see
//   docs/generated-interface.md); the cheapest sweep, converges while h L < 1.
// simplified_newton: the Jacobian of the vector field (or the tangent) once per step; in the
//   Runge-Kutta (stage) form the iteration matrix I - h A (x) J is solved through the
//   eigenstructure of A (Hairer & Wanner, Solving ODEs II, IV.8).
// newton: the exact tangent at every iterate (the paper's Table V / Tables II-IV (b)).
// automatic: fixed point while it contracts fast, then simplified Newton, then Newton,
//   decided step by step (cg_stepper).
enum class iteration_kind { automatic = 0, fixed_point = 1, simplified_newton = 2, newton = 3 };
constexpr int n_iteration_kinds = 4;

inline const char* to_string(iteration_kind k) {
  switch (k) {
    case iteration_kind::automatic: return "auto";
    case iteration_kind::fixed_point: return "fixed-point";
    case iteration_kind::simplified_newton: return "simplified-newton";
    case iteration_kind::newton: return "newton";
  }
  return "unknown";
}

// The names of to_string; false if `text` is none of them.
inline bool parse_iteration(const char* text, iteration_kind& out) {
  for (int i = 0; i < n_iteration_kinds; ++i) {
    const auto k = static_cast<iteration_kind>(i);
    if (std::strcmp(text, to_string(k)) == 0) {
      out = k;
      return true;
    }
  }
  return false;
}

}  // namespace tfem
