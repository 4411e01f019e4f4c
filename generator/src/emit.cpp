#include "emit.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "cse.hpp"

namespace tfem {

using GiNaC::ex;

namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string table_literal(const ex& e) { return cxx_literal(GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e))); }

// Value of an exact table entry as a literal; exact rationals stay readable.
std::string entry_literal(const ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return cxx_literal(GiNaC::ex_to<GiNaC::numeric>(e));
  return cxx_literal(GiNaC::numeric(to_double(e)));
}

// Collects the symbols an expression set uses, so that only those are declared.
class symbol_namer {
 public:
  explicit symbol_namer(const derived_model& m) {
    for (std::size_t i = 0; i < m.n; ++i) {
      index_[m.q[i].get_name()] = static_cast<int>(i);
      index_[m.p[i].get_name()] = static_cast<int>(m.n + i);
    }
    for (const auto& s : m.params) params_.insert(s.get_name());
  }
  std::function<std::string(const GiNaC::symbol&)> callback() {
    return [this](const GiNaC::symbol& s) {
      const std::string name = s.get_name();
      if (params_.count(name)) return "P." + name;
      used_.insert(name);
      return name;
    };
  }
  // "const double q1 = z[0];" for each used state variable.
  std::string declarations(const std::string& indent, const std::string& array = "z",
                           const std::string& type = "double") const {
    std::vector<std::pair<int, std::string>> v;
    for (const auto& name : used_) v.push_back({index_.at(name), name});
    std::sort(v.begin(), v.end());
    std::string out;
    for (const auto& [i, name] : v)
      out += indent + "const " + type + " " + name + " = " + array + "[" + std::to_string(i) + "];\n";
    return out;
  }

 private:
  std::map<std::string, int> index_;
  std::set<std::string> params_;
  std::set<std::string> used_;
};

struct hessian_entry {
  int row, col;
};

// Structurally nonzero Hessian entries of the Hamiltonian form.
std::vector<hessian_entry> pattern_of(const ex_matrix& hess) {
  std::vector<hessian_entry> out;
  for (std::size_t a = 0; a < hess.size(); ++a)
    for (std::size_t b = 0; b < hess.size(); ++b)
      if (!hess[a][b].is_zero()) out.push_back({static_cast<int>(a), static_cast<int>(b)});
  return out;
}

// For the natural form: which blocks can be nonzero, known from M and V alone.
struct natural_structure {
  std::vector<bool> dM_nonzero;                  // per coordinate
  std::vector<std::vector<bool>> d2M_nonzero;    // per pair
  std::vector<std::vector<bool>> qq_nonzero;     // H_qq pattern
  bool any_dM = false;
  bool diagonal_M = true;                        // all off-diagonal entries of M(q) are zero
};

natural_structure structure_of(const derived_model& m) {
  natural_structure s;
  const std::size_t n = m.n;
  s.dM_nonzero.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.dM_nonzero[i] = !all_zero(m.dM[i]);
    s.any_dM = s.any_dM || s.dM_nonzero[i];
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && !m.M[i][j].is_zero()) s.diagonal_M = false;
  s.d2M_nonzero.assign(n, std::vector<bool>(n));
  s.qq_nonzero.assign(n, std::vector<bool>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      s.d2M_nonzero[i][j] = !all_zero(m.d2M[i][j]);
      s.qq_nonzero[i][j] = !m.d2V[i][j].is_zero() || s.d2M_nonzero[i][j] ||
                           (s.dM_nonzero[i] && s.dM_nonzero[j]);
    }
  return s;
}

std::vector<hessian_entry> natural_pattern(const derived_model& m, const natural_structure& s) {
  const int n = static_cast<int>(m.n);
  std::vector<hessian_entry> out;
  for (int a = 0; a < 2 * n; ++a)
    for (int b = 0; b < 2 * n; ++b) {
      const bool aq = a < n, bq = b < n;
      if (aq && bq && !s.qq_nonzero[a][b]) continue;
      // H_pp = M^-1 is diagonal when M is.
      if (!aq && !bq && a != b && s.diagonal_M) continue;
      // H_{q_i p_j} = -(M^-1 dM/dq_i v)_j vanishes structurally when dM/dq_i = 0.
      if (aq && !bq && !s.dM_nonzero[a]) continue;
      if (!aq && bq && !s.dM_nonzero[b]) continue;
      out.push_back({a, b});
    }
  return out;
}

class header_writer {
 public:
  header_writer(const derived_model& m, const scheme_tables& s, const scheme_plan& plan, const emit_options& o)
      : m_(m), s_(s), plan_(plan), o_(o), n_(static_cast<int>(m.n)) {}

  std::string write() {
    banner();
    out_ << "#pragma once\n#include <array>\n#include <cmath>\n";
    if (m_.natural() && n_ > 3) out_ << "\n#include <Eigen/Dense>\n";
    out_ << "\nnamespace " << ns() << " {\n\n";
    out_ << "struct scheme {\n";
    sizes();
    parameters();
    tables();
    initial_state();
    const bool eliminated = plan_.form == system_form::eliminated;
    if (m_.natural()) natural_functions(!eliminated); else hamiltonian_functions();
    if (eliminated) eliminated_functions();
    invariants();
    shape();
    vector_field();
    if (eliminated) residuals_eliminated();
    else if (plan_.integrals == integral_kind::divided_difference) residuals_divided_difference();
    else if (plan_.integrals == integral_kind::discrete_gradient) residuals_discrete_gradient();
    else if (plan_.stage_unknowns) residuals_stage();
    else residuals();
    unknown_mapping();
    out_ << "};\n\n}  // namespace " << ns() << "\n";
    return out_.str();
  }

 private:
  std::string ns() const { return scheme_namespace(m_, plan_); }
  bool eliminated() const { return plan_.form == system_form::eliminated; }
  bool rule_based() const { return plan_.integrals == integral_kind::quadrature_rule; }

  void banner() {
    const std::string form = m_.natural() ? "natural (M(q), V(q))" : "Hamiltonian";
    out_ << "// DO NOT EDIT: generated by tfem-gen " << generator_version << " from " << o_.source_label << "\n"
         << "// Model: " << m_.source.name << (m_.source.title.empty() ? "" : " (" + m_.source.title + ")") << ", "
         << form << " form, " << n_ << " degree(s) of freedom.\n"
         << "// Scheme: cG(" << plan_.k << ") time finite element (Betsch & Steinmann 2000), quadrature "
         << plan_.explanation << ".\n";
    if (eliminated())
      out_ << "// Eliminated form (Tables II-IV generalised to any k and n): Newton on the nodal\n"
           << "// increments of q only; the momenta follow from the update formulas.\n";
    else if (plan_.stage_unknowns)
      out_ << "// Full z = (q, p) system of Table V generalised to any k: residual (41) in the stage\n"
           << "// increments Y_l = z(xi_l) - z_1 (a rule with k nodes: the Runge-Kutta form (A.1)-(A.3))\n"
           << "// and its exact tangent.\n";
    else
      out_ << "// Full z = (q, p) system of Table V generalised to any k: residual (41) in the\n"
           << "// increments d_J = z_J - z_1 and its exact tangent.\n";
    out_ << "// Interface: docs/generated-interface.md.\n"
         << "// Regenerate: tfem gen " << o_.source_label << " --k " << plan_.k << " --quadrature "
         << plan_.requested.name() << " -o <file>\n";
  }

  void sizes() {
    const auto& src = m_.source;
    std::vector<std::string> names;
    for (const auto& q : src.q_names) names.push_back(quoted(q));
    for (const auto& p : src.p_names) names.push_back(quoted(p));
    std::vector<std::string> inv;
    for (const auto& i : src.invariants) inv.push_back(quoted(i.name));
    out_ << "  static constexpr int ndof = " << n_ << ";\n"
         << "  static constexpr int n_state = " << 2 * n_ << ";\n"
         << "  static constexpr int k = " << s_.k << ";\n"
         << "  static constexpr int n_unknowns = k * " << (eliminated() ? "ndof" : "n_state") << ";\n";
    if (!rule_based() && !eliminated())
      out_ << "  // residual<long double> exists: the runtime refines the converged step with it (cg_stepper).\n"
           << "  static constexpr bool extended_refinement = true;\n";
    if (rule_based()) out_ << "  static constexpr int n_quad = " << s_.rule.nodes.size() << ";\n";
    out_
         << "  static constexpr int n_invariants = " << src.invariants.size() << ";\n"
         << "  static constexpr const char* model_name = " << quoted(src.name) << ";\n"
         << "  static constexpr const char* quadrature_name = " << quoted(plan_.requested.name()) << ";\n"
         << "  static constexpr const char* form = " << quoted(form_name(plan_.form)) << ";\n"
         << "  // What Newton solves for (docs/generated-interface.md).\n"
         << "  static constexpr const char* unknowns = "
         << quoted(eliminated() ? "q increments" : plan_.stage_unknowns ? "stage increments" : "nodal increments")
         << ";\n"
         << "  static constexpr std::array<const char*, n_state> state_names{" << join(names, ", ") << "};\n"
         << "  static constexpr std::array<const char*, n_invariants> invariant_names{" << join(inv, ", ") << "};\n";
    std::vector<std::string> nodes;
    for (const auto& a : s_.element.trial_nodes) nodes.push_back(entry_literal(a));
    out_ << "  static constexpr std::array<double, k + 1> nodes{" << join(nodes, ", ") << "};\n\n";
  }

