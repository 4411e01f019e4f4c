// The members of each form. Their loops do not depend on the model, so they live once in
// the runtime (runtime/tfem/forms/, templates on the scheme) and the header's members
// delegate to them: member bodies are a complete-class context, so `scheme` can be passed
// as the template argument there. What stays in the header is the tables, the model's
// kernels and the unrolled tangent assemblies (emit_tangent.cpp).
#include "emit_writer.hpp"

namespace tfem::gen::emit_detail {

void header_writer::shape() {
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
       << "  static void shape(double alpha, double* M) { tfem::forms::shape<scheme>(alpha, M); }\n\n";
}

void header_writer::vector_field() {
  out_ << "  // f = Jmat grad H = (dH/dp, -dH/dq) (3); used by the runtime's first-step predictor.\n"
       << "  static int vector_field(const parameters& P, const double* z, double* f) {\n"
       << "    return tfem::forms::vector_field<scheme>(P, z, f);\n  }\n\n";
}

void header_writer::form_members() {
  if (eliminated()) eliminated_members();
  else if (plan_.integrals == integral_kind::divided_difference) divided_difference_members();
  else if (plan_.integrals == integral_kind::discrete_gradient) discrete_gradient_members();
  else if (plan_.stage_unknowns) stage_members();
  else nodal_members();
}

namespace {

// "  static int NAME(const parameters& P, const double* z1, const double* X, double h, double* OUT) {
//      return tfem::forms::CALL<scheme>(P, z1, X, h, OUT);
//    }"
std::string delegate(const std::string& name, const std::string& x, const std::string& out, const std::string& call) {
  return "  static int " + name + "(const parameters& P, const double* z1, const double* " + x +
         ", double h, double* " + out + ") {\n    return tfem::forms::" + call + "<scheme>(P, z1, " + x + ", h, " +
         out + ");\n  }\n";
}

const char* nodal_mapping =
    "  // Full form: the unknowns are the nodal increments themselves.\n"
    "  static int nodes_from_unknowns(const parameters&, const double*, const double* x, double, double* dz) {\n"
    "    return tfem::forms::nodal_nodes_from_unknowns<scheme>(x, dz);\n  }\n"
    "  static void unknowns_from_nodes(const double* dz, double* x) {\n"
    "    tfem::forms::nodal_unknowns_from_nodes<scheme>(dz, x);\n  }\n";

}  // namespace

void header_writer::stage_members() {
  // --simd-stages: the same forms with the stage gradients from SIMD lanes (stage_lanes.hpp):
  // the residual and the map reach them through tfem::forms::stage_gradients, the
  // Gauss-Seidel sweep has its own lane version (two half sweeps of different kernels).
  const std::string lanes = o_.simd_stages ? "stage_lanes_" : "stage_";
  if (o_.simd_stages)
    out_ << "  // The k stage gradients G[m] = grad H(z_1 + Y_m) side by side in SIMD lanes; every form of\n"
         << "  // the runtime that needs them (tfem::forms::stage_gradients) takes them from here.\n"
         << "  static int stage_gradients(const parameters& P, const double* z1, const double* y, double (*G)[n_state]) {\n"
         << "    return tfem::forms::stage_lanes_gradients<scheme>(P, z1, y, G);\n  }\n\n";
  out_ << "  // Residual in the stage increments y: R_l = Y_l - h sum_m a_lm Jmat grad H(z_1 + Y_m).\n"
       << delegate("residual", "y", "R", "stage_residual") << "\n"
       << "  // Phi(Y)_l = h sum_m a_lm Jmat grad H(z_1 + Y_m): R = Y - Phi(Y) (S = identity).\n"
       << delegate("fixed_point_map", "y", "phi", "stage_fixed_point_map") << "\n";
  if (gauss_seidel())
    out_ << "  // The same fixed point swept Gauss-Seidel style (H = T(p) + V(q)): the p stages from the\n"
         << "  // current q stages, then the q stages from the new p stages.\n"
         << delegate("gauss_seidel_map", "y", "phi", lanes + "gauss_seidel_map") << "\n";
  if (mass_gauss_seidel())
    out_ << "  // The same fixed point swept Gauss-Seidel style for dH/dp = M(q)^-1 p: the p stages from\n"
         << "  // dH/dq at the current stages, then the q stages from M(q)^-1 of those stages applied to\n"
         << "  // the new p stages.\n"
         << delegate("mass_gauss_seidel_map", "y", "phi", "stage_mass_gauss_seidel_map") << "\n";
  if (with_tangent()) stage_tangent();
  out_ << "  // Stage form: d_J = sum_l D_Jl Y_l, and Y_l = sum_J N_Jl d_J (e.g. of a predictor's d).\n"
       << "  static int nodes_from_unknowns(const parameters&, const double*, const double* y, double, double* dz) {\n"
       << "    return tfem::forms::stage_nodes_from_unknowns<scheme>(y, dz);\n  }\n"
       << "  static void unknowns_from_nodes(const double* dz, double* y) {\n"
       << "    tfem::forms::stage_unknowns_from_nodes<scheme>(dz, y);\n  }\n";
}

void header_writer::nodal_members() {
  out_ << "  // Residual of (41) in the increments d: R_I = sum_J A_IJ d_J - h sum_l W_Il Jmat grad H(z(xi_l)).\n"
       << delegate("residual", "d", "R", "nodal_residual") << "\n"
       << "  // Phi(d) = (A^-1 (x) Id) h sum_l W_Il Jmat grad H(z(xi_l)): d - Phi(d) = (A^-1 (x) Id) R(d).\n"
       << delegate("fixed_point_map", "d", "phi", "nodal_fixed_point_map") << "\n";
  if (with_tangent()) nodal_tangent();
  out_ << nodal_mapping;
}

void header_writer::eliminated_members() {
  out_ << "  // Residual of the eliminated system (Tables II-IV, (a)) in the unknowns x = (Dq_2, ..., Dq_{k+1}).\n"
       << delegate("residual", "x", "R", "eliminated_residual") << "\n"
       << "  // Phi(x) = -h (E^-1 (x) M^-1)(e_I p_1 + h sum_l W_Il dV/dq(q(xi_l))):\n"
       << "  // x - Phi(x) = h (E^-1 (x) M^-1) R(x). Returns 1 if M is not positive definite.\n"
       << delegate("fixed_point_map", "x", "phi", "eliminated_fixed_point_map") << "\n";
  if (with_tangent())
    out_ << "  // Residual and exact tangent (Tables II-IV, (b)): K = K1 + h sum_l W_Il N_Jl d2V/dq2 (column-major).\n"
         << "  static int residual_tangent(const parameters& P, const double* z1, const double* x, double h, double* R,\n"
         << "                              double* K) {\n"
         << "    return tfem::forms::eliminated_residual_tangent<scheme>(P, z1, x, h, R, K);\n  }\n\n";
  out_ << "  // Nodal increments dz_J = z_J - z_1 (J = 2..k+1, layout dz[(J-2)*n_state + i]) from the\n"
       << "  // unknowns x = (Dq_2, ..., Dq_{k+1}): the momentum updates of Tables II-IV, (c).\n"
       << "  static int nodes_from_unknowns(const parameters& P, const double* z1, const double* x, double h, double* dz) {\n"
       << "    return tfem::forms::eliminated_nodes_from_unknowns<scheme>(P, z1, x, h, dz);\n  }\n"
       << "  // The unknowns (the q increments) of given nodal increments, e.g. a predictor's.\n"
       << "  static void unknowns_from_nodes(const double* dz, double* x) {\n"
       << "    tfem::forms::eliminated_unknowns_from_nodes<scheme>(dz, x);\n  }\n";
}

void header_writer::divided_difference_members() {
  out_ << "  // Residual (25)/(28) with the divided differences (26): R = d - h Jmat (DD_q, DD_p).\n"
       << "  // T = long double for the refinement (tfem/forms/divided_difference.hpp: the round-off guard).\n"
       << "  template <class T = double>\n"
       << "  static int residual(const parameters& P, const T* z1, const T* d, T h, T* R) {\n"
       << "    return tfem::forms::divided_difference_residual<scheme, T>(P, z1, d, h, R);\n  }\n\n"
       << "  // Phi(d) = h Jmat (DD_q, DD_p): R = d - Phi(d) (S = identity).\n"
       << delegate("fixed_point_map", "d", "phi", "divided_difference_fixed_point_map") << "\n";
  if (with_tangent())
    out_ << "  // Residual and its exact tangent (column-major).\n"
         << "  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h, double* R,\n"
         << "                              double* K) {\n"
         << "    return tfem::forms::divided_difference_residual_tangent<scheme>(P, z1, d, h, R, K);\n  }\n\n";
  out_ << nodal_mapping;
}

void header_writer::discrete_gradient_members() {
  out_ << "  // Residual of Table V with the discrete gradient (47): R = d - h Jmat gbar.\n"
       << "  // T = long double for the refinement (tfem/forms/discrete_gradient.hpp: the round-off guard).\n"
       << "  template <class T = double>\n"
       << "  static int residual(const parameters& P, const T* z1, const T* d, T h, T* R) {\n"
       << "    return tfem::forms::discrete_gradient_residual<scheme, T>(P, z1, d, h, R);\n  }\n\n"
       << "  // Phi(d) = h Jmat gbar(z_1, d): R = d - Phi(d) (S = identity).\n"
       << delegate("fixed_point_map", "d", "phi", "discrete_gradient_fixed_point_map") << "\n";
  if (with_tangent())
    out_ << "  // Residual and its exact tangent K = Id - h Jmat d gbar / d d (column-major).\n"
         << "  static int residual_tangent(const parameters& P, const double* z1, const double* d, double h, double* R,\n"
         << "                              double* K) {\n"
         << "    return tfem::forms::discrete_gradient_residual_tangent<scheme>(P, z1, d, h, R, K);\n  }\n\n";
  out_ << nodal_mapping;
}

}  // namespace tfem::gen::emit_detail
