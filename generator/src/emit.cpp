#include "emit_writer.hpp"

#include <tfem/gen/cxx_names.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <stdexcept>

#include <tfem/stage_eigenstructure.hpp>

namespace tfem::gen {

namespace emit_detail {

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string table_literal(const ex& e) { return cxx_literal(GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e))); }

std::vector<std::vector<ex>> rows_of(const GiNaC::matrix& m) {
  std::vector<std::vector<ex>> rows(m.rows());
  for (unsigned r = 0; r < m.rows(); ++r)
    for (unsigned c = 0; c < m.cols(); ++c) rows[r].push_back(m(r, c));
  return rows;
}

// Value of an exact table entry as a literal; exact rationals stay readable.
std::string entry_literal(const ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return cxx_literal(GiNaC::ex_to<GiNaC::numeric>(e));
  return cxx_literal(GiNaC::numeric(to_double(e)));
}

symbol_namer::symbol_namer(const derived_model& m, bool natural_kernel) : natural_kernel_(natural_kernel) {
  for (std::size_t i = 0; i < m.n; ++i) {
    index_[m.q[i].get_name()] = static_cast<int>(i);
    index_[m.p[i].get_name()] = static_cast<int>(m.n + i);
  }
  for (const auto& s : m.params) params_.insert(s.get_name());
  for (std::size_t i = 0; i < m.dz.size(); ++i) increment_index_[m.dz[i].get_name()] = static_cast<int>(i);
}

std::function<std::string(const GiNaC::symbol&)> symbol_namer::callback() {
  return [this](const GiNaC::symbol& s) {
    const std::string name = s.get_name();
    if (params_.count(name)) return "P." + cxx_member(name);
    used_.insert(name);
    return cxx_local(name, natural_kernel_);
  };
}

std::string symbol_namer::declarations(const std::string& indent, const std::string& array,
                                       const std::string& type) const {
  std::vector<std::pair<int, std::string>> v;
  for (const auto& name : used_)
    if (!increment_index_.count(name)) v.push_back({index_.at(name), name});
  std::sort(v.begin(), v.end());
  std::string out;
  for (const auto& [i, name] : v)
    out += indent + "const " + type + " " + cxx_local(name, natural_kernel_) + " = " + array + "[" + std::to_string(i) + "];\n";
  return out;
}

std::string symbol_namer::increment_declarations(const std::string& indent, const std::string& array,
                                                 const std::string& type) const {
  std::vector<std::pair<int, std::string>> v;
  for (const auto& name : used_)
    if (const auto it = increment_index_.find(name); it != increment_index_.end()) v.push_back({it->second, name});
  std::sort(v.begin(), v.end());
  std::string out;
  for (const auto& [i, name] : v)
    out += indent + "const " + type + " " + cxx_local(name, natural_kernel_) + " = " + array + "[" + std::to_string(i) + "];\n";
  return out;
}

// Structurally nonzero Hessian entries of the Hamiltonian form.
std::vector<hessian_entry> pattern_of(const ex_matrix& hess) {
  std::vector<hessian_entry> out;
  for (std::size_t a = 0; a < hess.size(); ++a)
    for (std::size_t b = 0; b < hess.size(); ++b)
      if (!hess[a][b].is_zero()) out.push_back({static_cast<int>(a), static_cast<int>(b)});
  return out;
}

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

std::string header_writer::write() {
  banner();
  includes();
  out_ << "\nnamespace " << ns() << " {\n\n";
  out_ << "struct scheme {\n";
  sizes();
  parameters();
  tables();
  initial_state();
  if (m_.natural()) natural_functions(!eliminated() && with_hessian());
  else hamiltonian_functions();
  if (emits_difference()) hamiltonian_difference();
  if (eliminated()) eliminated_functions();
  invariants();
  if (!m_.events.empty()) events();
  if (m_.has_time_scale()) time_scale();
  shape();
  vector_field();
  form_members();
  out_ << "};\n\n}  // namespace " << ns() << "\n";
  return out_.str();
}

int header_writer::n_unknowns() const {
  return stage_count() * (eliminated() ? n_ : 2 * n_);
}

bool header_writer::split_gradient() const {
  if (!plan_.stage_unknowns || eliminated()) return false;
  // A natural system with a constant diagonal M (the N-body problem) is separable too:
  // dH/dq = dV/dq, dH/dp = M^-1 p. With a q-dependent M it is not.
  if (m_.natural()) return !structure_.any_dM && structure_.diagonal_M && !plan_.energy_correction;
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      if (!m_.hess[i][n_ + j].is_zero()) return false;
  return true;
}