  void parameters() {
    out_ << "  // Model parameters, defaults from the model file.\n  struct parameters {\n";
    for (const auto& p : m_.source.parameters)
      out_ << "    double " << p.name << " = " << cxx_literal(GiNaC::numeric(p.value)) << ";\n";
    out_ << "  };\n\n";
  }

  // "  static constexpr double NAME[r][c] = {{...}, ...};"
  void table(const std::string& name, const std::string& dims, const std::vector<std::vector<ex>>& rows) {
    out_ << "  static constexpr double " << name << dims << " = {";
    for (std::size_t r = 0; r < rows.size(); ++r) {
      std::vector<std::string> row;
      for (const auto& e : rows[r]) row.push_back(entry_literal(e));
      out_ << (r ? ", " : "") << "{" << join(row, ", ") << "}";
    }
    out_ << "};\n";
  }

  void vector_table(const std::string& name, const std::string& dims, const std::vector<ex>& v) {
    std::vector<std::string> row;
    for (const auto& e : v) row.push_back(entry_literal(e));
    out_ << "  static constexpr double " << name << dims << " = {" << join(row, ", ") << "};\n";
  }

  void tables() {
    const int k = s_.k;
    if (!rule_based()) {
      // (26) and (47) are evaluated literally, except where their differences of H would
      // cancel: there the same integrals are taken with this Gauss rule (exact to degree 15).
      const auto g = gauss_legendre(8, true);
      out_ << "  // 8-point Gauss-Legendre on [0, 1] (rounded from 60 digits), for the cancellation guard.\n";
      vector_table("guard_nodes", "[8]", g.nodes);
      vector_table("guard_weights", "[8]", g.weights);
      out_ << "  // Steps shorter than this fraction of the state's scale use the Gauss guard: there its\n"
           << "  // truncation error is far below round-off, while the long double quotient would lose digits.\n"
           << "  static constexpr double guard_fraction = 1.0 / 1024;\n\n";
      return;
    }
    const std::size_t nq = s_.rule.nodes.size();
    std::vector<std::vector<ex>> rows;
    if (eliminated()) {
      const auto el = eliminate(s_.element);
      std::vector<std::vector<ex>> E(k), G(k);
      std::vector<ex> gm1;
      for (int I = 0; I < k; ++I)
        for (int J = 1; J <= k; ++J) {
          E[I].push_back(el.E(I, J));
          G[I].push_back(el.G(I, J));
        }
      for (int I = 0; I < k; ++I) gm1.push_back(el.g[I] - 1);
      out_ << "  // Eliminated form, in increments Dq_J = q_J - q_1 (rows of E and G sum to zero):\n"
           << "  //   R_I = (1/h) M sum_J E_IJ Dq_J + e_I p_1 + h sum_l W_Il dV/dq(q(xi_l))   (Tables II-IV: R1, K1)\n"
           << "  //   p_J - p_1 = (1/h) M sum_L G_JL Dq_L + g1_J p_1                           (momentum updates)\n";
      table("E", "[k][k]", E);
      vector_table("e", "[k]", el.e);
      table("G", "[k][k]", G);
      vector_table("g1", "[k]", gm1);
    } else if (!plan_.stage_unknowns) {
      for (int I = 0; I < k; ++I) {
        rows.emplace_back();
        for (int J = 0; J < k; ++J) rows.back().push_back(s_.A(I, J));
      }
      out_ << "  // A_IJ = int_0^1 M~_I M'_J d alpha, J = 2..k+1 (exact rationals).\n";
      table("A", "[k][k]", rows);
    }
    std::vector<std::string> xi;
    for (const auto& x : s_.rule.nodes) {
      std::ostringstream os;
      os << x;
      xi.push_back(s_.rule.closed_form ? os.str() : table_literal(x));
    }
    out_ << "  // Quadrature " << s_.rule.spec.name() << ", nodes xi_l = " << join(xi, ", ")
         << (s_.rule.closed_form ? " (closed form)" : " (rounded from 60 digits)") << ".\n";
    if (plan_.stage_unknowns) {
      // a = N^T A^-1 W ((A.1)-(A.3)); D = N^-T maps stage increments to nodal ones.
      const rk_tableau t = tableau(s_);
      GiNaC::matrix NT(nq, k);
      for (std::size_t l = 0; l < nq; ++l)
        for (int J = 0; J < k; ++J) NT(l, J) = s_.N[J][l];
      const GiNaC::matrix D = NT.inverse();
      std::vector<std::vector<ex>> Drows(k, std::vector<ex>(nq));
      for (int J = 0; J < k; ++J)
        for (std::size_t l = 0; l < nq; ++l) Drows[J][l] = D(J, l);
      out_ << "  // Runge-Kutta form of (41) for a rule with k nodes: with a = N^T A^-1 W ((A.1)-(A.3)),\n"
           << "  // (41) reads Y_l = h sum_m a_lm Jmat grad H(z_1 + Y_m) in the stage increments\n"
           << "  // Y_l = z(xi_l) - z_1 = sum_J N_Jl d_J, and d_J = sum_l D_Jl Y_l with D = N^-T.\n";
      table("a", "[n_quad][n_quad]", t.a);
      table("D", "[k][n_quad]", Drows);
      out_ << "  // N_Jl = M_J(xi_l), J = 2..k+1: Y_l = sum_J N_Jl d_J (M_1 drops out, (43)).\n";
      table("N", "[k][n_quad]", s_.N);
      out_ << "\n";
      return;
    }
    out_ << "  // W_Il = w_l M~_I(xi_l): weighted test functions at the quadrature nodes.\n";
    table("W", "[k][n_quad]", s_.W);
    out_ << "  // N_Jl = M_J(xi_l), J = 2..k+1: z(xi_l) = z_1 + sum_J N_Jl d_J (M_1 drops out, (43)).\n";
    table("N", "[k][n_quad]", s_.N);
    out_ << "\n";
    (void)nq;
  }

  // Emits `target[i] = expr_i;` for a list of expressions with shared temporaries.
  std::string assign_block(const std::vector<ex>& exprs, const std::vector<std::string>& targets,
                           const std::string& indent, symbol_namer& names, cse_program& prog,
                           std::vector<int>& handles, const std::string& type = "double") {
    for (const auto& e : exprs) handles.push_back(prog.add_output(e));
    std::string temps = prog.temporaries(indent, type);
    std::string body;
    for (std::size_t i = 0; i < exprs.size(); ++i)
      body += indent + targets[i] + " = " + prog.output_code(handles[i]) + ";\n";
    return names.declarations(indent, "z", type) + temps + body;
  }

  // type: the C++ scalar type of the temporaries ("T" inside the templates on the scalar).
  std::string simple_function(const std::vector<ex>& exprs, const std::vector<std::string>& targets,
                              const std::string& type = "double") {
    symbol_namer names(m_);
    cse_program prog(names.callback());
    std::vector<int> h;
    return assign_block(exprs, targets, "    ", names, prog, h, type);
  }

  void initial_state() {
    std::vector<std::string> targets;
    for (int i = 0; i < 2 * n_; ++i) targets.push_back("z[" + std::to_string(i) + "]");
    out_ << "  // Initial values ([initial] of the model file).\n";
    out_ << "  static void initial_state([[maybe_unused]] const parameters& P, double* z) {\n"
         << simple_function(m_.initial, targets) << "  }\n\n";
  }

  void invariants() {
    std::vector<std::string> targets;
    for (std::size_t i = 0; i < m_.invariants.size(); ++i) targets.push_back("out[" + std::to_string(i) + "]");
    out_ << "  // Monitored invariants ([invariants] of the model file).\n";
    out_ << "  static void invariants([[maybe_unused]] const parameters& P, [[maybe_unused]] const double* z, "
            "[[maybe_unused]] double* out) {\n"
         << simple_function(m_.invariants, targets) << "  }\n\n";
  }

  void pattern_decl(const std::vector<hessian_entry>& pat) {
    out_ << "  // Structurally nonzero entries (row, column) of the Hessian of H in z = (q, p);\n"
         << "  // only these are computed and assembled.\n";
    out_ << "  static constexpr int n_hessian = " << pat.size() << ";\n";
    std::vector<std::string> e;
    for (const auto& h : pat) e.push_back("{" + std::to_string(h.row) + ", " + std::to_string(h.col) + "}");
    out_ << "  static constexpr std::array<std::array<int, 2>, n_hessian> hessian_pattern{{" << join(e, ", ")
         << "}};\n";
    out_ << "  // Position of entry (a, b) in hessian_pattern, or -1 if it is structurally zero.\n"
         << "  static constexpr int hessian_index(int a, int b) {\n"
         << "    for (int e = 0; e < n_hessian; ++e)\n"
         << "      if (hessian_pattern[e][0] == a && hessian_pattern[e][1] == b) return e;\n"
         << "    return -1;\n  }\n\n";
  }

