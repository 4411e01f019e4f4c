// The generator as one call: model file -> (derived model, scheme tables) ->
// header text. Each stage is also usable alone (model.hpp, derive.hpp,
// scheme.hpp, emit.hpp); this file only wires them and checks the request.
#pragma once
#include <string>

#include <tfem/gen/derive.hpp>
#include <tfem/gen/emit.hpp>
#include <tfem/gen/plan.hpp>
#include <tfem/gen/scheme.hpp>

namespace tfem::gen {

// Limits on what the generator accepts: beyond them equally spaced Lagrange
// elements are badly conditioned and the emitted code grows without use.
constexpr int max_k = 16;

// Throws std::invalid_argument naming the option and the reason.
void check_scheme_request(int k, const quadrature_spec& q);

struct generated_scheme {
  derived_model model;
  scheme_plan plan;
  scheme_tables tables;
  std::string header;
  std::string namespace_name;
};

// source_label names the model in the banner (the path as the user gave it).
// iteration: what the header is emitted for (emit.hpp, emitted_iteration); anything but
// automatic also names the namespace (_fixed_point, _simplified_newton, _newton).
// batch > 0: the header is for tfem::batch_stepper with batch lanes too (emit_options::batch);
// it needs the full stage form of a k-node rule (gauss:k, midpoint), so form auto means full.
// simd_stages: the stage gradients of a sweep in SIMD lanes (emit_options::simd_stages); the
// same requirements as batch.
generated_scheme generate(const model& m, int k, const quadrature_spec& q, const std::string& source_label,
                          form_request form = form_request::automatic,
                          emitted_iteration iteration = emitted_iteration::automatic, int batch = 0,
                          bool simd_stages = false);

}  // namespace tfem::gen