// The energy-corrected map has its own Gauss-Seidel order in the runtime
// (forms::corrected_stage_gauss_seidel_map, chosen by tfem::has_split_gradient).
bool header_writer::gauss_seidel() const { return split_gradient() && !plan_.energy_correction; }

// dH/dp = M(q)^-1 p is linear in p: one evaluation at the current stages gives dH/dq and
// M(q)^-1 from shared subexpressions (the trigonometry of a linkage), and M^-1 then maps the
// new p stages. Closed-form inverse only (n <= 3); not for the energy-corrected map (its own
// sweep) nor with lane kernels: tfem::batch_stepper sweeps Jacobi style, and with the stages in
// SIMD lanes the extra outputs and products cost more than the sweeps saved (double pendulum
// cG(5), h = 1.5/48: 6.06 against 7.54 sweeps per step, but 26.2 against 21.9 us per run).
// Not for k = 1 either: with one stage the sweep is a chain of dependent kernels, and the
// double pendulum's midpoint step took 1.13-1.22x the Jacobi sweep's time (bench_step
// 476 -> 566 ns) for 9% fewer instructions; k = 2, 3 measured 0.93-1.0x.
bool header_writer::mass_gauss_seidel() const {
  return plan_.k >= 2 && plan_.stage_unknowns && !eliminated() && m_.natural() && n_ <= 3 && !split_gradient() &&
         !plan_.energy_correction && !lane_kernels() && o_.iteration != emitted_iteration::newton;
}

// Unknowns per state component: k nodal increments, or one stage increment per node of the
// rule in the stage form (more than k only for discrete-gradient:N with N > k).
int header_writer::stage_count() const {
  return plan_.stage_unknowns && !eliminated() ? static_cast<int>(s_.rule.nodes.size()) : s_.k;
}

// The runtime's form templates this header delegates to, and the standard headers.
void header_writer::includes() {
  out_ << "#pragma once\n#include <array>\n#include <cmath>\n";
  if (m_.natural() && (n_ > 3 || emits_difference())) out_ << "\n#include <Eigen/Dense>\n";
  out_ << "\n#include <tfem/forms/shape.hpp>\n#include <tfem/forms/vector_field.hpp>\n";
  if (eliminated()) out_ << "#include <tfem/forms/eliminated_form.hpp>\n";
  else if (plan_.integrals == integral_kind::divided_difference)
    out_ << "#include <tfem/forms/divided_difference.hpp>\n#include <tfem/forms/nodal_form.hpp>\n";
  else if (plan_.integrals == integral_kind::discrete_gradient)
    out_ << "#include <tfem/forms/discrete_gradient.hpp>\n#include <tfem/forms/nodal_form.hpp>\n";
  else if (plan_.stage_unknowns) out_ << "#include <tfem/forms/stage_form.hpp>\n";
  else out_ << "#include <tfem/forms/nodal_form.hpp>\n";
  if (o_.simd_stages) out_ << "#include <tfem/forms/stage_lanes.hpp>\n";
  if (lane_kernels()) out_ << "#include <tfem/lanes.hpp>\n";
}

