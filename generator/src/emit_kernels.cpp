#include "emit_writer.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace tfem::gen::emit_detail {

// Emits `target[i] = expr_i;` for a list of expressions with shared temporaries.
std::string header_writer::assign_block(const std::vector<ex>& exprs, const std::vector<std::string>& targets,
                         const std::string& indent, symbol_namer& names, cse_program& prog,
                         std::vector<int>& handles, const std::string& type) {
  for (const auto& e : exprs) handles.push_back(prog.add_output(e));
  std::string temps = prog.temporaries(indent, type);
  std::string body;
  for (std::size_t i = 0; i < exprs.size(); ++i)
    body += indent + targets[i] + " = " + prog.output_code(handles[i]) + ";\n";
  return names.declarations(indent, "z", type) + temps + body;
}

// type: the C++ scalar type of the temporaries ("T" inside the templates on the scalar).
std::string header_writer::simple_function(const std::vector<ex>& exprs, const std::vector<std::string>& targets,
                            const std::string& type) {
  symbol_namer names(m_);
  cse_program prog(names.callback());
  std::vector<int> h;
  return assign_block(exprs, targets, "    ", names, prog, h, type);
}

void header_writer::initial_state() {
  std::vector<std::string> targets;
  for (int i = 0; i < 2 * n_; ++i) targets.push_back("z[" + std::to_string(i) + "]");
  out_ << "  // Initial values ([initial] of the model file).\n";
  out_ << "  static void initial_state([[maybe_unused]] const parameters& P, double* z) {\n"
       << simple_function(m_.initial, targets) << "  }\n\n";
}

void header_writer::invariants() {
  std::vector<std::string> targets;
  for (std::size_t i = 0; i < m_.invariants.size(); ++i) targets.push_back("out[" + std::to_string(i) + "]");
  out_ << "  // Monitored invariants ([invariants] of the model file).\n";
  out_ << "  static void invariants([[maybe_unused]] const parameters& P, [[maybe_unused]] const double* z, "
          "[[maybe_unused]] double* out) {\n"
       << simple_function(m_.invariants, targets) << "  }\n\n";
}

void header_writer::events() {
  std::vector<std::string> targets;
  for (std::size_t i = 0; i < m_.events.size(); ++i) targets.push_back("out[" + std::to_string(i) + "]");
  out_ << "  // Event functions g ([events] of the model file); tfem/events.hpp locates their sign\n"
       << "  // changes on the element polynomial (43).\n";
  out_ << "  static void events([[maybe_unused]] const parameters& P, [[maybe_unused]] const double* z, "
          "double* out) {\n"
       << simple_function(m_.events, targets) << "  }\n\n";
}

void header_writer::time_scale() {
  std::vector<ex> exprs{m_.time_scale};
  exprs.insert(exprs.end(), m_.time_scale_gradient.begin(), m_.time_scale_gradient.end());
  std::vector<std::string> targets;
  for (std::size_t i = 0; i < exprs.size(); ++i) targets.push_back("out[" + std::to_string(i) + "]");
  out_ << "  // The solution's time scale sigma(z) ([step_control] time_scale) in out[0] and its gradient\n"
       << "  // d sigma / dz in out[1 .. n_state]: the reversible step control (tfem/integrate_reversible.hpp)\n"
       << "  // takes steps proportional to sigma along the solution.\n";
  out_ << "  static void time_scale([[maybe_unused]] const parameters& P, [[maybe_unused]] const double* z, "
          "double* out) {\n"
       << simple_function(exprs, targets) << "  }\n\n";
}

