// The tangents of the full form with a standard rule. Up to max_unrolled_unknowns
// unknowns the generator writes one assignment per entry of K, with the structurally
// zero Hessian entries left out and the table products folded into the literals: no
// zeroing pass, no scatter, no read-modify-write of K (measured against a hand-written
// Gauss2: the loop version cost 1.4-1.5x per step, tfem bench --only handwritten). That
// code grows as n_unknowns^2 and so does its compile time; larger systems call the loop
// assemblies of runtime/tfem/forms instead (the same doubles in K).
#include "emit_writer.hpp"

namespace tfem::gen::emit_detail {

std::map<std::pair<int, int>, int> header_writer::hessian_positions() const {
  const auto& pat = pattern_;
  std::map<std::pair<int, int>, int> entry;
  for (std::size_t e = 0; e < pat.size(); ++e) entry[{pat[e].row, pat[e].col}] = static_cast<int>(e);
  return entry;
}

// Stage form: blocks delta_lm Id - h a_lm Jmat Hess H(z_1 + Y_m).
void header_writer::stage_tangent() {
  out_ << "  // Residual and its exact tangent (column-major): blocks delta_lm Id - h a_lm Jmat Hess H(z_1 + Y_m)";
  if (loop_tangent()) {
    out_ << ",\n  // assembled by loops (a large system: tfem/forms/stage_form.hpp).\n";
  } else {
    out_ << ",\n  // one assignment per entry with the structurally zero Hessian entries left out (no\n"
         << "  // zeroing pass, no scatter: see tfem bench --only handwritten).\n";
  }
  out_ << R"(  static int residual_tangent(const parameters& P, const double* z1, const double* y, double h, double* R,
                              double* K) {
    double G[n_quad][n_state], hs[n_quad][n_hessian > 0 ? n_hessian : 1];
    if (const int fault = tfem::forms::stage_gradients_hessians<scheme>(P, z1, y, G, hs)) return fault;
    tfem::forms::stage_residual_from_gradients<scheme>(y, h, G, R);
)";
  if (loop_tangent()) {
    out_ << "    tfem::forms::stage_tangent_loops<scheme>(h, hs, K);\n    return 0;\n  }\n\n";
    return;
  }
  out_ << R"(    double ha[n_quad][n_quad];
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

// Nodal form: dR/dd = A (x) Id - h sum_l W_Il N_Jl Jmat Hess H(z(xi_l)).
void header_writer::nodal_tangent() {
  out_ << "  // Residual and its exact tangent dR/dd (column-major): A (x) Id - h sum_l W_Il N_Jl Jmat Hess H";
  if (loop_tangent()) {
    out_ << ",\n  // assembled by loops (a large system: tfem/forms/nodal_form.hpp).\n";
  } else {
    out_ << ",\n  // one assignment per entry with the structurally zero Hessian entries left out and\n"
         << "  // W_Il N_Jl folded into the literals (no zeroing pass, no scatter, no read-modify-write).\n";
  }
  out_ << R"(  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h, double* R,
                              double* K) {
    double v[n_quad][n_hessian > 0 ? n_hessian : 1];  // v = h Hess H(z(xi_l)), pattern entries
    if (const int fault = tfem::forms::nodal_residual_hessians<scheme>(P, z1, d, h, R, v)) return fault;
)";
  if (loop_tangent()) {
    out_ << "    tfem::forms::nodal_tangent_loops<scheme>(v, K);\n    return 0;\n  }\n\n";
    return;
  }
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

}  // namespace tfem::gen::emit_detail