void header_writer::banner() {
  const std::string form = m_.natural() ? "natural (M(q), V(q))" : "Hamiltonian";
  out_ << "// DO NOT EDIT: generated by `tfem gen` (tfem " << generator_version << ") from " << o_.source_label << "\n"
       << "// Model: " << m_.source.name << (m_.source.title.empty() ? "" : " (" + m_.source.title + ")") << ", "
       << form << " form, " << n_ << " degree(s) of freedom.\n"
       << "// Scheme: cG(" << plan_.k << ") time finite element (Betsch & Steinmann 2000), quadrature "
       << plan_.explanation << ".\n";
  if (eliminated())
    out_ << "// Eliminated form (Tables II-IV generalised to any k and n): Newton on the nodal\n"
         << "// increments of q only; the momenta follow from the update formulas.\n";
  else if (plan_.stage_unknowns && stage_count() != plan_.k)
    out_ << "// Full z = (q, p) system of Table V generalised to any k: residual (41) in the " << stage_count()
         << " stage\n"
         << "// increments Y_l = z(xi_l) - z_1 of a rule with more nodes than k: the Runge-Kutta form of\n"
         << "// (41) with a = N^T A^-1 W of rank k (a Hamiltonian boundary value method, HBVM(k, "
         << stage_count() << ")).\n";
  else if (plan_.stage_unknowns)
    out_ << "// Full z = (q, p) system of Table V generalised to any k: residual (41) in the stage\n"
         << "// increments Y_l = z(xi_l) - z_1 (a rule with k nodes: the Runge-Kutta form (A.1)-(A.3))\n"
         << "// and its exact tangent.\n";
  else
    out_ << "// Full z = (q, p) system of Table V generalised to any k: residual (41) in the\n"
         << "// increments d_J = z_J - z_1 and its exact tangent.\n";
  if (o_.iteration == emitted_iteration::fixed_point)
    out_ << "// Iteration: fixed point on fixed_point_map; no Hessian, no tangent.\n";
  else if (o_.iteration == emitted_iteration::simplified_newton)
    out_ << (with_tangent() ? "// Iteration: simplified Newton (a tangent frozen per step).\n"
                            : "// Iteration: simplified Newton; no residual_tangent (the runtime builds\n"
                              "// Id - h a (x) Jmat Hess H(z_1) from gradient_hessian and the table a).\n");
  if (with_tangent() && loop_tangent() && rule_based() && !eliminated())
    out_ << "// Tangent: " << n_unknowns() << " unknowns (more than " << o_.max_unrolled_unknowns
         << "), so assembled by the loops of runtime/tfem/forms\n"
         << "// instead of one assignment per entry (compile time).\n";
  out_ << "// Interface: docs/generated-interface.md.\n"
       << "// Regenerate: tfem gen " << o_.source_label << " --k " << plan_.k << " --quadrature "
       << plan_.requested.name()
       << (o_.iteration == emitted_iteration::automatic ? "" : " --iteration " + iteration_name(o_.iteration))
       << (o_.batch > 0 ? " --batch " + std::to_string(o_.batch) : std::string())
       << (o_.simd_stages ? " --simd-stages" : "") << " -o <file>\n";
  if (lane_kernels())
    out_ << "// Lanes: gradient, gradient_q and gradient_p are templates on the lane type T (double, long\n"
         << "// double, a SIMD batch): unqualified math calls found by argument-dependent lookup, and\n"
         << "// faults returned as a mask of lanes (tfem/lanes.hpp); for "
         << (o_.batch > 0 ? "tfem::batch_stepper (docs/batch.md)" : "")
         << (o_.batch > 0 && o_.simd_stages ? " and " : "")
         << (o_.simd_stages ? "the stage gradients of a sweep side by side\n// (tfem/forms/stage_lanes.hpp)" : "")
         << ".\n";
}

