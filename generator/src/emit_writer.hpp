// Internal to stage 4 (emit*.cpp): the header writer shared by the emitter's parts.
//   emit.cpp          the header's skeleton: banner, sizes, parameters, tables
//   emit_kernels.cpp  the model's kernels: H, grad H, Hessian, mass matrix, force
//   emit_forms.cpp    the members of each form, delegating to runtime/tfem/forms/
//   emit_tangent.cpp  the tangent assemblies (unrolled, or loops for large systems)
#pragma once
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <tfem/gen/cse.hpp>
#include <tfem/gen/emit.hpp>

namespace tfem::gen::emit_detail {

using GiNaC::ex;

std::string join(const std::vector<std::string>& v, const std::string& sep);
std::string quoted(const std::string& s);
// Correctly rounded literal of a (long float) table value.
std::string table_literal(const ex& e);
// Value of an exact table entry as a literal; exact rationals stay readable.
std::string entry_literal(const ex& e);
std::vector<std::vector<ex>> rows_of(const GiNaC::matrix& m);

// Collects the symbols an expression set uses, so that only those are declared.
class symbol_namer {
 public:
  // natural_kernel: the names are for a natural-form kernel with n > 3 (cxx_names.hpp).
  explicit symbol_namer(const derived_model& m, bool natural_kernel = false);
  std::function<std::string(const GiNaC::symbol&)> callback();
  // "const double q1 = z[0];" for each used state variable.
  std::string declarations(const std::string& indent, const std::string& array = "z",
                           const std::string& type = "double") const;
  // "const T d_q_ = d[0];" for each used increment symbol (derived_model::dz).
  std::string increment_declarations(const std::string& indent, const std::string& array,
                                     const std::string& type) const;

 private:
  std::map<std::string, int> index_, increment_index_;
  std::set<std::string> params_;
  std::set<std::string> used_;
  bool natural_kernel_ = false;
};

struct hessian_entry {
  int row, col;
};

// Structurally nonzero Hessian entries of the Hamiltonian form.
std::vector<hessian_entry> pattern_of(const ex_matrix& hess);

// For the natural form: which blocks can be nonzero, known from M and V alone.
struct natural_structure {
  std::vector<bool> dM_nonzero;                  // per coordinate
  std::vector<std::vector<bool>> d2M_nonzero;    // per pair
  std::vector<std::vector<bool>> qq_nonzero;     // H_qq pattern
  bool any_dM = false;
  bool diagonal_M = true;                        // all off-diagonal entries of M(q) are zero
};

natural_structure structure_of(const derived_model& m);
std::vector<hessian_entry> natural_pattern(const derived_model& m, const natural_structure& s);

class header_writer {
 public:
  // The structure analysis (which Hessian entries can be nonzero; for the natural form also
  // which derivatives of M) is done once here, and the kernels and the tangents both use it.
  header_writer(const derived_model& m, const scheme_tables& s, const scheme_plan& plan, const emit_options& o)
      : m_(m), s_(s), plan_(plan), o_(o), n_(static_cast<int>(m.n)),
        structure_(m.natural() ? structure_of(m) : natural_structure{}),
        pattern_(m.natural() ? natural_pattern(m, structure_) : pattern_of(m.hess)) {}

  std::string write();

