#include <tfem/gen/pipeline.hpp>

#include <stdexcept>

namespace tfem::gen {

void check_scheme_request(int k, const quadrature_spec& q) {
  if (k < 1) throw std::invalid_argument("--k: the polynomial degree must be >= 1 (got " + std::to_string(k) + ")");
  if (k > max_k)
    throw std::invalid_argument("--k: the polynomial degree must be <= " + std::to_string(max_k) + " (got " +
                                std::to_string(k) + "): equally spaced Lagrange elements of higher degree are ill-conditioned");
  if (q.kind == quadrature_kind::gauss && q.points > max_gauss_points)
    throw std::invalid_argument("--quadrature: at most " + std::to_string(max_gauss_points) + " Gauss points (got " +
                                std::to_string(q.points) + ")");
  // EQUIP perturbs the last off-diagonal pair of Gauss's W-transformed tableau X (Brugnano,
  // Iavernaro & Trigiante 2012); with one point X = (1/2) has none, and a skew perturbation of
  // a 1 x 1 matrix is zero.
  if (q.kind == quadrature_kind::equip && k < 2)
    throw std::invalid_argument("--quadrature: 'equip' needs k >= 2 (got k = " + std::to_string(k) +
                                "): 1-point Gauss has no off-diagonal pair to perturb; for k = 1 use "
                                "discrete-gradient (H) or midpoint (quadratic invariants)");
  if (q.kind == quadrature_kind::discrete_gradient && q.points != 0) {
    if (q.points > max_gauss_points)
      throw std::invalid_argument("--quadrature: at most " + std::to_string(max_gauss_points) + " Gauss points (got " +
                                  std::to_string(q.points) + ")");
    // Fewer than k points would not determine the k nodal increments (the rule must
    // integrate the degree 2k - 2 products of the test space for the energy balance).
    if (q.points < k)
      throw std::invalid_argument("--quadrature: '" + q.name() + "' needs at least k = " + std::to_string(k) +
                                  " Gauss points (got " + std::to_string(q.points) +
                                  "): fewer do not determine the element's k nodal increments");
  }
}

generated_scheme generate(const model& m, int k, const quadrature_spec& q, const std::string& source_label,
                          form_request form, emitted_iteration iteration, int batch, bool simd_stages) {
  check_scheme_request(k, q);
  // The lanes of tfem::batch_stepper: double, or a SIMD register of 2, 4 or 8 doubles.
  if (batch != 0 && batch != 1 && batch != 2 && batch != 4 && batch != 8)
    throw std::invalid_argument("--batch: the number of lanes must be 1, 2, 4 or 8 (got " + std::to_string(batch) + ")");
  // Both run the full stage form's sweeps with lane kernels.
  const bool lanes = batch > 0 || simd_stages;
  const std::string flag = batch > 0 ? "--batch" : "--simd-stages";
  const std::string runs = batch > 0 ? "the batch stepper runs" : "the SIMD stages run";
  const std::string needs = batch > 0 ? "the batch stepper needs" : "the SIMD stages need";
  if (lanes && form == form_request::eliminated)
    throw std::invalid_argument(flag + ": " + runs + " the full stage form; use --form full or auto");
  generated_scheme g;
  g.model = derive(m);
  g.plan = plan_scheme(g.model, k, q, lanes ? form_request::full : form);
  // The SIMD stages also serve the energy correction of discrete-gradient with k points (its
  // sweeps evaluate the same k stage gradients); the batch stepper has no correction, and
  // EQUIP's alpha needs stage Hessians, which have no lane kernels.
  const bool correction_ok = simd_stages && batch == 0 && g.plan.energy_correction && !g.plan.equip;
  if (lanes && (!g.plan.stage_unknowns || (g.plan.energy_correction && !correction_ok) ||
                g.plan.integrals != integral_kind::quadrature_rule || g.plan.rule.nodes.size() != static_cast<std::size_t>(k)))
    throw std::invalid_argument(flag + ": " + needs + " a rule of k nodes without energy correction "
                                "(gauss:k, midpoint for k = 1" +
                                (simd_stages && batch == 0 ? std::string(", or discrete-gradient with k > 1 and k points") : "") +
                                "; got '" + q.name() + "' with k = " + std::to_string(k) + ")");
  if (g.plan.energy_correction &&
      (iteration == emitted_iteration::newton || iteration == emitted_iteration::simplified_newton))
    throw std::invalid_argument("--iteration " + iteration_name(iteration) + ": '" + q.name() + "' " +
                                (g.plan.equip ? std::string("solves its scalar alpha")
                                              : std::string("with ") + (k > 1 ? "k > 1" : "more than one point") +
                                                    " solves its energy correction") +
                                " inside the fixed-point iteration only; use --iteration fixed-point or auto");
  // (26) and (47) use no tables of a rule; the element tables are those of k = 1.
  const quadrature_rule rule = g.plan.integrals == integral_kind::quadrature_rule
                                   ? g.plan.rule
                                   : make_rule(parse_quadrature("midpoint"));
  g.tables = assemble(k, rule);
  emit_options opt;
  opt.source_label = source_label;
  opt.iteration = iteration;
  opt.batch = batch;
  opt.simd_stages = simd_stages;
  g.header = emit_header(g.model, g.tables, g.plan, opt);
  g.namespace_name = scheme_namespace(g.model, g.plan, iteration, simd_stages);
  return g;
}

}  // namespace tfem::gen