void header_writer::sizes() {
  const auto& src = m_.source;
  std::vector<std::string> names;
  for (const auto& q : src.q_names) names.push_back(quoted(q));
  for (const auto& p : src.p_names) names.push_back(quoted(p));
  std::vector<std::string> inv;
  for (const auto& i : src.invariants) inv.push_back(quoted(i.name));
  out_ << "  static constexpr int ndof = " << n_ << ";\n"
       << "  static constexpr int n_state = " << 2 * n_ << ";\n"
       << "  static constexpr int k = " << s_.k << ";\n"
       << "  static constexpr int n_unknowns = " << (stage_count() == s_.k ? "k" : std::to_string(stage_count()))
       << " * " << (eliminated() ? "ndof" : "n_state") << ";\n";
  if (!rule_based() && !eliminated())
    out_ << "  // residual<long double> exists: the runtime refines the converged step with it (cg_stepper).\n"
         << "  static constexpr bool extended_refinement = true;\n";
  else if (plan_.energy_correction && emits_difference())
    out_ << "  // hamiltonian_difference exists: the runtime moves the end value onto the tracked energy\n"
         << "  // in long double (cg_stepper::refine).\n"
         << "  static constexpr bool extended_refinement = true;\n";
  if (rule_based()) out_ << "  static constexpr int n_quad = " << s_.rule.nodes.size() << ";\n";
  if (o_.batch > 0)
    out_ << "  // Lanes of tfem::batch_stepper<scheme> by default (tfem gen --batch).\n"
         << "  static constexpr int batch_width = " << o_.batch << ";\n";
  if (plan_.equip)
    out_ << "  // equip: the runtime perturbs the Gauss tableau to a + alpha equip_delta, one alpha per\n"
         << "  // element so that H(z_end) = H(z_1); the end value is z_1 + h sum_m b_m Jmat grad H_m\n"
         << "  // (tfem/forms/equip.hpp). Solved in the fixed-point sweeps only, as energy_correction.\n"
         << "  static constexpr bool energy_correction = true;\n"
         << "  static constexpr bool equip = true;\n";
  else if (plan_.energy_correction)
    out_ << "  // discrete-gradient for k > 1: the runtime corrects the stage gradients by one scalar per\n"
         << "  // element so that H(z_end) = H(z_1) (tfem/forms/energy_correction.hpp).\n"
         << "  static constexpr bool energy_correction = true;\n";
  out_
       << "  static constexpr int n_invariants = " << src.invariants.size() << ";\n"
       << "  static constexpr const char* model_name = " << quoted(src.name) << ";\n"
       << "  static constexpr const char* quadrature_name = " << quoted(plan_.requested.name()) << ";\n"
       << "  static constexpr const char* form = " << quoted(form_name(plan_.form)) << ";\n"
       << "  // What the header was generated for: automatic and newton have every member.\n"
       << "  static constexpr const char* iteration = " << quoted(iteration_name(o_.iteration)) << ";\n"
       << "  // What Newton solves for (docs/generated-interface.md).\n"
       << "  static constexpr const char* unknowns = "
       << quoted(eliminated() ? "q increments" : plan_.stage_unknowns ? "stage increments" : "nodal increments")
       << ";\n"
       << "  static constexpr std::array<const char*, n_state> state_names{" << join(names, ", ") << "};\n"
       << "  static constexpr std::array<const char*, n_invariants> invariant_names{" << join(inv, ", ") << "};\n";
  if (!src.events.empty()) {
    std::vector<std::string> names, directions, terminal;
    for (const auto& e : src.events) {
      names.push_back(quoted(e.name));
      directions.push_back(e.direction == event_direction::rising    ? "+1"
                           : e.direction == event_direction::falling ? "-1"
                                                                          : "0");
      terminal.push_back(e.terminal ? "true" : "false");
    }
    out_ << "  // [events] of the model file: g in events(P, z, out); direction +1 counts g rising\n"
         << "  // through 0 (g < 0, then g >= 0), -1 falling, 0 both; a terminal event ends the run.\n"
         << "  static constexpr int n_events = " << src.events.size() << ";\n"
         << "  static constexpr std::array<const char*, n_events> event_names{" << join(names, ", ") << "};\n"
         << "  static constexpr std::array<int, n_events> event_directions{" << join(directions, ", ") << "};\n"
         << "  static constexpr std::array<bool, n_events> event_terminal{" << join(terminal, ", ") << "};\n";
  }
  std::vector<std::string> nodes;
  for (const auto& a : s_.element.trial_nodes) nodes.push_back(entry_literal(a));
  out_ << "  static constexpr std::array<double, k + 1> nodes{" << join(nodes, ", ") << "};\n\n";
}

void header_writer::parameters() {
  out_ << "  // Model parameters, defaults from the model file.\n  struct parameters {\n";
  for (const auto& p : m_.source.parameters)
    out_ << "    double " << cxx_member(p.name) << " = " << cxx_literal(GiNaC::numeric(p.value)) << ";\n";
  out_ << "  };\n";
  // Names and members, so that a runner sets parameters by name (tfem run --set).
  std::vector<std::string> names, members;
  for (const auto& p : m_.source.parameters) {
    names.push_back("\"" + p.name + "\"");
    members.push_back("&parameters::" + cxx_member(p.name));
  }
  out_ << "  static constexpr int n_parameters = " << names.size() << ";\n"
       << "  static constexpr std::array<const char*, n_parameters> parameter_names{" << join(names, ", ") << "};\n"
       << "  static constexpr std::array<double parameters::*, n_parameters> parameter_members{" << join(members, ", ")
       << "};\n\n";
}

// "  static constexpr double NAME[r][c] = {{...}, ...};"
void header_writer::table(const std::string& name, const std::string& dims, const std::vector<std::vector<ex>>& rows) {
  out_ << "  static constexpr double " << name << dims << " = {";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<std::string> row;
    for (const auto& e : rows[r]) row.push_back(entry_literal(e));
    out_ << (r ? ", " : "") << "{" << join(row, ", ") << "}";
  }
  out_ << "};\n";
}

void header_writer::vector_table(const std::string& name, const std::string& dims, const std::vector<ex>& v) {
  std::vector<std::string> row;
  for (const auto& e : v) row.push_back(entry_literal(e));
  out_ << "  static constexpr double " << name << dims << " = {" << join(row, ", ") << "};\n";
}

