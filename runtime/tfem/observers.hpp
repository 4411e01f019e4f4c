// Observers for the integrate functions, called as observer(z, t) at every time node:
// a CSV trajectory writer, an energy / invariant monitor, and tee() to combine them.
#pragma once
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

namespace tfem {

// trajectory.csv: header t,<state names>,H,<invariant names>; one row per node, every
// number as %.17g (round-trips a double). Each row is complete before the next observer
// call, so a run that stops early leaves a valid file; the destructor flushes and closes.
template <class Scheme>
class csv_writer {
 public:
  using state_type = Eigen::Matrix<double, Scheme::n_state, 1>;

  csv_writer(const std::string& path, const typename Scheme::parameters& parameters)
      : file_(std::fopen(path.c_str(), "w")), parameters_(parameters) {
    if (!file_) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
    std::fputs("t", file_.get());
    for (const char* name : Scheme::state_names) std::fprintf(file_.get(), ",%s", name);
    std::fputs(",H", file_.get());
    for (const char* name : Scheme::invariant_names) std::fprintf(file_.get(), ",%s", name);
    std::fputc('\n', file_.get());
  }

  void operator()(const state_type& z, double t) {
    std::array<double, Scheme::n_invariants> invariants{};
    Scheme::invariants(parameters_, z.data(), invariants.data());
    std::fprintf(file_.get(), "%.17g", t);
    for (int i = 0; i < Scheme::n_state; ++i) std::fprintf(file_.get(), ",%.17g", z(i));
    std::fprintf(file_.get(), ",%.17g", Scheme::hamiltonian(parameters_, z.data()));
    for (double value : invariants) std::fprintf(file_.get(), ",%.17g", value);
    std::fputc('\n', file_.get());
  }

  void flush() { std::fflush(file_.get()); }
  // False once a write has failed (disk full, ...); worth checking at the end of a run.
  bool good() const { return !std::ferror(file_.get()); }

 private:
  struct closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, closer> file_;
  typename Scheme::parameters parameters_;
};

// Energy and invariant errors relative to the first node:
//   max_abs_dH = max_n |H_n - H_0|,  e_H = sum_n |H_0 - H_n| h_n  ((37) with H_* = H_0,
// the exact energy being the initial one), and max_n |I_n - I_0| per invariant.
template <class Scheme>
class energy_monitor {
 public:
  using state_type = Eigen::Matrix<double, Scheme::n_state, 1>;
  using invariants_type = std::array<double, Scheme::n_invariants>;

  explicit energy_monitor(const typename Scheme::parameters& parameters) : parameters_(parameters) {}

  void operator()(const state_type& z, double t) {
    const double H = Scheme::hamiltonian(parameters_, z.data());
    invariants_type I{};
    Scheme::invariants(parameters_, z.data(), I.data());
    if (nodes_ == 0) {
      H0_ = H;
      I0_ = I;
    } else {
      max_abs_dH_ = std::max(max_abs_dH_, std::fabs(H - H0_));
      e_H_ += std::fabs(H0_ - H) * (t - t_last_);
      for (std::size_t i = 0; i < I.size(); ++i) max_abs_dI_[i] = std::max(max_abs_dI_[i], std::fabs(I[i] - I0_[i]));
    }
    H_final_ = H;
    t_last_ = t;
    ++nodes_;
  }

  double H0() const { return H0_; }
  double H_final() const { return H_final_; }
  double max_abs_dH() const { return max_abs_dH_; }
  double e_H() const { return e_H_; }
  const invariants_type& max_abs_dI() const { return max_abs_dI_; }  // order of Scheme::invariant_names
  std::size_t nodes() const { return nodes_; }

 private:
  typename Scheme::parameters parameters_;
  double H0_ = NAN, H_final_ = NAN, max_abs_dH_ = 0.0, e_H_ = 0.0, t_last_ = 0.0;
  invariants_type I0_{}, max_abs_dI_{};
  std::size_t nodes_ = 0;
};

// One observer that calls several in turn (each held by reference).
template <class... Observers>
auto tee(Observers&... observers) {
  return [&observers...](const auto& z, double t) { (observers(z, t), ...); };
}

}  // namespace tfem