void header_writer::pattern_decl(const std::vector<hessian_entry>& pat) {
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

void header_writer::hamiltonian_functions() {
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
  const auto& pat = pattern_;
  // The eliminated form's Newton reads force_jacobian (eliminated_functions), not the Hessian.
  if (with_hessian() && !eliminated()) pattern_decl(pat);
  std::vector<std::string> gt;
  for (int i = 0; i < 2 * n_; ++i) gt.push_back("g[" + std::to_string(i) + "]");
  out_ << "  // grad H = (dH/dq, dH/dp) at z. Returns 0 (no fault possible in this form).\n"
       << "  // T = long double serves the extended-precision refinement of (26) and (47) (cg_stepper).\n";
  {
    const std::string text = "  template <class T = double>\n"
                             "  static int gradient([[maybe_unused]] const parameters& P, const T* z, T* g) {\n" +
                             simple_function(m_.grad, gt, "T") + "    return 0;\n  }\n\n";
    out_ << (lane_kernels() ? lane_kernel(text) : text);
  }
  if (split_gradient()) {
    // The two halves of grad H, each a function of one half of z only (H = T(p) + V(q)).
    const std::vector<ex> dq(m_.grad.begin(), m_.grad.begin() + n_), dp(m_.grad.begin() + n_, m_.grad.end());
    std::vector<std::string> gq(gt.begin(), gt.begin() + n_), gp;
    for (int i = 0; i < n_; ++i) gp.push_back("g[" + std::to_string(i) + "]");
    out_ << "  // H = T(p) + V(q): dH/dq (g[0..ndof)) reads only q = z[0..ndof), dH/dp (g[0..ndof)) only\n"
         << "  // p = z[ndof..n_state), for the Gauss-Seidel sweeps of the fixed point.\n";
    if (lane_kernels()) {
      out_ << lane_kernel("  template <class T = double>\n"
                          "  static int gradient_q([[maybe_unused]] const parameters& P, const T* z, T* g) {\n" +
                          simple_function(dq, gq, "T") + "    return 0;\n  }\n");
      out_ << lane_kernel("  template <class T = double>\n"
                          "  static int gradient_p([[maybe_unused]] const parameters& P, const T* z, T* g) {\n" +
                          simple_function(dp, gp, "T") + "    return 0;\n  }\n")
           << "\n";
    } else {
      out_ << "  static int gradient_q([[maybe_unused]] const parameters& P, const double* z, double* g) {\n"
           << simple_function(dq, gq) << "    return 0;\n  }\n";
      out_ << "  static int gradient_p([[maybe_unused]] const parameters& P, const double* z, double* g) {\n"
           << simple_function(dp, gp) << "    return 0;\n  }\n\n";
    }
  }
  if (!with_hessian() || eliminated()) return;  // a fixed-point iteration needs no Hessian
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
// The two halves of grad H of a natural system with a constant diagonal M, each reading one
// half of z: dH/dq = dV/dq and dH/dp = M^-1 p, for the Gauss-Seidel sweeps of the fixed
// point (split_gradient). gradient_p returns 1 (per lane) where an M_ii is not positive, as
// gradient does.
void header_writer::natural_split_gradient() {
  std::vector<std::string> gq, mq;
  std::vector<ex> masses;
  for (int i = 0; i < n_; ++i) {
    gq.push_back("g[" + std::to_string(i) + "]");
    masses.push_back(m_.M[i][i]);
    mq.push_back("const T Md" + std::to_string(i) + "_");
  }
  std::string fault = "    int fault_ = 0;\n";
  std::string velocities;
  for (int i = 0; i < n_; ++i) {
    const std::string m = "Md" + std::to_string(i) + "_";
    fault += lane_kernels() ? "    fault_ |= tfem::lanes::failing(" + m + " > 0);\n" : "    fault_ |= !(" + m + " > 0);\n";
    velocities += "    g[" + std::to_string(i) + "] = z[ndof + " + std::to_string(i) + "] / " + m + ";\n";
  }
  const std::string q_text = "  template <class T = double>\n"
                             "  static int gradient_q([[maybe_unused]] const parameters& P, const T* z, T* g) {\n" +
                             simple_function(m_.dV, gq, "T") + "    return 0;\n  }\n";
  const std::string p_text = "  template <class T = double>\n"
                             "  static int gradient_p([[maybe_unused]] const parameters& P, const T* z, T* g) {\n" +
                             simple_function(masses, mq, "T") + fault + velocities + "    return fault_;\n  }\n";
  out_ << "  // Constant diagonal M: dH/dq = dV/dq (g[0..ndof)) reads only q = z[0..ndof), dH/dp = M^-1 p\n"
       << "  // (g[0..ndof)) only p = z[ndof..n_state), for the Gauss-Seidel sweeps of the fixed point.\n"
       << (lane_kernels() ? lane_kernel(q_text) + lane_kernel(p_text) : q_text + p_text) << "\n";
}

void header_writer::natural_functions(bool with_hessian) {
  const auto& st = structure_;
  const auto& pat = pattern_;
  // Up to three degrees of freedom M(q) is inverted numerically in closed form (adjugate
  // over determinant, straight-line scalars): Eigen's general LLT solve costs several times
  // more for such sizes (measured with callgrind in tfem bench). Larger systems keep LLT.
  auto emit = [&](int what) {
    // Lane kernels: the gradient's text through lane_kernel (the others are for double only).
    std::ostringstream kept;
    const bool lanes = lane_kernels() && what == 1;
    if (lanes) std::swap(out_, kept);
    if (n_ <= 3) natural_function_small(st, pat, what);
    else natural_function(st, pat, what);
    if (lanes) {
      std::swap(out_, kept);
      out_ << lane_kernel(kept.str());
    }
  };
  emit(0);
  if (with_hessian) pattern_decl(pat);
  emit(1);
  if (split_gradient()) natural_split_gradient();
  if (mass_gauss_seidel()) natural_function_small(st, pat, 3);  // n <= 3, double only
  if (with_hessian) emit(2);
}


// The natural form for n <= 3 as straight-line scalar code (see natural_functions).
// what: 0 hamiltonian, 1 gradient, 2 gradient_hessian, 3 gradient_inverse_mass (the
// gradient and M(q)^-1, for the Gauss-Seidel sweep of mass_gauss_seidel()). Internal names
// end in '_'
// (reserved in model files), so they cannot clash with the model's names.
void header_writer::natural_function_small(const natural_structure& st, const std::vector<hessian_entry>& pat, int what) {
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
      "  static int gradient_hessian([[maybe_unused]] const parameters& P, const T* z, T* g, T* hs) {",
      "template <class T = double>\n"
      "  static int gradient_inverse_mass([[maybe_unused]] const parameters& P, const T* z, T* g, T* mi) {"};
  static const char* doc[] = {
      "  // H = 1/2 p' M(q)^-1 p + V(q); NaN if M(q) is not positive definite. T = long double serves\n"
      "  // the round-off guards of (26) and (47).\n",
      "  // grad H at z: with M v = p, dH/dp = v, dH/dq_i = dV/dq_i - 1/2 v' dM/dq_i v.\n"
      "  // Returns 1 if M(q) is not positive definite.\n"
      "  // T = long double serves the extended-precision refinement of (26) and (47) (cg_stepper).\n",
      "  // grad H and the Hessian entries of hessian_pattern: with w_j = M^-1 (dM/dq_j v),\n"
      "  // H_pp = M^-1, H_qp[i][j] = -(w_i)_j, H_qq[i][j] = d2V_ij - 1/2 v' d2M_ij v + (dM_i v) . w_j.\n"
      "  // Returns 1 if M(q) is not positive definite.\n",
      "  // grad H at z as gradient() computes it, and M(q)^-1 (mi, row-major ndof x ndof) from the\n"
      "  // same subexpressions: the sweep of tfem::forms::stage_mass_gauss_seidel_map applies it to\n"
      "  // the new p stages. Returns 1 if M(q) is not positive definite.\n"};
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
  if (what == 3)
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) out_ << "    mi[" << r * n + c << "] = " << inv(r, c) << ";\n";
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
void header_writer::natural_function(const natural_structure& st, const std::vector<hessian_entry>& pat, int what) {
  const int n = n_;
  symbol_namer names(m_, true);
  cse_program prog(names.callback());
  std::vector<ex> exprs;
  std::vector<std::string> targets;
  auto add = [&](const ex& e, const std::string& t) { exprs.push_back(e); targets.push_back(t); };
  // A diagonal M (the N-body problem, chains of point masses) is inverted entry by entry:
  // the dense LLT of the general case costs several times the gradient itself (measured on
  // the outer solar system, 18 x 18: 8.5x the per-sweep time of a hand-written fixed point).
  bool diagonal = true;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && !m_.M[i][j].is_zero()) diagonal = false;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!diagonal) add(m_.M[i][j], "Mq(" + std::to_string(i) + ", " + std::to_string(j) + ")");
      else if (i == j) add(m_.M[i][i], "Md[" + std::to_string(i) + "]");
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
  bool any_dM = false;
  for (int i = 0; i < n; ++i) any_dM = any_dM || st.dM_nonzero[i];
  if (lane_kernels() && what == 1) {
    // SIMD lanes are no Eigen scalars: a diagonal constant M as an array, v_i = p_i / M_ii.
    if (!diagonal || any_dM)
      throw std::invalid_argument(o_.batch > 0 ? "--batch: a natural system of more than 3 degrees of freedom needs a "
                                                 "constant diagonal mass matrix for the batch stepper"
                                               : "--simd-stages: a natural system of more than 3 degrees of freedom "
                                                 "needs a constant diagonal mass matrix for the SIMD stages");
    out_ << names.declarations("    ", "z", type) << "    " << type << " Md[ndof];\n" << temps;
    for (std::size_t e = 0; e < exprs.size(); ++e) out_ << "    " << targets[e] << " = " << prog.output_code(handles[e]) << ";\n";
    out_ << "    int fault_ = 0;\n"
         << "    for (int i = 0; i < ndof; ++i) {\n"
         << "      fault_ |= tfem::lanes::failing(Md[i] > 0);\n"
         << "      g[ndof + i] = z[ndof + i] / Md[i];\n"
         << "    }\n"
         << "    return fault_;\n  }\n\n";
    return;
  }
  if (!diagonal || what == 2 || (what == 1 && any_dM)) out_ << "    using mat = Eigen::Matrix<" << type << ", ndof, ndof>;\n";
  out_ << "    using vec = Eigen::Matrix<" << type << ", ndof, 1>;\n";
  out_ << names.declarations("    ", "z", type);
  out_ << (diagonal ? "    vec Md;\n" : "    mat Mq;\n");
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
  out_ << "    const vec p = Eigen::Map<const vec>(z + ndof);\n";
  // Positive definite: a diagonal M needs positive entries (the negated test also catches NaN).
  const std::string not_pd = diagonal ? "!(Md.minCoeff() > 0)" : "llt.info() != Eigen::Success";
  if (!diagonal) out_ << "    const Eigen::LLT<mat> llt(Mq);\n";
  const std::string solve_p = diagonal ? "p.cwiseQuotient(Md)" : "llt.solve(p)";
  if (what == 0) {
    out_ << "    if (" << not_pd << ") return T(NAN);\n";
    out_ << "    const vec v = " << solve_p << ";\n";
    out_ << "    return 0.5 * p.dot(v) + V;\n  }\n\n";
    return;
  }
  out_ << "    if (" << not_pd << ") return 1;\n";
  out_ << "    const vec v = " << solve_p << ";\n";
  out_ << "    for (int i = 0; i < ndof; ++i) g[ndof + i] = v[i];\n";
  for (int i = 0; i < n; ++i)
    if (st.dM_nonzero[i]) {
      out_ << "    const vec dMv" << i << " = dM" << i << " * v;\n";
      out_ << "    g[" << i << "] -= 0.5 * v.dot(dMv" << i << ");\n";
    }
  if (what == 2) {
    if (diagonal)
      out_ << "    const mat Minv = Md.cwiseInverse().asDiagonal();\n";
    else
      out_ << "    const mat Minv = llt.solve(mat::Identity());\n";
    for (int j = 0; j < n; ++j)
      if (st.dM_nonzero[j])
        out_ << "    const vec w" << j << " = " << (diagonal ? "dMv" + std::to_string(j) + ".cwiseQuotient(Md)" : "llt.solve(dMv" + std::to_string(j) + ")") << ";\n";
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
void header_writer::eliminated_functions() {
  std::vector<ex> mexprs;
  std::vector<std::string> mt;
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) {
      mexprs.push_back(m_.M[i][j]);
      mt.push_back("Mc[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  out_ << (m_.constant_mass_from_hamiltonian ? "  // The constant mass matrix M = (d2H/dp2)^-1 (H = 1/2 p' M^-1 p + V(q)).\n"
                                              : "  // The constant mass matrix M ([natural] mass_matrix).\n")
       << "  static void mass_matrix([[maybe_unused]] const parameters& P, double (&Mc)[ndof][ndof]) {\n"
       << simple_function(mexprs, mt) << "  }\n\n";
  if (constant_mass_is_diagonal()) {
    // What the eliminated form reads of a diagonal M: n entries, not an n x n array
    // written per evaluation.
    std::vector<ex> dexprs;
    std::vector<std::string> dt;
    for (int i = 0; i < n_; ++i) {
      dexprs.push_back(m_.M[i][i]);
      dt.push_back("Md[" + std::to_string(i) + "]");
    }
    out_ << "  // The diagonal of M (M is diagonal).\n"
         << "  static void mass_matrix_diagonal_entries([[maybe_unused]] const parameters& P, double (&Md)[ndof]) {\n"
         << simple_function(dexprs, dt) << "  }\n\n";
  }
  std::vector<std::string> ft;
  for (int i = 0; i < n_; ++i) ft.push_back("f[" + std::to_string(i) + "]");
  out_ << "  // dV/dq at q.\n"
       << "  static void force([[maybe_unused]] const parameters& P, const double* z, double* f) {\n"
       << simple_function(m_.dV, ft) << "  }\n\n";
  mass_matrix_inverse();
  if (!with_hessian()) return;  // a fixed-point iteration needs no force Jacobian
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


// Eliminated form: M^-1 of the constant mass matrix, derived symbolically here (GiNaC) and
// emitted like the other kernels, for the fixed-point map. Sylvester's criterion on the
// leading principal minors guards it: M must be positive definite.
void header_writer::mass_matrix_inverse() {
  const unsigned n = static_cast<unsigned>(n_);
  GiNaC::matrix M(n, n);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) M(i, j) = m_.M[i][j];
  std::vector<ex> exprs;
  std::vector<std::string> targets;
  // Leading principal minors; for a diagonal M the diagonal entries themselves.
  const bool diagonal = constant_mass_is_diagonal();
  for (unsigned r = 1; r <= n; ++r) {
    if (diagonal) {
      exprs.push_back(M(r - 1, r - 1));
    } else {
      GiNaC::matrix lead(r, r);
      for (unsigned i = 0; i < r; ++i)
        for (unsigned j = 0; j < r; ++j) lead(i, j) = M(i, j);
      exprs.push_back(lead.determinant().normal());
    }
    targets.push_back("const double minor" + std::to_string(r - 1) + "_");
  }
  GiNaC::matrix Mi;
  try {
    Mi = M.inverse();
  } catch (const std::exception&) {
    // Singular for every parameter value: the fault is reported at run time, like the
    // other forms' singular mass matrices.
    out_ << "  // M^-1 of the constant mass matrix: M is singular (the generator found no inverse).\n"
         << "  static constexpr bool mass_matrix_diagonal = false;\n"
         << "  static int mass_matrix_inverse(const parameters&, double (&)[ndof][ndof]) { return 1; }\n\n";
    return;
  }
  symbol_namer names(m_);
  cse_program prog(names.callback());
  std::vector<int> minors, entries;
  for (const auto& e : exprs) minors.push_back(prog.add_output(e));
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) entries.push_back(prog.add_output(Mi(i, j).normal()));
  const std::string temps = prog.temporaries("    ");
  out_ << "  // Whether M (so M^-1) is diagonal: the fixed-point map then scales by its diagonal.\n"
       << "  static constexpr bool mass_matrix_diagonal = " << (diagonal ? "true" : "false") << ";\n"
       << "  // M^-1 of the constant mass matrix (derived symbolically by the generator); returns 1\n"
       << "  // if M is not positive definite (Sylvester's criterion).\n"
       << "  static int mass_matrix_inverse([[maybe_unused]] const parameters& P, double (&Mi)[ndof][ndof]) {\n"
       << temps;
  std::vector<std::string> conds;
  for (unsigned r = 0; r < n; ++r) {
    out_ << "    " << targets[r] << " = " << prog.output_code(minors[r]) << ";\n";
    conds.push_back("minor" + std::to_string(r) + "_ > 0");
  }
  out_ << "    if (!(" << join(conds, " && ") << ")) return 1;\n";
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j)
      out_ << "    Mi[" << i << "][" << j << "] = " << prog.output_code(entries[i * n + j]) << ";\n";
  out_ << "    return 0;\n  }\n\n";
  if (!diagonal) return;
  // The same minors and entries, for the diagonal only (what the fixed-point map reads).
  out_ << "  // The diagonal of M^-1 (M is diagonal); returns 1 if M is not positive definite.\n"
       << "  static int mass_matrix_inverse_diagonal_entries([[maybe_unused]] const parameters& P, "
          "double (&Mid)[ndof]) {\n"
       << temps;
  for (unsigned r = 0; r < n; ++r) out_ << "    " << targets[r] << " = " << prog.output_code(minors[r]) << ";\n";
  out_ << "    if (!(" << join(conds, " && ") << ")) return 1;\n";
  for (unsigned i = 0; i < n; ++i)
    out_ << "    Mid[" << i << "] = " << prog.output_code(entries[i * n + i]) << ";\n";
  out_ << "    return 0;\n  }\n\n";
}