void header_writer::tables() {
  const int k = s_.k;
  if (!rule_based() && with_difference()) {
    // hamiltonian_difference below serves every step; (26)'s tangent needs a switch.
    if (plan_.integrals == integral_kind::divided_difference)
      out_ << "  // Steps shorter than this fraction of the coordinate's scale take the slope of (26) from\n"
           << "  // the midpoint Hessian, where the exact quotient of gradient differences would cancel.\n"
           << "  static constexpr double guard_fraction = 1.0 / 1024;\n\n";
    return;
  }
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
  // The eliminated form's tables and E^-1 (exact), once for the Einv table and the
  // multiplied-out map below.
  std::optional<eliminated_tables> el;
  GiNaC::matrix Ei;
  if (eliminated()) {
    el = eliminate(s_.element);
    Ei = exact_inverse(el->E_increments());
  }
  if (eliminated()) {
    std::vector<std::vector<ex>> E(k), G(k);
    std::vector<ex> gm1;
    for (int I = 0; I < k; ++I)
      for (int J = 1; J <= k; ++J) {
        E[I].push_back(el->E(I, J));
        G[I].push_back(el->G(I, J));
      }
    for (int I = 0; I < k; ++I) gm1.push_back(el->g[I] - 1);
    out_ << "  // Eliminated form, in increments Dq_J = q_J - q_1 (rows of E and G sum to zero):\n"
         << "  //   R_I = (1/h) M sum_J E_IJ Dq_J + e_I p_1 + h sum_l W_Il dV/dq(q(xi_l))   (Tables II-IV: R1, K1)\n"
         << "  //   p_J - p_1 = (1/h) M sum_L G_JL Dq_L + g1_J p_1                           (momentum updates)\n";
    table("E", "[k][k]", E);
    out_ << "  // Einv = E^-1 (exact rationals): the fixed-point map's S = h (E^-1 (x) M^-1).\n";
    table("Einv", "[k][k]", rows_of(Ei));
    vector_table("e", "[k]", el->e);
    table("G", "[k][k]", G);
    vector_table("g1", "[k]", gm1);
  } else if (!plan_.stage_unknowns) {
    for (int I = 0; I < k; ++I) {
      rows.emplace_back();
      for (int J = 0; J < k; ++J) rows.back().push_back(s_.A(I, J));
    }
    out_ << "  // A_IJ = int_0^1 M~_I M'_J d alpha, J = 2..k+1 (exact rationals).\n";
    table("A", "[k][k]", rows);
    out_ << "  // Ainv = A^-1 (exact rationals): the fixed-point map's S = A^-1 (x) Id.\n";
    table("Ainv", "[k][k]", rows_of(exact_inverse(s_.A)));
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
    // With more nodes than k, D is the left inverse of N^T weighted by the rule,
    // (N w N^T)^-1 N w: exact on stage values of a polynomial of degree k (which every
    // Phi(Y) is), and sum_l D_kl a_lm = w_m, so the end increment is h sum_m w_m Jmat G_m.
    GiNaC::matrix D;
    if (nq == static_cast<std::size_t>(k)) {
      D = NT.inverse();
    } else {
      GiNaC::matrix NW(k, nq);
      for (int J = 0; J < k; ++J)
        for (std::size_t l = 0; l < nq; ++l) NW(J, l) = s_.N[J][l] * s_.rule.weights[l];
      D = NW.mul(NT).inverse().mul(NW);
    }
    std::vector<std::vector<ex>> Drows(k, std::vector<ex>(nq));
    for (int J = 0; J < k; ++J)
      for (std::size_t l = 0; l < nq; ++l) Drows[J][l] = nq == static_cast<std::size_t>(k) ? D(J, l) : D(J, l).expand();
    if (nq == static_cast<std::size_t>(k))
      out_ << "  // Runge-Kutta form of (41) for a rule with k nodes: with a = N^T A^-1 W ((A.1)-(A.3)),\n"
           << "  // (41) reads Y_l = h sum_m a_lm Jmat grad H(z_1 + Y_m) in the stage increments\n"
           << "  // Y_l = z(xi_l) - z_1 = sum_J N_Jl d_J, and d_J = sum_l D_Jl Y_l with D = N^-T.\n";
    else
      out_ << "  // Runge-Kutta form of (41) for a rule with n_quad > k nodes: with a = N^T A^-1 W (rank k),\n"
           << "  // (41) reads Y_l = h sum_m a_lm Jmat grad H(z_1 + Y_m) in the stage increments\n"
           << "  // Y_l = z(xi_l) - z_1 = sum_J N_Jl d_J, and d_J = sum_l D_Jl Y_l with D = (N w N^T)^-1 N w.\n";
    table("a", "[n_quad][n_quad]", t.a);
    if (with_hessian()) stage_eigen_tables(t);
    table("D", "[k][n_quad]", Drows);
    out_ << "  // N_Jl = M_J(xi_l), J = 2..k+1: Y_l = sum_J N_Jl d_J (M_1 drops out, (43)).\n";
    table("N", "[k][n_quad]", s_.N);
    if (plan_.equip) equip_tables(t);
    out_ << "\n";
    return;
  }
  out_ << "  // W_Il = w_l M~_I(xi_l): weighted test functions at the quadrature nodes.\n";
  table("W", "[k][n_quad]", s_.W);
  out_ << "  // N_Jl = M_J(xi_l), J = 2..k+1: z(xi_l) = z_1 + sum_J N_Jl d_J (M_1 drops out, (43)).\n";
  table("N", "[k][n_quad]", s_.N);
  if (eliminated()) {
    // The fixed-point map multiplied out, Phi_I = -h Einv_e_I M^-1 p_1 - h^2 sum_l Einv_W_Il
    // M^-1 dV/dq(q(xi_l)): the runtime prepares the first term and M^-1 once per step
    // (forms/eliminated_form.hpp), and each sweep costs the forces and one product per stage.
    // Each entry is exact (or 60 digits) before it is rounded once.
    std::vector<ex> Ee(k);
    std::vector<std::vector<ex>> EW(k, std::vector<ex>(nq));
    for (int I = 0; I < k; ++I) {
      ex a = 0;
      for (int J = 0; J < k; ++J) a += Ei(I, J) * el->e[J];
      Ee[I] = a.expand();
      for (std::size_t l = 0; l < nq; ++l) {
        ex b = 0;
        for (int J = 0; J < k; ++J) b += Ei(I, J) * s_.W[J][l];
        EW[I][l] = b.expand();
      }
    }
    out_ << "  // Einv_e = E^-1 e and Einv_W = E^-1 W, each entry rounded once: the fixed-point map as\n"
         << "  // Phi_I = -h Einv_e_I M^-1 p_1 - h^2 sum_l Einv_W_Il M^-1 dV/dq(q(xi_l)).\n";
    vector_table("Einv_e", "[k]", Ee);
    table("Einv_W", "[k][n_quad]", EW);
  }
  if (with_tangent() && loop_tangent()) {
    // The loop assembly of the tangent reads the products W_Il N_Jl, rounded once from exact.
    std::vector<std::string> blocks;
    for (int I = 0; I < k; ++I) {
      std::vector<std::string> rowsJ;
      for (int J = 0; J < k; ++J) {
        std::vector<std::string> v;
        for (std::size_t l = 0; l < nq; ++l) v.push_back(entry_literal((s_.W[I][l] * s_.N[J][l]).expand()));
        rowsJ.push_back("{" + join(v, ", ") + "}");
      }
      blocks.push_back("{" + join(rowsJ, ", ") + "}");
    }
    out_ << "  // WN_IJl = W_Il N_Jl, for the loop assembly of the tangent.\n"
         << "  static constexpr double WN[k][k][n_quad] = {" << join(blocks, ", ") << "};\n";
  }
  out_ << "\n";
}


