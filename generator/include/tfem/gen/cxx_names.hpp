// How a model's names become C++ identifiers in the generated header. A coordinate,
// momentum or parameter may be called anything the expression syntax allows (R, K, h, g,
// T, k, int, ...); where that would clash with the emitter's own identifiers in a kernel
// (its parameters P, z, g, hs, ..., the template parameter T, locals, the static members
// the kernels use, namespaces) or with a C++ keyword, the C++ name gets a trailing '_'.
// Model names may not end in '_', so a renamed name never meets a model's name, and the
// emitter's own '_'-names (minor0_, V_, det_, ...) are none of these plus '_'.
#pragma once
#include <string>

namespace tfem::gen {

// The identifier of a state variable's local in the kernels ("const double g_ = z[0];");
// in_natural_kernel: in the natural-form kernels for n > 3, which have more locals.
std::string cxx_local(const std::string& name, bool in_natural_kernel = false);

// The member of the generated `parameters` struct (only keywords are renamed: P.k is fine).
std::string cxx_member(const std::string& name);

}  // namespace tfem::gen
