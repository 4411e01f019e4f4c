// The main() of the program that `tfem run` compiles for one generated scheme:
// integrates from the model's initial state and writes trajectory.csv and summary.json
// (the output contract of spec/model-format.md).
#pragma once
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>  // isatty
#include <tfem/cg_stepper.hpp>
#include <tfem/integrate.hpp>
#include <tfem/observers.hpp>

namespace tfem {

namespace detail {
// A progress bar on stderr that appears only once a run has lasted more than a second.
// The clock is read every 1024 nodes, so short runs pay nothing; the bar is redrawn in
// place at most 5 times a second on a terminal, and written as a plain line every 10 s
// otherwise (a log file should not fill up with redraws).
class progress_bar {
 public:
  using clock = std::chrono::steady_clock;
  progress_bar(double t0, double t1, bool enabled)
      : t0_(t0), t1_(t1), enabled_(enabled), terminal_(isatty(fileno(stderr))), start_(clock::now()),
        last_draw_(start_) {}
  ~progress_bar() { finish(); }

  void operator()(double t) {
    if (!enabled_ || ++nodes_ % 1024 != 0) return;
    const auto now = clock::now();
    if (now - start_ < std::chrono::seconds(1)) return;
    if (shown_ && now - last_draw_ < (terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(10))) return;
    shown_ = true;
    last_draw_ = now;
    const double fraction = t1_ > t0_ ? (t - t0_) / (t1_ - t0_) : 1.0;
    const int filled = static_cast<int>(40 * fraction);
    std::fprintf(stderr, "%s[%.*s%*s] %3.0f%%  t = %-12.6g%s", terminal_ ? "\r" : "", filled,
                 "########################################", 40 - filled, "", 100 * fraction, t,
                 terminal_ ? "" : "\n");
  }
  void finish() {
    if (shown_ && terminal_) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  double t0_, t1_;
  bool enabled_, terminal_, shown_ = false;
  std::size_t nodes_ = 0;
  clock::time_point start_, last_draw_;
};
}  // namespace detail

template <class Scheme>
int run_main(int argc, char** argv) {
  double h = NAN, T = NAN, t0 = 0.0;
  std::string out = ".";
  newton_options options;
  bool quiet = false;

  CLI::App app{std::string("tfem runner: ") + Scheme::model_name + ", cG(" + std::to_string(Scheme::k) +
               "), " + Scheme::quadrature_name};
  app.add_option("--h", h, "time step")->required();
  app.add_option("--T", T, "end time")->required();
  app.add_option("--t0", t0, "start time")->capture_default_str();
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_option("--max-iterations", options.max_iterations, "Newton iterations per step")->capture_default_str();
  app.add_flag("--quiet", quiet, "no summary or progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  auto error = [](const std::string& message) {
    std::fprintf(stderr, "tfem: error: %s\n", message.c_str());
    return 2;
  };
  auto text = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return std::string(buffer);
  };
  if (!(std::isfinite(h) && h > 0)) return error("--h must be a positive finite number, got " + text(h));
  if (!std::isfinite(t0)) return error("--t0 must be finite, got " + text(t0));
  if (!(std::isfinite(T) && T >= 0)) return error("--T must be a finite number >= 0, got " + text(T));
  if (T < t0) return error("--T (end time) must not be before --t0");
  if (options.max_iterations < 1) return error("--max-iterations must be at least 1");

  try {
    namespace fs = std::filesystem;
    fs::create_directories(out);
    const std::string csv_path = (fs::path(out) / "trajectory.csv").string();
    const std::string json_path = (fs::path(out) / "summary.json").string();

    const typename Scheme::parameters parameters{};
    typename cg_stepper<Scheme>::state_type z;
    Scheme::initial_state(parameters, z.data());
    cg_stepper<Scheme> stepper(parameters, options);
    energy_monitor<Scheme> energy(parameters);
    integrate_result result;
    double wall_seconds = 0;
    {
      csv_writer<Scheme> csv(csv_path, parameters);
      detail::progress_bar progress(t0, T, !quiet);
      const auto start = std::chrono::steady_clock::now();
      result = integrate_const(stepper, z, t0, T, h, [&](const auto& state, double t) {
        csv(state, t);
        energy(state, t);
        progress(t);
      });
      wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress.finish();
      csv.flush();
      if (!csv.good()) return error("writing " + csv_path + " failed");
    }

    nlohmann::json summary = {
        {"model", Scheme::model_name}, {"k", Scheme::k}, {"quadrature", Scheme::quadrature_name},
        {"form", Scheme::form}, {"h", h}, {"T", T}, {"steps", result.steps},
        {"newton_iterations", result.newton_iterations}, {"H0", energy.H0()}, {"H_final", energy.H_final()},
        {"max_abs_dH", energy.max_abs_dH()}, {"e_H", energy.e_H()}};
    for (int i = 0; i < Scheme::n_invariants; ++i)
      summary[std::string("max_abs_d") + Scheme::invariant_names[i]] = energy.max_abs_dI()[i];
    summary["wall_seconds"] = wall_seconds;
    summary["status"] = result.message();
    std::ofstream json_file(json_path);
    json_file << summary.dump(2) << '\n';
    if (!json_file) return error("writing " + json_path + " failed");

    if (!quiet) {
      const double dH = energy.max_abs_dH(), H0 = std::fabs(energy.H0());
      std::printf("%s  cG(%d)  %s  (%s form)\n", Scheme::model_name, Scheme::k, Scheme::quadrature_name, Scheme::form);
      std::printf("  steps              %zu  (h = %g, t = %g .. %g)\n", result.steps, h, t0, T);
      std::printf("  Newton iterations  %zu  (%.2f per step)\n", result.newton_iterations,
                  result.steps ? double(result.newton_iterations) / double(result.steps) : 0.0);
      std::printf("  H0                 %.17g\n", energy.H0());
      if (H0 > dH)  // relative to H0 only when H0 is not itself at the level of the error
        std::printf("  max |H_n - H_0|    %.3e  (relative %.3e)\n", dH, dH / H0);
      else
        std::printf("  max |H_n - H_0|    %.3e  (relative: n/a, |H0| too small)\n", dH);
      std::printf("  wall time          %.3f s\n", wall_seconds);
      std::printf("  wrote              %s\n                     %s\n", csv_path.c_str(), json_path.c_str());
    }
    if (!result.ok()) return error(result.message());
    return 0;
  } catch (const std::exception& e) {
    return error(e.what());
  }
}

}  // namespace tfem