// EQUIP's tables (Brugnano, Iavernaro & Trigiante, "Energy- and quadratic invariants-preserving
// integrators based upon Gauss collocation formulae", SIAM J. Numer. Anal. 50 (2012)
// 2897-2916): Gauss's tableau in
// W-transformed form a = P X P^T Omega, with P_lj = sqrt(2j + 1) L_j(c_l) the orthonormal
// shifted Legendre polynomials at the nodes (j = 0..s-1), Omega = diag(b) and X tridiagonal,
// X_00 = 1/2, X_{j-1,j} = -xi_j, X_{j,j-1} = xi_j, xi_j = 1 / (2 sqrt(4 j^2 - 1)). Since
// X + X^T = e_0 e_0^T, a(alpha) = P (X + alpha W) P^T Omega is symplectic for any skew W, so
// every quadratic invariant is kept for any alpha; W perturbs the last pair,
// xi_{s-1} -> xi_{s-1} (1 - alpha). Emitted: b and Delta = P W P^T Omega, each entry exact
// (square roots, or the 60-digit nodes for s >= 4) until rounded once. The product P X P^T
// Omega is checked against the emitted a, so a wrong sign convention cannot pass silently.
void header_writer::equip_tables(const rk_tableau& t) {
  const int s = static_cast<int>(s_.rule.nodes.size());
  if (s < 2) throw std::logic_error("equip_tables: needs at least 2 Gauss points");
  // P_lj = sqrt(2j + 1) L_j(c_l), L_j(x) = P_j(2x - 1) by the three-term recurrence.
  GiNaC::matrix P(s, s), X(s, s), Om(s, s), Wm(s, s);
  for (int l = 0; l < s; ++l) {
    const ex x = 2 * s_.rule.nodes[l] - 1;
    ex p0 = 1, p1 = x;
    for (int j = 0; j < s; ++j) {
      const ex Lj = j == 0 ? ex(1) : p1;
      P(l, j) = (GiNaC::sqrt(ex(2 * j + 1)) * Lj).expand();
      if (j >= 1) {
        const ex p2 = ((2 * j + 1) * x * p1 - j * p0) / (j + 1);
        p0 = p1;
        p1 = p2.expand();
      }
    }
    Om(l, l) = s_.rule.weights[l];
  }
  auto xi = [](int j) { return 1 / (2 * GiNaC::sqrt(ex(4 * j * j - 1))); };
  X(0, 0) = GiNaC::numeric(1, 2);
  for (int j = 1; j < s; ++j) {
    X(j - 1, j) = -xi(j);
    X(j, j - 1) = xi(j);
  }
  Wm(s - 2, s - 1) = xi(s - 1);
  Wm(s - 1, s - 2) = -xi(s - 1);
  const GiNaC::matrix right = P.transpose().mul(Om);
  const GiNaC::matrix A = P.mul(X).mul(right), Delta = P.mul(Wm).mul(right);
  double worst = 0;
  for (int l = 0; l < s; ++l)
    for (int m = 0; m < s; ++m)
      worst = std::fmax(worst, std::fabs(to_double((A(l, m) - t.a[l][m]).expand())));
  if (!(worst < 1e-30))
    throw std::logic_error("equip_tables: P X P^T Omega differs from the Gauss tableau by " + std::to_string(worst));
  std::vector<std::vector<ex>> Drows(s, std::vector<ex>(s));
  for (int l = 0; l < s; ++l)
    for (int m = 0; m < s; ++m) Drows[l][m] = Delta(l, m).expand();
  out_ << "  // EQUIP (Brugnano, Iavernaro & Trigiante, SIAM J. Numer. Anal. 50 (2012)): the stage\n"
       << "  // table a(alpha) = a + alpha equip_delta, equip_delta = P W P^T diag(b), which is symplectic\n"
       << "  // for every alpha (W skew, on the last pair of the W-transformed tableau), and the Gauss\n"
       << "  // weights b of the end value z_1 + h sum_m b_m Jmat grad H_m (exact until rounded once).\n";
  vector_table("b", "[n_quad]", s_.rule.weights);
  table("equip_delta", "[n_quad][n_quad]", Drows);
  // Every skew pair (i, j), i < j, of the W-transformed tableau, each scaled as the last one
  // (entries +-xi_{s-1}): a(beta) = a + sum_ij beta_ij P W_ij P^T Omega is symplectic for every
  // beta. The runtime combines them into the element's perturbation direction for s >= 3
  // (forms/equip.hpp): on the pendulum the last pair alone moves the end value along the
  // energy level at the lowest point (k = 3), where alpha then grew to O(1).
  const int npairs = s * (s - 1) / 2;
  std::vector<std::string> blocks;
  for (int i = 0; i < s; ++i)
    for (int j = i + 1; j < s; ++j) {
      GiNaC::matrix Wp(s, s);
      Wp(i, j) = xi(s - 1);
      Wp(j, i) = -xi(s - 1);
      const GiNaC::matrix Dp = P.mul(Wp).mul(right);
      std::vector<std::string> rowsl;
      for (int l = 0; l < s; ++l) {
        std::vector<std::string> v;
        for (int m = 0; m < s; ++m) v.push_back(entry_literal(Dp(l, m).expand()));
        rowsl.push_back("{" + join(v, ", ") + "}");
      }
      blocks.push_back("{" + join(rowsl, ", ") + "}");
    }
  out_ << "  static constexpr int equip_pairs = " << npairs << ";\n"
       << "  static constexpr double equip_deltas[equip_pairs][n_quad][n_quad] = {" << join(blocks, ", ") << "};\n";
}

