// The runtime's iterations as the benchmarks select and count them. newton_options gains
// `iteration` (tfem::iteration_kind: automatic, fixed_point, simplified_newton, newton),
// step_report `sweeps` and `evaluations`; a runtime without them has full Newton only.
// Detected at compile time, so the benchmarks build against either runtime: with the old
// one every kind but newton reports "not available" instead of failing to compile.
#pragma once
#include <tfem/newton.hpp>
#include <type_traits>
#include <utility>

namespace bench {

// Indices as in tfem::iteration_kind.
enum class iteration { automatic = 0, fixed_point = 1, simplified_newton = 2, newton = 3 };
constexpr iteration all_iterations[] = {iteration::fixed_point, iteration::simplified_newton, iteration::newton,
                                        iteration::automatic};

inline const char* iteration_name(iteration i) {
  switch (i) {
    case iteration::automatic: return "auto";
    case iteration::fixed_point: return "fixed-point";
    case iteration::simplified_newton: return "simplified-newton";
    case iteration::newton: return "newton";
  }
  return "?";
}

namespace detail {
template <class O, class = void>
struct has_iteration_member : std::false_type {};
template <class O>
struct has_iteration_member<O, std::void_t<decltype(std::declval<O&>().iteration)>> : std::true_type {};
template <class R, class = void>
struct has_sweeps_member : std::false_type {};
template <class R>
struct has_sweeps_member<R, std::void_t<decltype(std::declval<const R&>().sweeps)>> : std::true_type {};
template <class R, class = void>
struct has_evaluations_member : std::false_type {};
template <class R>
struct has_evaluations_member<R, std::void_t<decltype(std::declval<const R&>().evaluations)>> : std::true_type {};
template <class R, class = void>
struct has_result_sweeps : std::false_type {};
template <class R>
struct has_result_sweeps<R, std::void_t<decltype(std::declval<const R&>().fixed_point_sweeps)>> : std::true_type {};
template <class R, class = void>
struct has_result_evaluations : std::false_type {};
template <class R>
struct has_result_evaluations<R, std::void_t<decltype(std::declval<const R&>().residual_evaluations)>>
    : std::true_type {};
template <class R, class = void>
struct has_steps_by_kind : std::false_type {};
template <class R>
struct has_steps_by_kind<R, std::void_t<decltype(std::declval<const R&>().steps_by_kind[0])>> : std::true_type {};
template <class Stepper, class Options, class = void>
struct has_supports : std::false_type {};
template <class Stepper, class Options>
struct has_supports<Stepper, Options, std::void_t<decltype(Stepper::supports(std::declval<Options&>().iteration))>>
    : std::true_type {};
}  // namespace detail

constexpr bool runtime_has_iterations = detail::has_iteration_member<tfem::newton_options>::value;

// Options selecting iteration i; false if this runtime does not have it.
template <class Options = tfem::newton_options>
bool select_iteration(Options& options, iteration i) {
  if constexpr (detail::has_iteration_member<Options>::value) {
    options.iteration = static_cast<std::remove_reference_t<decltype(options.iteration)>>(static_cast<int>(i));
    return true;
  } else {
    (void)options;
    return i == iteration::newton;
  }
}

// Whether the stepper's scheme can run iteration i (cg_stepper::supports: e.g. the fixed
// point needs the header's fixed_point_map in the eliminated form).
template <class Stepper, class Options = tfem::newton_options>
bool stepper_supports(iteration i) {
  if constexpr (detail::has_supports<Stepper, Options>::value) {
    using kind = std::remove_reference_t<decltype(std::declval<Options&>().iteration)>;
    return Stepper::supports(static_cast<kind>(static_cast<int>(i)));
  } else {
    Options o;
    return select_iteration(o, i);
  }
}

// Fixed-point sweeps and residual / map evaluations of one step (0 and the Newton count
// for a runtime without them: one residual-and-tangent evaluation per iteration).
template <class Report>
int sweeps_of(const Report& r) {
  if constexpr (detail::has_sweeps_member<Report>::value) return r.sweeps;
  else return 0;
}
template <class Report>
int evaluations_of(const Report& r) {
  if constexpr (detail::has_evaluations_member<Report>::value) return r.evaluations;
  else return r.iterations;
}

// The same over an integration (tfem::integrate_result).
template <class Result>
double result_sweeps(const Result& r) {
  if constexpr (detail::has_result_sweeps<Result>::value) return double(r.fixed_point_sweeps);
  else return 0.0;
}
template <class Result>
double result_evaluations(const Result& r) {
  if constexpr (detail::has_result_evaluations<Result>::value) return double(r.residual_evaluations);
  else return double(r.newton_iterations);
}
// Steps taken by each iteration (index as in `iteration`); with the old runtime all Newton.
template <class Result>
void result_steps_by_kind(const Result& r, double (&out)[4]) {
  for (int i = 0; i < 4; ++i) out[i] = 0.0;
  if constexpr (detail::has_steps_by_kind<Result>::value) {
    for (int i = 0; i < 4; ++i) out[i] = double(r.steps_by_kind[i]);
  } else {
    out[static_cast<int>(iteration::newton)] = double(r.steps);
  }
}

}  // namespace bench
