#include "pipeline.hpp"

#include <stdexcept>

namespace tfem {

void check_scheme_request(int k, const quadrature_spec& q) {
  if (k < 1) throw std::invalid_argument("--k: the polynomial degree must be >= 1 (got " + std::to_string(k) + ")");
  if (k > max_k)
    throw std::invalid_argument("--k: the polynomial degree must be <= " + std::to_string(max_k) + " (got " +
                                std::to_string(k) + "): equally spaced Lagrange elements of higher degree are ill-conditioned");
  if (q.kind == quadrature_kind::gauss && q.points > max_gauss_points)
    throw std::invalid_argument("--quadrature: at most " + std::to_string(max_gauss_points) + " Gauss points (got " +
                                std::to_string(q.points) + ")");
  if (q.kind == quadrature_kind::exact || q.kind == quadrature_kind::discrete_gradient)
    throw std::invalid_argument("--quadrature: '" + q.name() +
                                "' is not implemented yet; available: gauss:N, midpoint, trapezoidal");
}

generated_scheme generate(const model& m, int k, const quadrature_spec& q, const std::string& source_label) {
  check_scheme_request(k, q);
  generated_scheme g;
  g.model = derive(m);
  g.tables = assemble(k, make_rule(q));
  g.header = emit_header(g.model, g.tables, emit_options{source_label});
  g.namespace_name = scheme_namespace(g.model, g.tables);
  return g;
}

}  // namespace tfem