// The eigenstructure of the stage table a for simplified Newton's blocks
// (runtime/tfem/stage_eigenstructure.hpp), computed here once, in double from the
// emitted entries of a, with the runtime's own algorithm: the runner then compiles no
// eigensolver (it was most of the compile time of a small stepper).
void header_writer::stage_eigen_tables(const rk_tableau& t) {
  const Eigen::Index s = static_cast<Eigen::Index>(t.a.size());
  Eigen::MatrixXd A(s, s);
  for (Eigen::Index l = 0; l < s; ++l)
    for (Eigen::Index m = 0; m < s; ++m) A(l, m) = to_double(t.a[std::size_t(l)][std::size_t(m)]);
  Eigen::MatrixXcd T, T_inv;
  Eigen::VectorXcd lambda;
  Eigen::VectorXi kind;
  const bool ok = decompose_stage_table(A, T, T_inv, lambda, kind);
  const double a_norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  auto complex_literal = [&](std::complex<double> z) {
    if (!ok) return std::string("{0.0, 0.0}");
    return "{" + double_literal(z.real()) + ", " + double_literal(z.imag()) + "}";
  };
  auto complex_table = [&](const Eigen::MatrixXcd& M) {
    std::vector<std::string> rows;
    for (Eigen::Index l = 0; l < s; ++l) {
      std::vector<std::string> row;
      for (Eigen::Index m = 0; m < s; ++m) row.push_back(complex_literal(ok ? M(l, m) : 0.0));
      rows.push_back("{" + join(row, ", ") + "}");
    }
    return "{" + join(rows, ", ") + "}";
  };
  std::vector<std::string> lambdas, kinds;
  for (Eigen::Index j = 0; j < s; ++j) {
    lambdas.push_back(complex_literal(ok ? lambda(j) : 0.0));
    kinds.push_back(ok ? std::to_string(kind(j)) : "0");
  }
  out_ << "  // a = T diag(lambda) T^-1 (complex numbers as {re, im}; kind 0: a real eigenvalue, 1 and 2:\n"
       << "  // a conjugate pair), for simplified Newton's blocks I - h lambda_j J. Computed by the\n"
       << "  // generator in double (Eigen's EigenSolver): it shapes the iteration matrix only.\n"
       << "  static constexpr bool a_eigen_ok = " << (ok ? "true" : "false") << ";\n"
       << "  static constexpr double a_norm = " << double_literal(a_norm) << ";\n"
       << "  static constexpr double a_lambda[n_quad][2] = {" << join(lambdas, ", ") << "};\n"
       << "  static constexpr int a_lambda_kind[n_quad] = {" << join(kinds, ", ") << "};\n"
       << "  static constexpr double a_T[n_quad][n_quad][2] = " << complex_table(T) << ";\n"
       << "  static constexpr double a_T_inv[n_quad][n_quad][2] = " << complex_table(T_inv) << ";\n";
}

}  // namespace emit_detail