// Whether every off-diagonal entry of the constant mass matrix is zero.
bool header_writer::constant_mass_is_diagonal() const {
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      if (i != j && !m_.M[i][j].is_zero()) return false;
  return true;
}

// The rules that divide an energy difference by the step: (26) and (47), k = 1.
bool header_writer::with_difference() const {
  const bool rule = plan_.integrals == integral_kind::divided_difference ||
                    plan_.integrals == integral_kind::discrete_gradient;
  return rule && !eliminated() && m_.has_difference();
}

// Who gets the kernel: (26) and (47), and discrete-gradient with k > 1 (or N > 1 points),
// whose end value the runtime moves onto the tracked energy with it (cg_stepper::refine).
bool header_writer::emits_difference() const {
  return with_difference() || (plan_.energy_correction && !plan_.equip && m_.has_difference());
}

void header_writer::hamiltonian_difference() {
  symbol_namer names(m_);
  cse_program prog(names.callback());
  out_ << "  // H(z + d) - H(z), rewritten by the generator so that no two values of H are subtracted\n"
       << "  // (sin u_2 - sin u_1 = 2 cos(u_1 + du/2) sin(du/2), u_2^2 - u_1^2 = du (u_1 + u_2), ...): it\n"
       << "  // carries the rounding of grad H . d only, where H(z + d) - H(z) carries eps |H|. The\n"
       << (with_difference() ? "  // numerator of (47) and the quotient of (26) are formed from it (tfem/forms).\n"
                             : "  // runtime moves the corrected Gauss rule's end value onto the tracked energy with it\n"
                               "  // (cg_stepper::refine).\n")
       << "  template <class T = double>\n"
       << "  static T hamiltonian_difference([[maybe_unused]] const parameters& P, const T* z, const T* d) {\n";
  if (!m_.natural()) {
    const int h = prog.add_output(m_.H_difference);
    const std::string temps = prog.temporaries("    ", "T");
    const std::string value = prog.output_code(h);
    out_ << names.declarations("    ", "z", "T") << names.increment_declarations("    ", "d", "T") << temps
         << "    return " << value << ";\n  }\n\n";
    return;
  }
  // Natural form: dV from the rules, and the kinetic part through
  //   p_2' M_2^-1 p_2 - p_1' M_1^-1 p_1 = dp . (v_1 + v_2) - v_1' (M_2 - M_1) v_2,  v = M^-1 p
  // (M symmetric), with the entries of M_2 - M_1 from the rules as well, and M_2 = M_1 + that
  // (no second evaluation of M's functions).
  std::vector<ex> exprs;
  std::vector<std::string> targets;
  for (int r = 0; r < n_; ++r)
    for (int c = 0; c < n_; ++c) {
      const std::string at = "(" + std::to_string(r) + ", " + std::to_string(c) + ")";
      exprs.push_back(m_.M[r][c]);
      targets.push_back("M1_" + at);
      exprs.push_back(m_.M_difference[r][c]);
      targets.push_back("dM_" + at);
    }
  exprs.push_back(m_.V_difference);
  targets.push_back("const T dV_");
  std::vector<int> handles;
  for (const auto& e : exprs) handles.push_back(prog.add_output(e));
  const std::string temps = prog.temporaries("    ", "T");
  std::string body;
  for (std::size_t i = 0; i < exprs.size(); ++i) body += "    " + targets[i] + " = " + prog.output_code(handles[i]) + ";\n";
  out_ << "    using mat_ = Eigen::Matrix<T, ndof, ndof>;\n"
       << "    using vec_ = Eigen::Matrix<T, ndof, 1>;\n"
       << names.declarations("    ", "z", "T") << names.increment_declarations("    ", "d", "T")
       << "    mat_ M1_, dM_;\n"
       << temps << body
       << "    const Eigen::LLT<mat_> llt1_(M1_), llt2_(mat_(M1_ + dM_));\n"
       << "    if (llt1_.info() != Eigen::Success || llt2_.info() != Eigen::Success) return T(NAN);\n"
       << "    const vec_ p1_ = Eigen::Map<const vec_>(z + ndof), dp_ = Eigen::Map<const vec_>(d + ndof);\n"
       << "    const vec_ v1_ = llt1_.solve(p1_), v2_ = llt2_.solve(vec_(p1_ + dp_));\n"
       << "    return 0.5 * (dp_.dot(v1_ + v2_) - v1_.dot(dM_ * v2_)) + dV_;\n  }\n\n";
}

