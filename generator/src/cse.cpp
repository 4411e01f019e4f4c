#include <tfem/gen/cse.hpp>

namespace tfem::gen {

cse_program::cse_program(std::function<std::string(const GiNaC::symbol&)> symbol_name)
    : symbol_name_(symbol_name), dag_(std::move(symbol_name)) {}

int cse_program::add_output(const GiNaC::ex& e) {
  dag_.add_root(e);
  printer_.reset();
  return static_cast<int>(dag_.roots().size()) - 1;
}

const cxx_printer& cse_program::printer() const {
  if (!printer_) printer_ = std::make_unique<cxx_printer>(dag_, symbol_name_);
  return *printer_;
}

std::string cse_program::temporaries(const std::string& indent, const std::string& type) const {
  return printer().temporaries(indent, type);
}

std::string cse_program::output_code(int handle) const {
  return printer().code(dag_.roots().at(handle));
}

}  // namespace tfem::gen