std::string scheme_namespace(const derived_model& m, const scheme_tables& s) {
  return "tfem_generated::" + m.source.name + "_k" + std::to_string(s.k) + "_" + s.rule.spec.identifier();
}

std::string iteration_name(emitted_iteration it) {
  switch (it) {
    case emitted_iteration::automatic: return "automatic";
    case emitted_iteration::fixed_point: return "fixed-point";
    case emitted_iteration::simplified_newton: return "simplified-newton";
    case emitted_iteration::newton: return "newton";
  }
  return "automatic";
}

emitted_iteration parse_iteration(const std::string& name) {
  for (const auto it : {emitted_iteration::automatic, emitted_iteration::fixed_point,
                        emitted_iteration::simplified_newton, emitted_iteration::newton})
    if (name == iteration_name(it)) return it;
  throw std::invalid_argument("--iteration: expected automatic, fixed-point, simplified-newton or newton (got '" +
                              name + "')");
}

std::string scheme_namespace(const derived_model& m, const scheme_plan& p, emitted_iteration it, bool simd_stages) {
  std::string id = iteration_name(it);
  std::replace(id.begin(), id.end(), '-', '_');
  return "tfem_generated::" + m.source.name + "_k" + std::to_string(p.k) + "_" + p.requested.identifier() +
         (p.form_forced ? "_" + form_name(p.form) : "") + (it == emitted_iteration::automatic ? "" : "_" + id) + (simd_stages ? "_simd_stages" : "");
}

std::string emit_header(const derived_model& m, const scheme_tables& s, const scheme_plan& plan,
                        const emit_options& opt) {
  return emit_detail::header_writer(m, s, plan, opt).write();
}

}  // namespace tfem::gen
