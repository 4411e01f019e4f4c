// Stage 4 of the generator: print one self-contained C++ header per
// (model, k, quadrature), following docs/generated-interface.md. The header holds the
// tables and the model's kernels (CSE'd expressions, unrolled tangent assemblies); the
// model-independent loops of each form live in the runtime (runtime/tfem/forms/) and
// the header's members delegate to them.
#pragma once
#include <string>

#include <tfem/gen/derive.hpp>
#include <tfem/gen/plan.hpp>
#include <tfem/gen/scheme.hpp>

namespace tfem::gen {

#ifndef TFEM_GENERATOR_VERSION
#error "TFEM_GENERATOR_VERSION (the project version) is defined by generator/CMakeLists.txt"
#endif
constexpr const char* generator_version = TFEM_GENERATOR_VERSION;

// Which iteration the header serves: only what it uses is emitted.
//  - fixed_point: fixed_point_map and the residual, with gradients / forces only (no
//    gradient_hessian, hessian_pattern, force_jacobian or residual_tangent);
//  - simplified_newton: as newton, but the stage form has no residual_tangent (the runtime
//    builds I - h a (x) J from gradient_hessian at z_1 and the table a); the other forms
//    keep residual_tangent (the runtime freezes the full tangent per step);
//  - newton and automatic: everything.
enum class emitted_iteration { automatic, fixed_point, simplified_newton, newton };

// "automatic", "fixed-point", "simplified-newton", "newton" (the header's `iteration`).
std::string iteration_name(emitted_iteration it);
// The inverse of iteration_name; throws std::invalid_argument naming the accepted values.
emitted_iteration parse_iteration(const std::string& name);

// Systems with more Newton unknowns than this get a loop-based tangent assembly instead
// of one assignment per entry of K (whose compile time grows as n_unknowns^2).
constexpr int max_unrolled_unknowns = 64;

struct emit_options {
  std::string source_label;  // how the banner names the model file (e.g. "models/pendulum.toml")
  emitted_iteration iteration = emitted_iteration::automatic;
  int max_unrolled_unknowns = tfem::gen::max_unrolled_unknowns;
  // --batch W (W > 0): the kernels the fixed point sweeps (gradient, gradient_q, gradient_p)
  // become templates usable with a SIMD lane type (unqualified math calls found by ADL,
  // faults as a mask of lanes: tfem/lanes.hpp), and the header declares batch_width = W
  // for tfem::batch_stepper (docs/batch.md). 0: the header is unchanged.
  int batch = 0;
  // --simd-stages: the same lane kernels, and the stage form's sweeps and residual evaluate
  // the k stage gradients side by side in SIMD lanes (tfem/forms/stage_lanes.hpp, xsimd).
  bool simd_stages = false;
};

// The namespace of a scheme: tfem_generated::<model>_k<K>_<quadrature id>, with
// _<iteration> appended for an iteration other than automatic and _simd_stages for a header
// of --simd-stages (so that it can sit beside the plain header of the same scheme).
std::string scheme_namespace(const derived_model& m, const scheme_tables& s);
std::string scheme_namespace(const derived_model& m, const scheme_plan& p,
                             emitted_iteration it = emitted_iteration::automatic, bool simd_stages = false);

std::string emit_header(const derived_model& m, const scheme_tables& s, const scheme_plan& plan,
                        const emit_options& opt);

}  // namespace tfem::gen