  void hamiltonian_functions() {
    {
      std::vector<std::string> t = {"return"};
      symbol_namer names(m_);
      cse_program prog(names.callback());
      const int h = prog.add_output(m_.H);
      std::string temps = prog.temporaries("    ", "T");
      out_ << "  // H at z; T = long double serves the round-off guards of (26) and (47).\n"
           << "  template <class T = double>\n"
           << "  static T hamiltonian([[maybe_unused]] const parameters& P, const T* z) {\n"
           << names.declarations("    ", "z", "T") << temps << "    return " << prog.output_code(h) << ";\n  }\n\n";
    }
    const auto pat = pattern_of(m_.hess);
    pattern_decl(pat);
    std::vector<std::string> gt;
    for (int i = 0; i < 2 * n_; ++i) gt.push_back("g[" + std::to_string(i) + "]");
    out_ << "  // grad H = (dH/dq, dH/dp) at z. Returns 0 (no fault possible in this form).\n"
         << "  // T = long double serves the extended-precision refinement of (26) and (47) (cg_stepper).\n";
    out_ << "  template <class T = double>\n"
         << "  static int gradient([[maybe_unused]] const parameters& P, const T* z, T* g) {\n"
         << simple_function(m_.grad, gt, "T") << "    return 0;\n  }\n\n";
    std::vector<ex> all = m_.grad;
    std::vector<std::string> targets = gt;
    for (std::size_t e = 0; e < pat.size(); ++e) {
      all.push_back(m_.hess[pat[e].row][pat[e].col]);
      targets.push_back("hs[" + std::to_string(e) + "]");
    }
    out_ << "  // grad H and the Hessian entries listed in hessian_pattern, sharing subexpressions.\n";
    out_ << "  template <class T = double>\n"
         << "  static int gradient_hessian([[maybe_unused]] const parameters& P, const T* z, T* g, "
            "[[maybe_unused]] T* hs) {\n"
         << simple_function(all, targets, "T") << "    return 0;\n  }\n\n";
  }

  // Natural form: with M(q) v = p, dH/dp = v, dH/dq_i = dV/dq_i - 1/2 v' dM/dq_i v; second
  // derivatives with w_j = M^-1 (dM/dq_j v): H_pp = M^-1, H_pq[i][j] = -(w_j)_i,
  // H_qq[i][j] = d2V_ij - 1/2 v' d2M_ij v + (dM_i v) . w_j. M is factorised numerically
  // (Cholesky); no symbolic inverse.
  void natural_functions(bool with_hessian) {
    const auto st = structure_of(m_);
    const auto pat = natural_pattern(m_, st);
    // Up to three degrees of freedom M(q) is inverted numerically in closed form (adjugate
    // over determinant, straight-line scalars): Eigen's general LLT solve costs several times
    // more for such sizes (measured with callgrind in tfem bench). Larger systems keep LLT.
    auto emit = [&](int what) {
      if (n_ <= 3) natural_function_small(st, pat, what);
      else natural_function(st, pat, what);
    };
    emit(0);
    if (with_hessian) pattern_decl(pat);
    emit(1);
    if (with_hessian) emit(2);
  }


