#include <tfem/gen/cxx_names.hpp>

#include <regex>
#include <set>

namespace tfem::gen {

namespace {

bool is_keyword(const std::string& s) {
  static const std::set<std::string> keywords = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
      "char", "char16_t", "char32_t", "class", "compl", "const", "constexpr", "const_cast", "continue", "decltype",
      "default", "delete", "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false",
      "float", "for", "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept",
      "not", "not_eq", "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
      "reinterpret_cast", "return", "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct",
      "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union",
      "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq"};
  return keywords.count(s) > 0;
}

// What is in scope inside the kernels that declare the model's names as locals
// (hamiltonian, gradient, gradient_hessian, vector_field, invariants, force, force_jacobian:
// emit_kernels.cpp) besides those names: their parameters, the scalar type T, their
// locals, namespaces and types, and the static members their bodies use. The residual
// functions, whose parameters are x, h, R, K, ..., declare no model names.
bool is_emitter_name(const std::string& s) {
  static const std::set<std::string> names = {
      "P", "z", "g", "hs", "f", "hv", "out", "T", "Mc", "Mi", "Md", "Mid",       // parameters, T
      "NAN",                                                                      // macros
      "std", "Eigen", "tfem", "Map", "Matrix", "parameters", "scheme",            // namespaces, types
      "ndof", "n_state", "n_hessian", "n_force_jacobian", "n_invariants"};        // static members
  return names.count(s) > 0;
}

// The locals of the natural-form kernels for n > 3 (emit_kernels.cpp, natural_function).
bool is_natural_kernel_local(const std::string& s) {
  static const std::set<std::string> names = {"mat", "vec", "Md", "Mq", "Hqq", "V", "p", "llt", "v", "Minv", "i"};
  static const std::regex numbered("(dM|d2M|dMv|w)[0-9]+");
  return names.count(s) > 0 || std::regex_match(s, numbered);
}

}  // namespace

std::string cxx_local(const std::string& name, bool in_natural_kernel) {
  const bool clash = is_keyword(name) || is_emitter_name(name) || (in_natural_kernel && is_natural_kernel_local(name));
  return clash ? name + "_" : name;
}

std::string cxx_member(const std::string& name) { return is_keyword(name) ? name + "_" : name; }

}  // namespace tfem::gen