std::string header_writer::lane_kernel(const std::string& text) {
  // std::f( -> f(, collecting the names for one using-declaration.
  std::string out;
  std::set<std::string> used;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 5, "std::") == 0) {
      std::size_t j = i + 5;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      if (j < text.size() && text[j] == '(') {
        used.insert(text.substr(i + 5, j - i - 5));
        i += 5;
        continue;
      }
    }
    out += text[i++];
  }
  // The fault test: `    if (!(a && b)) return 1;` -> a mask kept to the end.
  bool fault = false;
  const std::string open = "    if (!(", close = ")) return 1;\n";
  if (const std::size_t a = out.find(open); a != std::string::npos) {
    const std::size_t b = out.find(close, a);
    if (b != std::string::npos) {
      std::string cond = out.substr(a + open.size(), b - a - open.size());
      for (std::size_t p; (p = cond.find(" && ")) != std::string::npos;) cond.replace(p, 4, ", ");
      out.replace(a, b + close.size() - a, "    const int fault_ = tfem::lanes::failing(" + cond + ");\n");
      fault = true;
    }
  }
  if (fault) {
    const std::size_t r = out.rfind("    return 0;\n");
    if (r != std::string::npos) out.replace(r, 14, "    return fault_;\n");
  }
  if (!used.empty()) {
    std::string decl = "    using ";
    bool first = true;
    for (const auto& f : used) {
      decl += (first ? "std::" : ", std::") + f;
      first = false;
    }
    decl += ";\n";
    const std::size_t body = out.find("{\n");
    if (body != std::string::npos) out.insert(body + 2, decl);
  }
  return out;
}

}  // namespace tfem::gen::emit_detail
