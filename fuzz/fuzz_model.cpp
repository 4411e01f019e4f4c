// libFuzzer target for the model reader: TOML text -> read_model_string -> derive.
// Both document one exception, tfem::gen::input_error, whose what() is one line
// "<file>: <key>: <reason>"; that is caught (and its one-line form checked). Anything
// else - another exception (std::terminate), a crash, a hang, a sanitizer report - is a
// bug. Build and run: bash tools/fuzz.sh [SECONDS].
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <tfem/gen/derive.hpp>
#include <tfem/gen/model.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = "fuzz.toml";
  try {
    const tfem::gen::model m = tfem::gen::read_model_string(text, file);
    const tfem::gen::derived_model d = tfem::gen::derive(m);
    if (d.n != m.ndof() || d.initial.size() != 2 * d.n) std::abort();
  } catch (const tfem::gen::input_error& e) {
    const std::string what = e.what();
    if (what.rfind(file + ": ", 0) != 0 || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "input_error is not one line '<file>: ...': %s\n", what.c_str());
      std::abort();
    }
  }
  return 0;
}
