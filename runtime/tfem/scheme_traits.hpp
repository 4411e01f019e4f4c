// What a generated (or hand-written) scheme header offers, detected at compile time, so
// that a header generated for one iteration (docs/generated-interface.md: a fixed-point
// header has no Hessian and no tangent) compiles with the runtime and pays nothing for
// the iterations it leaves out.
#pragma once
#include <type_traits>
#include <utility>

namespace tfem {

namespace detail {
constexpr bool same_text(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}
}  // namespace detail

template <class S, class = void>
struct has_residual_tangent : std::false_type {};
template <class S>
struct has_residual_tangent<S, std::void_t<decltype(S::residual_tangent(
                                   std::declval<const typename S::parameters&>(), std::declval<const double*>(),
                                   std::declval<const double*>(), 0.0, std::declval<double*>(),
                                   std::declval<double*>()))>> : std::true_type {};

template <class S, class = void>
struct has_fixed_point_map : std::false_type {};
template <class S>
struct has_fixed_point_map<S, std::void_t<decltype(S::fixed_point_map(
                                  std::declval<const typename S::parameters&>(), std::declval<const double*>(),
                                  std::declval<const double*>(), 0.0, std::declval<double*>()))>> : std::true_type {};

// A Gauss-Seidel sweep of the same fixed point (stage form of H = T(p) + V(q),
// forms/stage_form.hpp); the fixed-point iteration prefers it to fixed_point_map.
template <class S, class = void>
struct has_gauss_seidel_map : std::false_type {};
template <class S>
struct has_gauss_seidel_map<S, std::void_t<decltype(S::gauss_seidel_map(
                                   std::declval<const typename S::parameters&>(), std::declval<const double*>(),
                                   std::declval<const double*>(), 0.0, std::declval<double*>()))>> : std::true_type {};

// The Gauss-Seidel sweep of a natural system with a q-dependent M
// (forms::stage_mass_gauss_seidel_map): it reads the p stages too.
template <class S, class = void>
struct has_mass_gauss_seidel_map : std::false_type {};
template <class S>
struct has_mass_gauss_seidel_map<S, std::void_t<decltype(S::mass_gauss_seidel_map(
                                        std::declval<const typename S::parameters&>(), std::declval<const double*>(),
                                        std::declval<const double*>(), 0.0, std::declval<double*>()))>>
    : std::true_type {};

// The two halves of grad H for H = T(p) + V(q): gradient_q reads only q, gradient_p only p
// (emitted for separable stage forms, with or without the energy correction).
template <class S, class = void>
struct has_split_gradient : std::false_type {};
template <class S>
struct has_split_gradient<S, std::void_t<decltype(S::gradient_q(std::declval<const typename S::parameters&>(),
                                                                std::declval<const double*>(),
                                                                std::declval<double*>())),
                                         decltype(S::gradient_p(std::declval<const typename S::parameters&>(),
                                                                std::declval<const double*>(),
                                                                std::declval<double*>()))>> : std::true_type {};

// The eliminated form's map multiplied out (Einv_e, Einv_W): the fixed point then runs on
// forms::eliminated_prepared_map, prepared once per step.
template <class S, class = void>
struct has_eliminated_products : std::false_type {};
template <class S>
struct has_eliminated_products<S, std::void_t<decltype(S::Einv_e), decltype(S::Einv_W)>> : std::true_type {};

template <class S, class = void>
struct has_gradient_hessian : std::false_type {};
template <class S>
struct has_gradient_hessian<S, std::void_t<decltype(S::gradient_hessian(
                                   std::declval<const typename S::parameters&>(), std::declval<const double*>(),
                                   std::declval<double*>(), std::declval<double*>())),
                                           decltype(S::hessian_pattern), decltype(S::n_hessian)>> : std::true_type {};

template <class S, class = void>
struct has_generated_iteration : std::false_type {};
template <class S>
struct has_generated_iteration<S, std::void_t<decltype(S::iteration)>> : std::true_type {};

template <class S, class = void>
struct declares_unknowns : std::false_type {};
template <class S>
struct declares_unknowns<S, std::void_t<decltype(S::unknowns)>> : std::true_type {};

// Whether the scheme's constant mass matrix is diagonal (eliminated form; headers without
// the flag: dense).
template <class S, class = void>
struct has_mass_matrix_diagonal_flag : std::false_type {};
template <class S>
struct has_mass_matrix_diagonal_flag<S, std::void_t<decltype(S::mass_matrix_diagonal)>> : std::true_type {};
template <class S>
constexpr bool mass_matrix_is_diagonal() {
  if constexpr (has_mass_matrix_diagonal_flag<S>::value) return S::mass_matrix_diagonal;
  else return false;
}

// The Runge-Kutta form (A.1)-(A.3): unknowns Y_l = z(xi_l) - z_1 and the table a of the
// stage equations Y_l = h sum_m a_lm Jmat grad H(z_1 + Y_m).
template <class S>
constexpr bool is_stage_form() {
  if constexpr (declares_unknowns<S>::value) return detail::same_text(S::unknowns, "stage increments");
  else return false;
}

// Whether R(x) = x - Phi(x) already (the preconditioner S of the fixed-point form is the
// identity): the stage form, and the full form with k = 1 (A = 1: (26), (47), midpoint,
// trapezoidal). Then a header without fixed_point_map can still run the fixed point.
template <class S>
constexpr bool residual_is_fixed_point_form() {
  if constexpr (is_stage_form<S>()) return true;
  else if constexpr (declares_unknowns<S>::value) return S::k == 1 && detail::same_text(S::unknowns, "nodal increments");
  else return S::k == 1 && S::n_unknowns == S::n_state;
}

template <class S>
constexpr bool supports_fixed_point() {
  return has_fixed_point_map<S>::value || residual_is_fixed_point_form<S>();
}
// Energy-exact stage form (forms/energy_correction.hpp): the scalar correction mu is
// solved inside the fixed-point iteration only.
template <class S, class = void>
struct has_energy_correction_flag : std::false_type {};
template <class S>
struct has_energy_correction_flag<S, std::void_t<decltype(S::energy_correction)>> : std::true_type {};
template <class S>
constexpr bool has_energy_correction() {
  if constexpr (has_energy_correction_flag<S>::value) return S::energy_correction;
  else return false;
}

// EQUIP stage form (forms/equip.hpp): declares equip = true besides energy_correction = true
// (the same fixed-point-only solve of one scalar per element, its own map and end value).
template <class S, class = void>
struct has_equip_flag : std::false_type {};
template <class S>
struct has_equip_flag<S, std::void_t<decltype(S::equip)>> : std::true_type {};
template <class S>
constexpr bool has_equip() {
  if constexpr (has_equip_flag<S>::value) return S::equip;
  else return false;
}

// Simplified Newton: in the stage form from the Hessian at z_1 (no tangent needed),
// otherwise by freezing the exact tangent for the step.
template <class S>
constexpr bool supports_simplified_newton() {
  if constexpr (has_energy_correction<S>()) return false;
  else if constexpr (is_stage_form<S>()) return has_gradient_hessian<S>::value || has_residual_tangent<S>::value;
  else return has_residual_tangent<S>::value;
}
template <class S>
constexpr bool supports_newton() {
  return has_residual_tangent<S>::value && !has_energy_correction<S>();
}

}  // namespace tfem
