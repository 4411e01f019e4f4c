// Stage 4 of the generator: print one self-contained C++ header per
// (model, k, quadrature), following docs/generated-interface.md.
#pragma once
#include <string>

#include "derive.hpp"
#include "plan.hpp"
#include "scheme.hpp"

namespace tfem {

constexpr const char* generator_version = "0.1.0";

struct emit_options {
  std::string source_label;  // how the banner names the model file (e.g. "models/pendulum.toml")
};

// The namespace of a scheme: tfem_generated::<model>_k<K>_<quadrature id>.
std::string scheme_namespace(const derived_model& m, const scheme_tables& s);
std::string scheme_namespace(const derived_model& m, const scheme_plan& p);

std::string emit_header(const derived_model& m, const scheme_tables& s, const scheme_plan& plan,
                        const emit_options& opt);

}  // namespace tfem
