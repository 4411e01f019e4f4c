// Build-time tool of the forms tests: writes the headers that test_forms compiles, with the
// generator library's stages (the `tfem gen` command line has no switch for the iteration
// or the unrolling limit yet). Usage: write_headers <source dir> <output dir>, or, for one
// header (compile-time measurements), write_headers --one <model.toml> <k> <quadrature>
// <iteration> <max unrolled unknowns> <output file>.
#include <cstdio>
#include <fstream>
#include <string>

#include <tfem/gen/emit.hpp>
#include <tfem/gen/model.hpp>
#include <tfem/gen/pipeline.hpp>

namespace {

struct request {
  const char* file;  // relative to the source dir
  int k;
  const char* quadrature;
  tfem::gen::emitted_iteration iteration;
  int max_unrolled;     // emit_options::max_unrolled_unknowns
  const char* output;   // file name; the namespace is in the header
};

void write(const std::string& src, const std::string& out, const request& r) {
  const tfem::gen::model m = tfem::gen::read_model_file(src.empty() ? std::string(r.file) : src + "/" + r.file);
  const auto q = tfem::gen::parse_quadrature(r.quadrature);
  tfem::gen::check_scheme_request(r.k, q);
  const tfem::gen::derived_model d = tfem::gen::derive(m);
  const tfem::gen::scheme_plan plan = tfem::gen::plan_scheme(d, r.k, q, tfem::gen::form_request::automatic);
  const tfem::gen::quadrature_rule rule = plan.integrals == tfem::gen::integral_kind::quadrature_rule
                                         ? plan.rule
                                         : tfem::gen::make_rule(tfem::gen::parse_quadrature("midpoint"));
  tfem::gen::emit_options opt;
  opt.source_label = r.file;
  opt.iteration = r.iteration;
  opt.max_unrolled_unknowns = r.max_unrolled;
  std::ofstream(out.empty() ? std::string(r.output) : out + "/" + r.output) << tfem::gen::emit_header(d, tfem::gen::assemble(r.k, rule), plan, opt);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 8 && std::string(argv[1]) == "--one") {
    try {
      const std::string iteration = argv[5];
      write("", "", {argv[2], std::stoi(argv[3]), argv[4], tfem::gen::parse_iteration(iteration), std::stoi(argv[6]),
                     argv[7]});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "write_headers: %s\n", e.what());
      return 1;
    }
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: write_headers <source dir> <output dir>\n");
    return 2;
  }
  using it = tfem::gen::emitted_iteration;
  constexpr int dflt = tfem::gen::max_unrolled_unknowns;
  const request requests[] = {
      // Fixed point: one header per form.
      {"models/pendulum.toml", 2, "gauss:2", it::fixed_point, dflt, "fp_pendulum_k2_gauss_2.hpp"},
      {"models/pendulum.toml", 1, "trapezoidal", it::fixed_point, dflt, "fp_pendulum_k1_trapezoidal.hpp"},
      {"models/henon_heiles.toml", 3, "exact", it::fixed_point, dflt, "fp_henon_heiles_k3_exact.hpp"},
      {"models/fpu.toml", 2, "gauss:2", it::fixed_point, dflt, "fp_fpu_k2_gauss_2.hpp"},
      {"models/pendulum.toml", 1, "exact", it::fixed_point, dflt, "fp_pendulum_k1_exact.hpp"},
      {"models/double_pendulum.toml", 1, "discrete-gradient", it::fixed_point, dflt,
       "fp_double_pendulum_k1_discrete_gradient.hpp"},
      {"models/double_pendulum.toml", 1, "midpoint", it::fixed_point, dflt, "fp_double_pendulum_k1_midpoint.hpp"},
      {"tests/forms/coupled_masses.toml", 2, "gauss:2", it::fixed_point, dflt, "fp_coupled_masses_k2_gauss_2.hpp"},
      // Simplified Newton: the stage form without residual_tangent, the nodal form with it.
      {"models/kepler.toml", 2, "gauss:2", it::simplified_newton, dflt, "sn_kepler_k2_gauss_2.hpp"},
      {"models/henon_heiles.toml", 3, "exact", it::simplified_newton, dflt, "sn_henon_heiles_k3_exact.hpp"},
      // Loop-based tangents (no unrolling at all), against the committed unrolled headers.
      {"models/kepler.toml", 2, "gauss:2", it::newton, 0, "loop_kepler_k2_gauss_2.hpp"},
      {"models/henon_heiles.toml", 3, "exact", it::newton, 0, "loop_henon_heiles_k3_exact.hpp"},
      {"models/double_pendulum.toml", 1, "gauss:3", it::newton, 0, "loop_double_pendulum_k1_gauss_3.hpp"},
      // The eliminated form with a non-diagonal constant M, every member.
      {"tests/forms/coupled_masses.toml", 2, "gauss:2", it::automatic, dflt, "coupled_masses_k2_gauss_2.hpp"},
  };
  try {
    for (const auto& r : requests) write(argv[1], argv[2], r);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_headers: %s\n", e.what());
    return 1;
  }
  return 0;
}