 private:
  std::string ns() const { return scheme_namespace(m_, plan_, o_.iteration, o_.simd_stages); }
  bool eliminated() const { return plan_.form == system_form::eliminated; }
  bool rule_based() const { return plan_.integrals == integral_kind::quadrature_rule; }
  // What the chosen iteration uses (emit.hpp, emitted_iteration).
  bool with_hessian() const { return o_.iteration != emitted_iteration::fixed_point; }
  bool with_tangent() const {
    if (o_.iteration == emitted_iteration::fixed_point) return false;
    if (o_.iteration == emitted_iteration::simplified_newton && plan_.stage_unknowns && !eliminated()) return false;
    return true;
  }
  int n_unknowns() const;
  // --batch: the sweep kernels for SIMD lanes too (emit_options::batch, lane_kernel).
  // The sweeps' kernels as templates usable with a SIMD lane type (--batch, --simd-stages).
  bool lane_kernels() const { return o_.batch > 0 || o_.simd_stages; }
  int stage_count() const;
  // H = T(p) + V(q) in the stage form: dH/dq and dH/dp as kernels of their own
  // (gradient_q, gradient_p), for the fixed point's Gauss-Seidel sweeps.
  bool split_gradient() const;
  // ... and the uncorrected sweep as a member (gauss_seidel_map).
  bool gauss_seidel() const;
  // A natural system with a q-dependent M (n <= 3, stage form): the Gauss-Seidel sweep that
  // applies M(q)^-1 of the current q stages to the new p stages (mass_gauss_seidel_map).
  bool mass_gauss_seidel() const;
  // The tangent is assembled by loops (runtime/tfem/forms) instead of one assignment per entry.
  bool loop_tangent() const { return n_unknowns() > o_.max_unrolled_unknowns; }

  // emit.cpp
  void banner();
  void sizes();
  void parameters();
  void tables();
  void table(const std::string& name, const std::string& dims, const std::vector<std::vector<ex>>& rows);
  void vector_table(const std::string& name, const std::string& dims, const std::vector<ex>& v);
  void includes();

  // emit_kernels.cpp
  std::string assign_block(const std::vector<ex>& exprs, const std::vector<std::string>& targets,
                           const std::string& indent, symbol_namer& names, cse_program& prog,
                           std::vector<int>& handles, const std::string& type = "double");
  std::string simple_function(const std::vector<ex>& exprs, const std::vector<std::string>& targets,
                              const std::string& type = "double");
  void initial_state();
  void invariants();
  void events();
  void time_scale();
  void pattern_decl(const std::vector<hessian_entry>& pat);
  // A kernel's text made usable with a SIMD lane type T (--batch): std::f(x) becomes f(x)
  // with `using std::f;` at the top (argument-dependent lookup finds xsimd's f for a batch,
  // the using-declaration std's for double and long double), and the fault test
  // `if (!(a && b)) return 1;` becomes the mask of failing lanes, returned at the end
  // (tfem::lanes::failing), so that one lane's fault leaves the others' gradients computed.
  static std::string lane_kernel(const std::string& text);
  void hamiltonian_functions();
  // H(z + d) - H(z) without subtracting two values of H (difference.hpp): the rules (26) and
  // (47) are formed from it; emits_difference() also for the corrected Gauss rule (k > 1).
  bool with_difference() const;
  bool emits_difference() const;
  void hamiltonian_difference();
  void natural_split_gradient();
  void natural_functions(bool with_hessian);
  void natural_function_small(const natural_structure& st, const std::vector<hessian_entry>& pat, int what);
  void natural_function(const natural_structure& st, const std::vector<hessian_entry>& pat, int what);
  void eliminated_functions();
  void mass_matrix_inverse();
  bool constant_mass_is_diagonal() const;
  void stage_eigen_tables(const rk_tableau& t);
  void equip_tables(const rk_tableau& t);

  // emit_forms.cpp
  void shape();
  void vector_field();
  void form_members();
  void stage_members();
  void nodal_members();
  void eliminated_members();
  void divided_difference_members();
  void discrete_gradient_members();

  // emit_tangent.cpp
  void stage_tangent();
  void nodal_tangent();
  // (row, column) of each structurally nonzero Hessian entry -> its position in hs[], the
  // order of hessian_pattern; the unrolled tangents index hs[] through it.
  std::map<std::pair<int, int>, int> hessian_positions() const;

  const derived_model& m_;
  const scheme_tables& s_;
  const scheme_plan& plan_;
  const emit_options& o_;
  int n_;
  const natural_structure structure_;        // natural form only
  const std::vector<hessian_entry> pattern_;  // the emitted hessian_pattern, in its order
  std::ostringstream out_;
};

}  // namespace tfem::gen::emit_detail