  // The natural form for n <= 3 as straight-line scalar code (see natural_functions).
  // what: 0 hamiltonian, 1 gradient, 2 gradient_hessian. Internal names end in '_'
  // (reserved in model files), so they cannot clash with the model's names.
  void natural_function_small(const natural_structure& st, const std::vector<hessian_entry>& pat, int what) {
    const int n = n_;
    const std::string T = "T";
    auto idx = [](int a, int b) { return std::to_string(a) + std::to_string(b); };
    symbol_namer names(m_);
    cse_program prog(names.callback());
    std::vector<ex> exprs;
    std::vector<std::string> targets;
    auto add = [&](const ex& e, const std::string& t) {
      exprs.push_back(e);
      targets.push_back(t);
    };
    // dM/dq_j = +-dM/dq_i for an earlier i (M depends on q_i - q_j, as for the double
    // pendulum): then dM_j v and w_j = M^-1 dM_j v are +-those of i, exactly in floating
    // point, and are not computed twice. copy_of[j] = i (or -1), copy_sign[j] = +-1.
    std::vector<int> copy_of(static_cast<std::size_t>(n), -1), copy_sign(static_cast<std::size_t>(n), 1);
    for (int j = 0; j < n && what >= 1; ++j) {
      if (!st.dM_nonzero[j]) continue;
      for (int i = 0; i < j && copy_of[static_cast<std::size_t>(j)] < 0; ++i) {
        if (!st.dM_nonzero[i] || copy_of[static_cast<std::size_t>(i)] >= 0) continue;
        for (const int sign : {1, -1}) {
          bool same = true;
          for (int r = 0; r < n && same; ++r)
            for (int c = r; c < n && same; ++c)
              same = (m_.dM[j][r][c] - sign * m_.dM[i][r][c]).expand().is_zero();
          if (same) {
            copy_of[static_cast<std::size_t>(j)] = i;
            copy_sign[static_cast<std::size_t>(j)] = sign;
            break;
          }
        }
      }
    }
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) add(m_.M[i][j], "m" + idx(i, j) + "_");
    if (what == 0) add(m_.V, "V_");
    if (what >= 1) {
      for (int i = 0; i < n; ++i) add(m_.dV[i], "dV" + std::to_string(i) + "_");
      for (int i = 0; i < n; ++i)
        for (int r = 0; r < n; ++r)
          for (int c = r; c < n; ++c)
            if (copy_of[static_cast<std::size_t>(i)] < 0 && !m_.dM[i][r][c].is_zero())
              add(m_.dM[i][r][c], "dM" + std::to_string(i) + "_" + idx(r, c) + "_");
    }
    if (what == 2)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // Only the upper triangle (the Hessian is symmetric, see below) and no zero d2V.
          if (!st.qq_nonzero[i][j] || j < i) continue;
          if (!m_.d2V[i][j].is_zero()) add(m_.d2V[i][j], "d2V" + idx(i, j) + "_");
          for (int r = 0; r < n; ++r)
            for (int c = r; c < n; ++c)
              if (!m_.d2M[i][j][r][c].is_zero())
                add(m_.d2M[i][j][r][c], "d2M" + idx(i, j) + "_" + idx(r, c) + "_");
        }
    std::vector<int> handles;
    for (const auto& e : exprs) handles.push_back(prog.add_output(e));
    const std::string temps = prog.temporaries("    ", T);
    static const char* sig[] = {
        "template <class T = double>\n  static T hamiltonian([[maybe_unused]] const parameters& P, const T* z) {",
        "template <class T = double>\n  static int gradient([[maybe_unused]] const parameters& P, const T* z, T* g) {",
        "template <class T = double>\n"
        "  static int gradient_hessian([[maybe_unused]] const parameters& P, const T* z, T* g, T* hs) {"};
    static const char* doc[] = {
        "  // H = 1/2 p' M(q)^-1 p + V(q); NaN if M(q) is not positive definite. T = long double serves\n"
        "  // the round-off guards of (26) and (47).\n",
        "  // grad H at z: with M v = p, dH/dp = v, dH/dq_i = dV/dq_i - 1/2 v' dM/dq_i v.\n"
        "  // Returns 1 if M(q) is not positive definite.\n"
        "  // T = long double serves the extended-precision refinement of (26) and (47) (cg_stepper).\n",
        "  // grad H and the Hessian entries of hessian_pattern: with w_j = M^-1 (dM/dq_j v),\n"
        "  // H_pp = M^-1, H_qp[i][j] = -(w_i)_j, H_qq[i][j] = d2V_ij - 1/2 v' d2M_ij v + (dM_i v) . w_j.\n"
        "  // Returns 1 if M(q) is not positive definite.\n"};
    out_ << doc[what] << "  " << sig[what] << "\n" << names.declarations("    ", "z", T) << temps;
    for (std::size_t e = 0; e < exprs.size(); ++e)
      out_ << "    const " << T << " " << targets[e] << " = " << prog.output_code(handles[e]) << ";\n";
    // Sylvester's criterion and the adjugate.
    const std::string fail = what == 0 ? "return T(NAN);" : "return 1;";
    if (n == 1) {
      out_ << "    if (!(m00_ > 0)) " << fail << "\n";
      out_ << "    const " << T << " i00_ = 1 / m00_;\n";
    } else if (n == 2) {
      out_ << "    const " << T << " det_ = m00_ * m11_ - m01_ * m01_;\n"
           << "    if (!(m00_ > 0 && det_ > 0)) " << fail << "\n"
           << "    const " << T << " r_ = 1 / det_;\n"
           << "    const " << T << " i00_ = m11_ * r_, i01_ = -m01_ * r_, i11_ = m00_ * r_;\n";
    } else {
      out_ << "    const " << T << " c00_ = m11_ * m22_ - m12_ * m12_, c01_ = m02_ * m12_ - m01_ * m22_,"
           << " c02_ = m01_ * m12_ - m02_ * m11_;\n"
           << "    const " << T << " c11_ = m00_ * m22_ - m02_ * m02_, c12_ = m01_ * m02_ - m00_ * m12_,"
           << " c22_ = m00_ * m11_ - m01_ * m01_;\n"
           << "    const " << T << " det_ = m00_ * c00_ + m01_ * c01_ + m02_ * c02_;\n"
           << "    if (!(m00_ > 0 && c22_ > 0 && det_ > 0)) " << fail << "\n"
           << "    const " << T << " r_ = 1 / det_;\n"
           << "    const " << T << " i00_ = c00_ * r_, i01_ = c01_ * r_, i02_ = c02_ * r_, i11_ = c11_ * r_,"
           << " i12_ = c12_ * r_, i22_ = c22_ * r_;\n";
    }
    auto inv = [&](int r, int c) { return "i" + (r <= c ? idx(r, c) : idx(c, r)) + "_"; };
    for (int i = 0; i < n; ++i) {
      out_ << "    const " << T << " v" << i << "_ = ";
      for (int j = 0; j < n; ++j) out_ << (j ? " + " : "") << inv(i, j) << " * z[" << n + j << "]";
      out_ << ";\n";
    }
    if (what == 0) {
      out_ << "    return 0.5 * (";
      for (int i = 0; i < n; ++i) out_ << (i ? " + " : "") << "z[" << n + i << "] * v" << i << "_";
      out_ << ") + V_;\n  }\n\n";
      return;
    }
    auto dM = [&](int i, int r, int c) {
      const int a = std::min(r, c), b = std::max(r, c);
      return m_.dM[i][a][b].is_zero() ? std::string() : "dM" + std::to_string(i) + "_" + idx(a, b) + "_";
    };
    // dMv_i = dM/dq_i v, over the nonzero entries only.
    auto copy = [&](int j, const std::string& what_i) {
      return (copy_sign[static_cast<std::size_t>(j)] < 0 ? "-" : "") + what_i;
    };
    for (int i = 0; i < n; ++i) {
      if (!st.dM_nonzero[i]) continue;
      if (const int o = copy_of[static_cast<std::size_t>(i)]; o >= 0) {
        for (int r = 0; r < n; ++r)
          out_ << "    const " << T << " dMv" << i << "_" << r << "_ = "
               << copy(i, "dMv" + std::to_string(o) + "_" + std::to_string(r) + "_") << ";\n";
        continue;
      }
      for (int r = 0; r < n; ++r) {
        std::vector<std::string> terms;
        for (int c = 0; c < n; ++c)
          if (!dM(i, r, c).empty()) terms.push_back(dM(i, r, c) + " * v" + std::to_string(c) + "_");
        out_ << "    const " << T << " dMv" << i << "_" << r << "_ = " << (terms.empty() ? "0.0" : join(terms, " + ")) << ";\n";
      }
    }
    for (int i = 0; i < n; ++i) {
      out_ << "    g[" << i << "] = dV" << i << "_";
      if (st.dM_nonzero[i]) {
        out_ << " - 0.5 * (";
        for (int r = 0; r < n; ++r) out_ << (r ? " + " : "") << "v" << r << "_ * dMv" << i << "_" << r << "_";
        out_ << ")";
      }
      out_ << ";\n";
    }
    for (int i = 0; i < n; ++i) out_ << "    g[" << n + i << "] = v" << i << "_;\n";
    if (what == 2) {
      for (int j = 0; j < n; ++j) {
        if (!st.dM_nonzero[j]) continue;
        if (const int o = copy_of[static_cast<std::size_t>(j)]; o >= 0) {
          for (int r = 0; r < n; ++r)
            out_ << "    const " << T << " w" << j << "_" << r << "_ = "
                 << copy(j, "w" + std::to_string(o) + "_" + std::to_string(r) + "_") << ";\n";
          continue;
        }
        for (int r = 0; r < n; ++r) {
          out_ << "    const " << T << " w" << j << "_" << r << "_ = ";
          for (int c = 0; c < n; ++c) out_ << (c ? " + " : "") << inv(r, c) << " * dMv" << j << "_" << c << "_";
          out_ << ";\n";
        }
      }
      auto d2M = [&](int i, int j, int r, int c) {
        return m_.d2M[i][j][r][c].is_zero() ? std::string() : "d2M" + idx(i, j) + "_" + idx(r, c) + "_";
      };
      // v' d2M_ij v over the symmetric d2M_ij: diagonal terms once, off-diagonal ones doubled,
      // so -1/2 v' d2M_ij v = -1/2 sum_r d2M_rr v_r^2 - sum_{r<c} d2M_rc v_r v_c, with the
      // products v_r v_c formed once for all entries.
      std::vector<std::vector<bool>> vv_used(n, std::vector<bool>(n, false));
      std::vector<std::string> hq(static_cast<std::size_t>(n * n));
      for (const auto& h : pat) {
        const int a = h.row, b = h.col;
        if (a >= n || b >= n || b < a) continue;
        std::vector<std::string> terms;  // each with its sign
        if (!m_.d2V[a][b].is_zero()) terms.push_back("d2V" + idx(a, b) + "_");
        std::vector<std::string> diag, off;
        for (int r = 0; r < n; ++r)
          for (int c = r; c < n; ++c) {
            if (d2M(a, b, r, c).empty()) continue;
            vv_used[r][c] = true;
            (r == c ? diag : off).push_back(d2M(a, b, r, c) + " * vv" + idx(r, c) + "_");
          }
        if (!diag.empty()) terms.push_back("- 0.5 * (" + join(diag, " + ") + ")");
        for (const auto& t : off) terms.push_back("- " + t);
        if (st.dM_nonzero[a] && st.dM_nonzero[b])
          for (int r = 0; r < n; ++r)
            terms.push_back("+ dMv" + std::to_string(a) + "_" + std::to_string(r) + "_ * w" + std::to_string(b) + "_" +
                            std::to_string(r) + "_");
        std::string v;
        for (const auto& t : terms) {
          if (v.empty()) v = t[0] == '+' ? t.substr(2) : t[0] == '-' ? "-" + t.substr(2) : t;
          else v += " " + t;
        }
        hq[static_cast<std::size_t>(a * n + b)] = v.empty() ? "0.0" : v;
      }
      for (int r = 0; r < n; ++r)
        for (int c = r; c < n; ++c)
          if (vv_used[r][c])
            out_ << "    const " << T << " vv" << idx(r, c) << "_ = v" << r << "_ * v" << c << "_;\n";
      // H_qq once per pair: the lower triangle is the upper one (exactly symmetric).
      for (int a = 0; a < n; ++a)
        for (int b = a; b < n; ++b)
          if (!hq[static_cast<std::size_t>(a * n + b)].empty())
            out_ << "    const " << T << " hqq" << idx(a, b) << "_ = " << hq[static_cast<std::size_t>(a * n + b)] << ";\n";
      for (std::size_t e = 0; e < pat.size(); ++e) {
        const int a = pat[e].row, b = pat[e].col;
        std::string v;
        if (a < n && b < n) {
          v = "hqq" + idx(std::min(a, b), std::max(a, b)) + "_";
        } else if (a >= n && b >= n) {
          v = inv(a - n, b - n);
        } else if (a >= n) {
          v = "-w" + std::to_string(b) + "_" + std::to_string(a - n) + "_";
        } else {
          v = "-w" + std::to_string(a) + "_" + std::to_string(b - n) + "_";
        }
        out_ << "    hs[" << e << "] = " << v << ";\n";
      }
    }
    out_ << "    return 0;\n  }\n\n";
  }

  // what: 0 hamiltonian, 1 gradient, 2 gradient_hessian
  void natural_function(const natural_structure& st, const std::vector<hessian_entry>& pat, int what) {
    const int n = n_;
    symbol_namer names(m_);
    cse_program prog(names.callback());
    std::vector<ex> exprs;
    std::vector<std::string> targets;
    auto add = [&](const ex& e, const std::string& t) { exprs.push_back(e); targets.push_back(t); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) add(m_.M[i][j], "Mq(" + std::to_string(i) + ", " + std::to_string(j) + ")");
    if (what == 0) add(m_.V, "const T V");
    if (what >= 1) {
      for (int i = 0; i < n; ++i) add(m_.dV[i], "g[" + std::to_string(i) + "]");
      for (int i = 0; i < n; ++i) {
        if (!st.dM_nonzero[i]) continue;
        for (int r = 0; r < n; ++r)
          for (int c = 0; c < n; ++c)
            add(m_.dM[i][r][c], "dM" + std::to_string(i) + "(" + std::to_string(r) + ", " + std::to_string(c) + ")");
      }
    }
    if (what == 2) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (!st.qq_nonzero[i][j]) continue;
          add(m_.d2V[i][j], "Hqq(" + std::to_string(i) + ", " + std::to_string(j) + ")");
          if (st.d2M_nonzero[i][j])
            for (int r = 0; r < n; ++r)
              for (int c = 0; c < n; ++c)
                add(m_.d2M[i][j][r][c], "d2M" + std::to_string(i) + std::to_string(j) + "(" + std::to_string(r) +
                                            ", " + std::to_string(c) + ")");
        }
    }
    std::vector<int> handles;
    for (const auto& e : exprs) handles.push_back(prog.add_output(e));
    // The momenta are read from z directly; make sure q used in M etc. are declared.
    const std::string temps = prog.temporaries("    ", "T");
    const char* sig[] = {"template <class T = double>\n  static T hamiltonian([[maybe_unused]] const parameters& P, const T* z) {",
                         "template <class T = double>\n  static int gradient([[maybe_unused]] const parameters& P, const T* z, T* g) {",
                         "template <class T = double>\n  static int gradient_hessian([[maybe_unused]] const parameters& P, const T* z, T* g, T* hs) {"};
    const char* doc[] = {"  // H = 1/2 p' M(q)^-1 p + V(q); NaN if M(q) is not positive definite. T = long double serves\n  // the round-off guards of (26) and (47).\n",
                         "  // grad H at z; returns 1 if M(q) is not positive definite.\n"
                         "  // T = long double serves the extended-precision refinement of (26) and (47) (cg_stepper).\n",
                         "  // grad H and the Hessian entries of hessian_pattern; returns 1 if M(q) is not positive definite.\n"};
    out_ << doc[what] << "  " << sig[what] << "\n";
    const std::string type = "T";
    out_ << "    using mat = Eigen::Matrix<" << type << ", ndof, ndof>;\n    using vec = Eigen::Matrix<" << type
         << ", ndof, 1>;\n";
    out_ << names.declarations("    ", "z", type);
    out_ << "    mat Mq;\n";
    if (what >= 1)
      for (int i = 0; i < n; ++i)
        if (st.dM_nonzero[i]) out_ << "    mat dM" << i << ";\n";
    if (what == 2) {
      out_ << "    mat Hqq = mat::Zero();\n";
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (st.qq_nonzero[i][j] && st.d2M_nonzero[i][j]) out_ << "    mat d2M" << i << j << ";\n";
    }
    out_ << temps;
    for (std::size_t e = 0; e < exprs.size(); ++e) out_ << "    " << targets[e] << " = " << prog.output_code(handles[e]) << ";\n";
    out_ << "    const Eigen::LLT<mat> llt(Mq);\n";
    out_ << "    const vec p = Eigen::Map<const vec>(z + ndof);\n";
    if (what == 0) {
      out_ << "    if (llt.info() != Eigen::Success) return T(NAN);\n";
      out_ << "    const vec v = llt.solve(p);\n";
      out_ << "    return 0.5 * p.dot(v) + V;\n  }\n\n";
      return;
    }
    out_ << "    if (llt.info() != Eigen::Success) return 1;\n";
    out_ << "    const vec v = llt.solve(p);\n";
    out_ << "    for (int i = 0; i < ndof; ++i) g[ndof + i] = v[i];\n";
    for (int i = 0; i < n; ++i)
      if (st.dM_nonzero[i]) {
        out_ << "    const vec dMv" << i << " = dM" << i << " * v;\n";
        out_ << "    g[" << i << "] -= 0.5 * v.dot(dMv" << i << ");\n";
      }
    if (what == 2) {
      out_ << "    const mat Minv = llt.solve(mat::Identity());\n";
      for (int j = 0; j < n; ++j)
        if (st.dM_nonzero[j]) out_ << "    const vec w" << j << " = llt.solve(dMv" << j << ");\n";
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          if (!st.qq_nonzero[i][j]) continue;
          if (st.d2M_nonzero[i][j]) out_ << "    Hqq(" << i << ", " << j << ") -= 0.5 * v.dot(d2M" << i << j << " * v);\n";
          if (st.dM_nonzero[i] && st.dM_nonzero[j])
            out_ << "    Hqq(" << i << ", " << j << ") += dMv" << i << ".dot(w" << j << ");\n";
        }
      for (std::size_t e = 0; e < pat.size(); ++e) {
        const int a = pat[e].row, b = pat[e].col;
        std::string v;
        if (a < n && b < n) v = "Hqq(" + std::to_string(a) + ", " + std::to_string(b) + ")";
        else if (a >= n && b >= n) v = "Minv(" + std::to_string(a - n) + ", " + std::to_string(b - n) + ")";
        else if (a >= n) v = st.dM_nonzero[b] ? "-w" + std::to_string(b) + "[" + std::to_string(a - n) + "]" : "0.0";
        else v = st.dM_nonzero[a] ? "-w" + std::to_string(a) + "[" + std::to_string(b - n) + "]" : "0.0";
        out_ << "    hs[" << e << "] = " << v << ";\n";
      }
    }
    out_ << "    return 0;\n  }\n\n";
  }

  // Eliminated form: the constant mass matrix and the force dV/dq with its Jacobian.
  void eliminated_functions() {
    std::vector<ex> mexprs;
    std::vector<std::string> mt;
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) {
        mexprs.push_back(m_.M[i][j]);
        mt.push_back("Mc[" + std::to_string(i) + "][" + std::to_string(j) + "]");
      }
    out_ << "  // The constant mass matrix M ([natural] mass_matrix).\n"
         << "  static void mass_matrix([[maybe_unused]] const parameters& P, double (&Mc)[ndof][ndof]) {\n"
         << simple_function(mexprs, mt) << "  }\n\n";
    std::vector<std::string> ft;
    for (int i = 0; i < n_; ++i) ft.push_back("f[" + std::to_string(i) + "]");
    out_ << "  // dV/dq at q.\n"
         << "  static void force([[maybe_unused]] const parameters& P, const double* z, double* f) {\n"
         << simple_function(m_.dV, ft) << "  }\n\n";
    std::vector<hessian_entry> pat;
    std::vector<ex> all = m_.dV;
    std::vector<std::string> targets = ft;
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        if (!m_.d2V[i][j].is_zero()) {
          targets.push_back("hv[" + std::to_string(pat.size()) + "]");
          all.push_back(m_.d2V[i][j]);
          pat.push_back({i, j});
        }
    std::vector<std::string> e;
    for (const auto& h : pat) e.push_back("{" + std::to_string(h.row) + ", " + std::to_string(h.col) + "}");
    out_ << "  // Structurally nonzero entries of d2V/dq2; only these are computed and assembled.\n"
         << "  static constexpr int n_force_jacobian = " << pat.size() << ";\n"
         << "  static constexpr std::array<std::array<int, 2>, n_force_jacobian> force_jacobian_pattern{{"
         << join(e, ", ") << "}};\n";
    out_ << "  // dV/dq and the entries of force_jacobian_pattern, sharing subexpressions.\n"
         << "  static void force_jacobian([[maybe_unused]] const parameters& P, const double* z, double* f, "
            "[[maybe_unused]] double* hv) {\n"
         << simple_function(all, targets) << "  }\n\n";
  }

  void vector_field() {
    out_ << R"(  // f = Jmat grad H = (dH/dp, -dH/dq) (3); used by the runtime's first-step predictor.
  static int vector_field(const parameters& P, const double* z, double* f) {
    double g[n_state];
    if (const int fault = gradient(P, z, g)) return fault;
    for (int i = 0; i < ndof; ++i) {
      f[i] = g[ndof + i];
      f[ndof + i] = -g[i];
    }
    return 0;
  }

)";
  }

  void unknown_mapping() {
    if (eliminated()) {
      out_ << R"(  // Nodal increments dz_J = z_J - z_1 (J = 2..k+1, layout dz[(J-2)*n_state + i]) from the
  // unknowns x = (Dq_2, ..., Dq_{k+1}): the momentum updates of Tables II-IV, (c).
  static int nodes_from_unknowns(const parameters& P, const double* z1, const double* x, double h, double* dz) {
    double Mc[ndof][ndof];
    mass_matrix(P, Mc);
    double Mx[k][ndof];
    for (int L = 0; L < k; ++L)
      for (int i = 0; i < ndof; ++i) {
        double s = 0.0;
        for (int j = 0; j < ndof; ++j) s += Mc[i][j] * x[L * ndof + j];
        Mx[L][i] = s;
      }
    for (int J = 0; J < k; ++J)
      for (int i = 0; i < ndof; ++i) {
        double s = 0.0;
        for (int L = 0; L < k; ++L) s += G[J][L] * Mx[L][i];
        dz[J * n_state + i] = x[J * ndof + i];
        dz[J * n_state + ndof + i] = s / h + g1[J] * z1[ndof + i];
      }
    return 0;
  }

  // The unknowns (the q increments) of given nodal increments, e.g. a predictor's.
  static void unknowns_from_nodes(const double* dz, double* x) {
    for (int J = 0; J < k; ++J)
      for (int i = 0; i < ndof; ++i) x[J * ndof + i] = dz[J * n_state + i];
  }
)";
      return;
    }
    if (plan_.stage_unknowns) {
      out_ << R"(  // Stage form: d_J = sum_l D_Jl Y_l.
  static int nodes_from_unknowns(const parameters&, const double*, const double* y, double, double* dz) {
    for (int J = 0; J < k; ++J)
      for (int i = 0; i < n_state; ++i) {
        double s = 0.0;
        for (int l = 0; l < n_quad; ++l) s += D[J][l] * y[l * n_state + i];
        dz[J * n_state + i] = s;
      }
    return 0;
  }
  // Y_l = sum_J N_Jl d_J, e.g. of a predictor's nodal increments.
  static void unknowns_from_nodes(const double* dz, double* y) {
    for (int l = 0; l < n_quad; ++l)
      for (int i = 0; i < n_state; ++i) {
        double s = 0.0;
        for (int J = 0; J < k; ++J) s += N[J][l] * dz[J * n_state + i];
        y[l * n_state + i] = s;
      }
  }
)";
      return;
    }
    out_ << R"(  // Full form: the unknowns are the nodal increments themselves.
  static int nodes_from_unknowns(const parameters&, const double*, const double* x, double, double* dz) {
    for (int i = 0; i < n_unknowns; ++i) dz[i] = x[i];
    return 0;
  }
  static void unknowns_from_nodes(const double* dz, double* x) {
    for (int i = 0; i < n_unknowns; ++i) x[i] = dz[i];
  }
)";
  }

  void residuals_eliminated() {
    out_ << R"(  // q(xi_l) = q_1 + sum_J N_Jl Dq_J.
  static void stage_value(int l, const double* z1, const double* x, double* ql) {
    for (int i = 0; i < ndof; ++i) {
      double s = 0.0;
      for (int J = 0; J < k; ++J) s += N[J][l] * x[J * ndof + i];
      ql[i] = z1[i] + s;
    }
  }

  // R_I = (1/h) M sum_J E_IJ Dq_J + e_I p_1: the linear part (R1 + K1 q^ of Tables II-IV).
  static void residual_start(const parameters& P, const double* z1, const double* x, double h, double* R,
                             double (&Mc)[ndof][ndof]) {
    mass_matrix(P, Mc);
    for (int I = 0; I < k; ++I)
      for (int i = 0; i < ndof; ++i) {
        double s = 0.0;
        for (int J = 0; J < k; ++J) {
          double mx = 0.0;
          for (int j = 0; j < ndof; ++j) mx += Mc[i][j] * x[J * ndof + j];
          s += E[I][J] * mx;
        }
        R[I * ndof + i] = s / h + e[I] * z1[ndof + i];
      }
  }

  // Residual of the eliminated system (Tables II-IV, (a)) in the unknowns x = (Dq_2, ..., Dq_{k+1}).
  static int residual(const parameters& P, const double* z1, const double* x, double h, double* R) {
    double Mc[ndof][ndof];
    residual_start(P, z1, x, h, R, Mc);
    for (int l = 0; l < n_quad; ++l) {
      double ql[ndof], f[ndof];
      stage_value(l, z1, x, ql);
      force(P, ql, f);
      for (int I = 0; I < k; ++I)
        for (int i = 0; i < ndof; ++i) R[I * ndof + i] += h * W[I][l] * f[i];
    }
    return 0;
  }

  // Residual and exact tangent (Tables II-IV, (b)): K = K1 + h sum_l W_Il N_Jl d2V/dq2 (column-major).
  static int residual_tangent(const parameters& P, const double* z1, const double* x, double h, double* R,
                              double* K) {
    double Mc[ndof][ndof];
    residual_start(P, z1, x, h, R, Mc);
    for (int I = 0; I < k; ++I)
      for (int J = 0; J < k; ++J)
        for (int i = 0; i < ndof; ++i)
          for (int j = 0; j < ndof; ++j) K[(J * ndof + j) * n_unknowns + I * ndof + i] = E[I][J] * Mc[i][j] / h;
    for (int l = 0; l < n_quad; ++l) {
      double ql[ndof], f[ndof], hv[n_force_jacobian > 0 ? n_force_jacobian : 1];
      stage_value(l, z1, x, ql);
      force_jacobian(P, ql, f, hv);
      for (int I = 0; I < k; ++I)
        for (int i = 0; i < ndof; ++i) R[I * ndof + i] += h * W[I][l] * f[i];
      for (int e = 0; e < n_force_jacobian; ++e) {
        const int a = force_jacobian_pattern[e][0], b = force_jacobian_pattern[e][1];
        for (int I = 0; I < k; ++I)
          for (int J = 0; J < k; ++J) K[(J * ndof + b) * n_unknowns + I * ndof + a] += h * W[I][l] * N[J][l] * hv[e];
      }
    }
    return 0;
  }

)";
  }

  void residuals_divided_difference() {
    out_ << R"(  // Exact integrals for one degree of freedom, k = 1 and a separable H = T(p) + V(q): the
  // divided differences (26), int_0^1 dH/dq = (H(q2, p) - H(q1, p)) / (q2 - q1) (any p, as H is
  // separable), and likewise in p.
  // Round-off: the quotient carries the rounding of H, eps |H| / |q2 - q1|, into the force;
  // Newton then cannot make the residual smaller than that noise, and the energy error of the
  // run grows like a random walk of it (measured: 3e-13 after 1e5 steps of the pendulum). The
  // same integral int_0^1 dH/dz_c taken with 8-point Gauss (exact to degree 15) has only the
  // rounding of grad H, and its truncation error is far below round-off on short intervals. So
  // the Gauss value is used for steps up to guard_fraction of the coordinate's scale
  // (1 + |z_c|), the quotient (in long double) beyond. The switch depends on the step only, not
  // on rounded values of H, so Newton sees one smooth function on each side of it.
  // `slope` is the derivative of the value with respect to the end point (the exact tangent).
  // T = long double: the runtime's refinement of the converged step (cg_stepper); T = double
  // is the Newton iteration, operation for operation.
  template <class T = double>
  static void divided_difference(const parameters& P, const T* za, int c, T delta, T& value, T& slope) {
    const int cc = hessian_index(c, c);
    T g[n_state], hs[n_hessian > 0 ? n_hessian : 1];
    value = 0.0;
    slope = 0.0;
    for (int l = 0; l < 8; ++l) {
      T z[n_state] = {za[0], za[1]};
      z[c] += guard_nodes[l] * delta;
      gradient_hessian(P, z, g, hs);
      value += guard_weights[l] * g[c];
      if (cc >= 0) slope += guard_weights[l] * guard_nodes[l] * hs[cc];
    }
    if (std::fabs(delta) <= guard_fraction * (1.0 + std::fabs(za[c]))) return;
    // Longer steps: the quotient itself, with H in long double so that its rounding
    // (eps_ld |H| / |delta|, eps_ld = 5.4e-20) stays far below one ulp of the force.
    long double la[n_state] = {za[0], za[1]}, lb[n_state] = {za[0], za[1]};
    lb[c] += delta;
    T zb[n_state] = {za[0], za[1]};
    zb[c] += delta;
    value = static_cast<T>((hamiltonian(P, lb) - hamiltonian(P, la)) / delta);
    gradient(P, zb, g);
    slope = (g[c] - value) / delta;
  }

  // Residual (25)/(28): R = d - h Jmat (DD_q, DD_p). T = long double for the refinement.
  template <class T = double>
  static int residual(const parameters& P, const T* z1, const T* d, T h, T* R) {
    T ddq, ddp, sq, sp;
    divided_difference(P, z1, 0, d[0], ddq, sq);
    divided_difference(P, z1, 1, d[1], ddp, sp);
    R[0] = d[0] - h * ddp;
    R[1] = d[1] + h * ddq;
    return 0;
  }

  // Residual and its exact tangent (column-major).
  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h, double* R,
                              double* K) {
    double ddq, ddp, sq, sp;
    divided_difference(P, z1, 0, d[0], ddq, sq);
    divided_difference(P, z1, 1, d[1], ddp, sp);
    R[0] = d[0] - h * ddp;
    R[1] = d[1] + h * ddq;
    K[0] = 1.0;
    K[1] = h * sq;
    K[2] = -h * sp;
    K[3] = 1.0;
    return 0;
  }

)";
  }

  void residuals_discrete_gradient() {
    out_ << R"(  // The nonstandard rule (47) (Gonzalez's discrete gradient), k = 1:
  //   gbar = grad H(z_m) + c d,  c = (H(z_2) - H(z_1) - grad H(z_m) . d) / |d|^2,  z_m = z_1 + d/2,
  // so that gbar . d = H(z_2) - H(z_1) (46).
  // Round-off: the numerator cancels as d -> 0 and carries the rounding of H, eps |H|, so c d
  // has noise eps |H| / |d|; Newton cannot push the residual below it and the energy error
  // then grows like a random walk of it (measured: 5e-12 after 1e5 steps of the double
  // pendulum). The numerator equals d . int_0^1 (grad H(z(alpha)) - grad H(z_m)) d alpha, which
  // 8-point Gauss evaluates with the rounding of grad H only and, on short intervals, with a
  // truncation error far below round-off. It is used for steps up to guard_fraction of the
  // state's scale (1 + |z_1|_inf), the literal quotient with H in long double beyond; the switch
  // depends on d only, so Newton sees one smooth function on each side.
  // At d = 0, gbar = grad H(z_m).
  // Kg (optional, column-major) is the exact derivative d gbar / d d of the rule as evaluated.
  // T = long double: the runtime's refinement of the converged step (cg_stepper) evaluates the
  // rule with a 64-bit mantissa; T = double is the Newton iteration, operation for operation.
  template <class T = double>
  static int discrete_gradient(const parameters& P, const T* z1, const T* d, T* gbar, T* Kg) {
    T zm[n_state], z2[n_state], g[n_state], hm[n_state][n_state] = {}, hs[n_hessian > 0 ? n_hessian : 1];
    T dd = 0.0, gd = 0.0;
    for (int i = 0; i < n_state; ++i) {
      zm[i] = z1[i] + 0.5 * d[i];
      z2[i] = z1[i] + d[i];
      dd += d[i] * d[i];
    }
    const int fault = Kg ? gradient_hessian(P, zm, g, hs) : gradient(P, zm, g);
    if (fault) return fault;
    if (Kg)
      for (int e = 0; e < n_hessian; ++e) hm[hessian_pattern[e][0]][hessian_pattern[e][1]] = hs[e];
    T hmd[n_state];  // Hess H(z_m) d
    for (int j = 0; j < n_state; ++j) {
      gd += g[j] * d[j];
      T s = 0.0;
      for (int i = 0; i < n_state; ++i) s += hm[j][i] * d[i];
      hmd[j] = s;
    }
    T num = 0.0, dnum[n_state] = {}, dmax = 0.0, zmax = 0.0;
    for (int i = 0; i < n_state; ++i) {
      dmax = std::fmax(dmax, std::fabs(d[i]));
      zmax = std::fmax(zmax, std::fabs(z1[i]));
    }
    const bool small_step = dmax <= guard_fraction * (1.0 + zmax);
    if (dd > 0.0 && small_step) {
      for (int l = 0; l < 8; ++l) {
        T zl[n_state], gl[n_state], hl[n_hessian > 0 ? n_hessian : 1] = {};
        for (int i = 0; i < n_state; ++i) zl[i] = z1[i] + guard_nodes[l] * d[i];
        const int fl = Kg ? gradient_hessian(P, zl, gl, hl) : gradient(P, zl, gl);
        if (fl) return fl;
        const T w = guard_weights[l];
        for (int i = 0; i < n_state; ++i) num += w * (gl[i] - g[i]) * d[i];
        if (Kg) {
          for (int j = 0; j < n_state; ++j) dnum[j] += w * (gl[j] - g[j]);
          for (int e = 0; e < n_hessian; ++e)
            dnum[hessian_pattern[e][0]] += w * guard_nodes[l] * hl[e] * d[hessian_pattern[e][1]];
        }
      }
      for (int j = 0; j < n_state; ++j) dnum[j] -= 0.5 * hmd[j];
    }
    if (!small_step) {
      // H in long double: its rounding eps_ld |H| / |d| in c d stays far below eps |grad H|
      // (for T = long double, gbar . d = H(z_2) - H(z_1) holds to the rounding of H itself).
      long double l1[n_state], l2[n_state];
      for (int i = 0; i < n_state; ++i) {
        l1[i] = z1[i];
        l2[i] = static_cast<long double>(z1[i]) + d[i];
      }
      num = static_cast<T>(hamiltonian(P, l2) - hamiltonian(P, l1) - static_cast<long double>(gd));
      if (Kg) {
        T g2[n_state];
        if (const int f2 = gradient(P, z2, g2)) return f2;
        for (int j = 0; j < n_state; ++j) dnum[j] = g2[j] - g[j] - 0.5 * hmd[j];
      }
    }
    const T c = dd > 0.0 ? num / dd : T(0.0);
    for (int i = 0; i < n_state; ++i) gbar[i] = g[i] + c * d[i];
    if (Kg) {
      // d gbar_i / d d_j = 1/2 Hess_ij(z_m) + d_i (dnum_j / |d|^2 - 2 c d_j / |d|^2) + c delta_ij
      for (int j = 0; j < n_state; ++j) {
        const T dc = dd > 0.0 ? (dnum[j] - 2.0 * c * d[j]) / dd : 0.0;
        for (int i = 0; i < n_state; ++i) Kg[j * n_state + i] = 0.5 * hm[i][j] + d[i] * dc + (i == j ? c : 0.0);
      }
    }
    return 0;
  }

  // Residual of Table V with (47): R = d - h Jmat gbar. T = long double for the refinement.
  template <class T = double>
  static int residual(const parameters& P, const T* z1, const T* d, T h, T* R) {
    T gbar[n_state];
    if (const int fault = discrete_gradient<T>(P, z1, d, gbar, nullptr)) return fault;
    for (int i = 0; i < ndof; ++i) {
      R[i] = d[i] - h * gbar[ndof + i];
      R[ndof + i] = d[ndof + i] + h * gbar[i];
    }
    return 0;
  }

  // Residual and its exact tangent K = Id - h Jmat d gbar / d d (column-major).
  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h, double* R,
                              double* K) {
    double gbar[n_state], Kg[n_state * n_state];
    if (const int fault = discrete_gradient(P, z1, d, gbar, Kg)) return fault;
    for (int i = 0; i < ndof; ++i) {
      R[i] = d[i] - h * gbar[ndof + i];
      R[ndof + i] = d[ndof + i] + h * gbar[i];
    }
    for (int j = 0; j < n_state; ++j)
      for (int i = 0; i < ndof; ++i) {
        K[j * n_state + i] = (i == j ? 1.0 : 0.0) - h * Kg[j * n_state + ndof + i];
        K[j * n_state + ndof + i] = (ndof + i == j ? 1.0 : 0.0) + h * Kg[j * n_state + i];
      }
    return 0;
  }

)";
  }

  void shape() {
    const int k = s_.k;
    out_ << "  // Monomial coefficients of the trial functions M_1..M_{k+1} (11), ascending powers.\n";
    out_ << "  static constexpr double shape_coefficients[k + 1][k + 1] = {";
    for (int J = 0; J <= k; ++J) {
      std::vector<std::string> row;
      const ex p = s_.element.M[J].expand();
      for (int i = 0; i <= k; ++i) row.push_back(entry_literal(p.coeff(s_.element.alpha, i)));
      out_ << (J ? ", " : "") << "{" << join(row, ", ") << "}";
    }
    out_ << "};\n";
    out_ << "  // M_1..M_{k+1} at any alpha (also outside [0, 1]: the Newton predictor extrapolates).\n"
         << "  static void shape(double alpha, double* M) {\n"
         << "    for (int J = 0; J <= k; ++J) {\n"
         << "      double v = shape_coefficients[J][k];\n"
         << "      for (int i = k - 1; i >= 0; --i) v = v * alpha + shape_coefficients[J][i];\n"
         << "      M[J] = v;\n    }\n  }\n\n";
  }

  void residuals_stage() {
    out_ << R"(  // R_l = Y_l - h sum_m a_lm Jmat grad H(z_1 + Y_m), l = 1..k: (41) times N^T A^-1.
  // G[m] = grad H at stage m; dq/dt = dH/dp, dp/dt = -dH/dq (3).
  static void stage_residual(const double* y, double h, const double (*G)[n_state], double* R) {
    for (int l = 0; l < n_quad; ++l)
      for (int i = 0; i < ndof; ++i) {
        double sq = 0.0, sp = 0.0;
        for (int m = 0; m < n_quad; ++m) {
          sq += a[l][m] * G[m][ndof + i];
          sp += a[l][m] * G[m][i];
        }
        R[l * n_state + i] = y[l * n_state + i] - h * sq;
        R[l * n_state + ndof + i] = y[l * n_state + ndof + i] + h * sp;
      }
  }

  // Residual in the stage increments y (docs/generated-interface.md).
  static int residual(const parameters& P, const double* z1, const double* y, double h, double* R) {
    double G[n_quad][n_state];
    for (int m = 0; m < n_quad; ++m) {
      double zm[n_state];
      for (int i = 0; i < n_state; ++i) zm[i] = z1[i] + y[m * n_state + i];
      if (const int fault = gradient(P, zm, G[m])) return fault;
    }
    stage_residual(y, h, G, R);
    return 0;
  }

  // Residual and its exact tangent (column-major): blocks delta_lm Id - h a_lm Jmat Hess H(z_1 + Y_m),
  // one assignment per entry with the structurally zero Hessian entries left out (no
  // zeroing pass, no scatter: see tfem bench --only handwritten).
  static int residual_tangent(const parameters& P, const double* z1, const double* y, double h, double* R,
                              double* K) {
    double G[n_quad][n_state], hs[n_quad][n_hessian > 0 ? n_hessian : 1], ha[n_quad][n_quad];
    for (int m = 0; m < n_quad; ++m) {
      double zm[n_state];
      for (int i = 0; i < n_state; ++i) zm[i] = z1[i] + y[m * n_state + i];
      if (const int fault = gradient_hessian(P, zm, G[m], hs[m])) return fault;
    }
    stage_residual(y, h, G, R);
    for (int l = 0; l < n_quad; ++l)
      for (int m = 0; m < n_quad; ++m) ha[l][m] = h * a[l][m];
)";
    const auto entry = hessian_positions();
    const int ns = 2 * n_, nq = static_cast<int>(s_.rule.nodes.size()), nu = nq * ns;
    const rk_tableau t = tableau(s_);
    for (int m = 0; m < nq; ++m)
      for (int b = 0; b < ns; ++b)
        for (int l = 0; l < nq; ++l)
          for (int row = 0; row < ns; ++row) {
            // Row `row` of block l differentiates R_q (row < n: -h a g_p, Hessian row a = row + n)
            // or R_p (row >= n: +h a g_q, Hessian row a = row - n).
            const int idx = (m * ns + b) * nu + l * ns + row;
            const int hrow = row >= n_ ? row - n_ : row + n_;
            std::string rhs = (l == m && row == b) ? "1.0" : "";
            // Hess H is symmetric: reading entry (b, hrow) instead of (hrow, b) makes the reads
            // for consecutive rows of a column contiguous (the pattern is row-major), which
            // lets the compiler pair them into vector loads.
            auto it = entry.find({b, hrow});
            if (it == entry.end()) it = entry.find({hrow, b});
            if (it != entry.end() && !t.a[l][m].is_zero()) {
              const bool minus = row < n_;
              const std::string term = "ha[" + std::to_string(l) + "][" + std::to_string(m) + "] * hs[" +
                                       std::to_string(m) + "][" + std::to_string(it->second) + "]";
              if (rhs.empty()) rhs = (minus ? "-" : "") + term;
              else rhs += (minus ? " - " : " + ") + term;
            }
            out_ << "    K[" << idx << "] = " << (rhs.empty() ? std::string("0.0") : rhs) << ";\n";
          }
    out_ << "    return 0;\n  }\n\n";
  }

  void residuals() {
    out_ << R"(  // z(xi_l) = z_1 + sum_J N_Jl d_J.
  static void stage_value(int l, const double* z1, const double* d, double* zl) {
    for (int i = 0; i < n_state; ++i) {
      double s = 0.0;
      for (int J = 0; J < k; ++J) s += N[J][l] * d[J * n_state + i];
      zl[i] = z1[i] + s;
    }
  }

  // R_I = sum_J A_IJ d_J, the derivative term of (41).
  static void residual_start(const double* d, double* R) {
    for (int I = 0; I < k; ++I)
      for (int i = 0; i < n_state; ++i) {
        double s = 0.0;
        for (int J = 0; J < k; ++J) s += A[I][J] * d[J * n_state + i];
        R[I * n_state + i] = s;
      }
  }

  // R_I -= h W_Il Jmat grad H: dq/dt = dH/dp, dp/dt = -dH/dq (3).
  static void residual_add_force(int l, double h, const double* g, double* R) {
    for (int I = 0; I < k; ++I) {
      const double c = h * W[I][l];
      for (int i = 0; i < ndof; ++i) {
        R[I * n_state + i] -= c * g[ndof + i];
        R[I * n_state + ndof + i] += c * g[i];
      }
    }
  }

  // Residual of (41) in the increments d (docs/generated-interface.md).
  static int residual(const parameters& P, const double* z1, const double* d, double h, double* R) {
    residual_start(d, R);
    for (int l = 0; l < n_quad; ++l) {
      double zl[n_state], g[n_state];
      stage_value(l, z1, d, zl);
      if (const int fault = gradient(P, zl, g)) return fault;
      residual_add_force(l, h, g, R);
    }
    return 0;
  }

  // Residual and its exact tangent dR/dd (column-major): A (x) Id - h sum_l W_Il N_Jl Jmat Hess H.
  // The generator writes one assignment per entry of K, with the structurally zero
  // Hessian entries left out and W_Il N_Jl folded into the literals: no zeroing pass, no
  // scatter, no read-modify-write of K (measured against a hand-written Gauss2: the loop
  // version of this assembly cost 1.4-1.5x per step, tfem bench --only handwritten).
  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h, double* R,
                              double* K) {
    residual_start(d, R);
    double zl[n_state], g[n_state], v[n_quad][n_hessian > 0 ? n_hessian : 1];
    for (int l = 0; l < n_quad; ++l) {
      stage_value(l, z1, d, zl);
      if (const int fault = gradient_hessian(P, zl, g, v[l])) return fault;
      residual_add_force(l, h, g, R);
      for (int e = 0; e < n_hessian; ++e) v[l][e] *= h;  // v = h Hess H(z(xi_l)), pattern entries
    }
)";
    // Row a of Hess H lands in row a + n (a < n, sign -h) or a - n (a >= n, sign +h) of K:
    // R_q = ... - h W g_p, R_p = ... + h W g_q.
    const auto entry = hessian_positions();
    const int ns = 2 * n_, nu = s_.k * ns;
    for (int J = 0; J < s_.k; ++J)
      for (int b = 0; b < ns; ++b)
        for (int I = 0; I < s_.k; ++I)
          for (int row = 0; row < ns; ++row) {
            const int idx = (J * ns + b) * nu + I * ns + row;
            const int a = row >= n_ ? row - n_ : row + n_;
            std::vector<std::string> terms;
            if (row == b && !s_.A(I, J).is_zero()) terms.push_back(entry_literal(s_.A(I, J)));
            const auto it = entry.find({a, b});
            if (it != entry.end())
              for (std::size_t l = 0; l < s_.rule.nodes.size(); ++l) {
                ex c = (s_.W[I][l] * s_.N[J][l]).expand();
                if (a >= n_) c = -c;
                if (c.is_zero()) continue;
                const double cv = to_double(c);
                const std::string vl = "v[" + std::to_string(l) + "][" + std::to_string(it->second) + "]";
                if (terms.empty()) terms.push_back(cv == 1.0 ? vl : cv == -1.0 ? "-" + vl : cxx_literal(GiNaC::numeric(cv)) + " * " + vl);
                else if (cv == 1.0) terms.push_back("+ " + vl);
                else if (cv == -1.0) terms.push_back("- " + vl);
                else if (cv < 0) terms.push_back("- " + cxx_literal(GiNaC::numeric(-cv)) + " * " + vl);
                else terms.push_back("+ " + cxx_literal(GiNaC::numeric(cv)) + " * " + vl);
              }
            out_ << "    K[" << idx << "] = " << (terms.empty() ? std::string("0.0") : join(terms, " ")) << ";\n";
          }
    out_ << "    return 0;\n  }\n\n";
  }

  // (row, column) of each structurally nonzero Hessian entry -> its position in hs[], the
  // order of hessian_pattern; the unrolled tangents index hs[] through it.
  std::map<std::pair<int, int>, int> hessian_positions() const {
    const auto pat = m_.natural() ? natural_pattern(m_, structure_of(m_)) : pattern_of(m_.hess);
    std::map<std::pair<int, int>, int> entry;
    for (std::size_t e = 0; e < pat.size(); ++e) entry[{pat[e].row, pat[e].col}] = static_cast<int>(e);
    return entry;
  }

  const derived_model& m_;
  const scheme_tables& s_;
  const scheme_plan& plan_;
  const emit_options& o_;
  int n_;
  std::ostringstream out_;
};

}  // namespace

std::string scheme_namespace(const derived_model& m, const scheme_tables& s) {
  return "tfem_generated::" + m.source.name + "_k" + std::to_string(s.k) + "_" + s.rule.spec.identifier();
}

std::string scheme_namespace(const derived_model& m, const scheme_plan& p) {
  return "tfem_generated::" + m.source.name + "_k" + std::to_string(p.k) + "_" + p.requested.identifier() +
         (p.form_forced ? "_" + form_name(p.form) : "");
}

std::string emit_header(const derived_model& m, const scheme_tables& s, const scheme_plan& plan,
                        const emit_options& opt) {
  return header_writer(m, s, plan, opt).write();
}

}  // namespace tfem
