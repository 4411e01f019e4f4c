// The prebuilt half of the program `tfem run` builds per scheme (scheme_runner.hpp):
// parses the runner's command line, builds the step sequence, runs the compiled scheme,
// and writes trajectory.csv and summary.json (the output contract of
// spec/model-format.md). Compiled once with tfem into the runner library, so a new scheme
// costs only the compile of its header and stepper loop (scheme_main.cpp).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>
#include <unistd.h>  // isatty

#include "ensemble.hpp"
#include "runner_text.hpp"
#include "scheme_runner.hpp"
#include "swept_value.hpp"

namespace tfem::runner {

namespace {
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

// Variable step sizes (--steps FILE, --random-steps HMIN:HMAX:SEED) become a vector of
// time nodes t_0 = t0 < t_1 < ... for integrate_times. The nodes are running sums with
// Neumaier compensation, so t_n is the correctly rounded t0 + h_1 + ... + h_n to within
// an ulp and does not drift over many steps. All errors are std::runtime_error with a
// one-line message.
constexpr std::size_t max_variable_steps = 100000000;  // 1e8 nodes = 800 MB

class node_builder {
 public:
  // `source` names the step sequence in the error message on too many steps.
  node_builder(double t0, std::string source) : sum_(t0), source_(std::move(source)) { nodes_.push_back(t0); }
  double time() const { return sum_ + compensation_; }
  // Appends t_n = t_{n-1} + h; false if t_n would not be larger than t_{n-1} (h below the
  // resolution of t).
  bool add(double h) {
    const double s = sum_ + h;
    compensation_ += std::fabs(sum_) >= std::fabs(h) ? (sum_ - s) + h : (h - s) + sum_;
    sum_ = s;
    return push(time());
  }
  bool push(double t) {
    if (!(t > nodes_.back())) return false;
    if (nodes_.size() > max_variable_steps) throw std::runtime_error(source_ + ": more than 1e8 steps");
    nodes_.push_back(t);
    return true;
  }
  std::vector<double>& nodes() { return nodes_; }

 private:
  double sum_, compensation_ = 0.0;
  std::string source_;
  std::vector<double> nodes_;
};

// --steps FILE: one step size per line; blank lines and lines starting with # are ignored.
inline std::vector<double> nodes_from_file(const std::string& path, double t0) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  node_builder builder(t0, path);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r\v\f");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r\v\f");
    const std::string token = line.substr(first, last - first + 1);
    const std::string where = path + ":" + std::to_string(number) + ": ";
    double h = NAN;
    if (!parse_double(token, h)) throw std::runtime_error(where + "not a number: '" + token + "'");
    if (!(std::isfinite(h) && h > 0))
      throw std::runtime_error(where + "a step size must be a positive finite number, got " + token);
    if (!builder.add(h))
      throw std::runtime_error(where + "step size " + token + " is below the resolution of t at t = " +
                               format_g(builder.nodes().back()));
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  if (builder.nodes().size() == 1) throw std::runtime_error(path + ": no step sizes in the file");
  return std::move(builder.nodes());
}

struct random_steps_spec {
  double h_min = NAN, h_max = NAN;
  std::uint64_t seed = 0;
};

// HMIN:HMAX:SEED with 0 < HMIN <= HMAX finite and SEED a decimal unsigned 64-bit integer.
inline random_steps_spec parse_random_steps(const std::string& text) {
  const std::string usage = "--random-steps: expected HMIN:HMAX:SEED (e.g. 0.01:0.1:42), got '" + text + "'";
  const auto a = text.find(':');
  const auto b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos || text.find(':', b + 1) != std::string::npos) throw std::runtime_error(usage);
  random_steps_spec spec;
  const std::string seed = text.substr(b + 1);
  if (!parse_double(text.substr(0, a), spec.h_min) || !parse_double(text.substr(a + 1, b - a - 1), spec.h_max) ||
      seed.empty())
    throw std::runtime_error(usage);
  const auto [end, ec] = std::from_chars(seed.data(), seed.data() + seed.size(), spec.seed);
  if (ec != std::errc() || end != seed.data() + seed.size())
    throw std::runtime_error("--random-steps: SEED must be an unsigned 64-bit integer, got '" + seed + "'");
  if (!(std::isfinite(spec.h_min) && spec.h_min > 0 && std::isfinite(spec.h_max) && spec.h_max > 0))
    throw std::runtime_error("--random-steps: HMIN and HMAX must be positive finite numbers, got '" + text + "'");
  if (!(spec.h_min <= spec.h_max))
    throw std::runtime_error("--random-steps: HMIN must not exceed HMAX, got '" + text + "'");
  return spec;
}

// Step sizes uniform in [HMIN, HMAX] from std::mt19937_64(SEED), mapped by hand (the
// output of std::uniform_real_distribution is not specified across standard libraries):
// the top 53 bits of a draw, divided by 2^53 - 1, give x in [0, 1], and
// h = HMIN + x (HMAX - HMIN), clamped to [HMIN, HMAX] against rounding. Steps are
// drawn until the next one would reach or pass T; that last one is shortened to end
// exactly on T.
inline double uniform_step(std::mt19937_64& engine, const random_steps_spec& spec) {
  const double x = static_cast<double>(engine() >> 11) / 9007199254740991.0;  // 2^53 - 1
  return std::clamp(spec.h_min + x * (spec.h_max - spec.h_min), spec.h_min, spec.h_max);
}

inline std::vector<double> random_nodes(const random_steps_spec& spec, double t0, double T) {
  if ((T - t0) / (0.5 * (spec.h_min + spec.h_max)) > double(max_variable_steps))
    throw std::runtime_error("--random-steps: more than 1e8 steps requested (T - t0 over the mean step)");
  std::mt19937_64 engine(spec.seed);
  node_builder builder(t0, "--random-steps");
  while (builder.nodes().back() < T) {
    const double h = uniform_step(engine, spec);
    const double t = builder.time();
    if (t + h >= T) {
      builder.push(T);
      break;
    }
    if (!builder.add(h))
      throw std::runtime_error("--random-steps: step size " + format_g(h) + " is below the resolution of t at t = " +
                               format_g(t));
    if (builder.nodes().back() >= T) {  // only by rounding of the compensated sum
      builder.nodes().back() = T;
      break;
    }
  }
  return std::move(builder.nodes());
}
}  // namespace

namespace {

// NAME=VALUE pairs from --set (one per option) or --initial (comma-separated, option
// repeatable), checked against the names the scheme knows; `what` names them in errors.
std::vector<std::pair<std::size_t, double>> parse_assignments(const std::vector<std::string>& items,
                                                              const std::vector<std::string>& names,
                                                              const std::string& option, const std::string& what) {
  std::vector<std::pair<std::size_t, double>> out;
  std::vector<bool> seen(names.size(), false);
  for (const auto& item : items) {
    std::size_t start = 0;
    while (start <= item.size()) {
      const auto comma = option == "--set" ? std::string::npos : item.find(',', start);
      const std::string part = item.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      start = comma == std::string::npos ? item.size() + 1 : comma + 1;
      const auto eq = part.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::runtime_error(option + ": expected NAME=VALUE, got '" + part + "'");
      const std::string name = part.substr(0, eq), value_text = part.substr(eq + 1);
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw std::runtime_error(option + ": '" + name + "' is not one of the model's " + what + " (" +
                                 join_names(names) + ")");
      double value = NAN;
      if (!parse_double(value_text, value) || !std::isfinite(value))
        throw std::runtime_error(option + " " + name + ": expected a finite number, got '" + value_text + "'");
      const auto index = static_cast<std::size_t>(it - names.begin());
      if (seen[index]) throw std::runtime_error(option + ": " + name + " is given twice");
      seen[index] = true;
      out.emplace_back(index, value);
    }
  }
  return out;
}

// trajectory.csv: header t,<state names>,H,<invariant names>; every `every`-th node and
// the last one, every number as %.17g (round-trips a double). Each row is complete before
// the next node, so a run that stops early leaves a valid file.
class csv_sink final : public node_sink {
 public:
  csv_sink(const std::string& path, const scheme_description& d, std::size_t every, progress_bar& progress)
      : file_(std::fopen(path.c_str(), "w")), every_(every), progress_(progress),
        n_state_(d.state_names.size()), n_invariants_(d.invariant_names.size()), last_(n_state_ + n_invariants_ + 2) {
    if (!file_) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
    std::fputs("t", file_.get());
    for (const auto& name : d.state_names) std::fprintf(file_.get(), ",%s", name.c_str());
    std::fputs(",H", file_.get());
    for (const auto& name : d.invariant_names) std::fprintf(file_.get(), ",%s", name.c_str());
    std::fputc('\n', file_.get());
  }

  // events.csv beside trajectory.csv (models with [events]): header event,t,<state names>,
  // one row per located event in time order, the state from the element polynomial.
  void open_events(const std::string& path, const scheme_description& d) {
    events_.reset(std::fopen(path.c_str(), "w"));
    if (!events_) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
    event_names_ = d.event_names;
    std::fputs("event,t", events_.get());
    for (const auto& name : d.state_names) std::fprintf(events_.get(), ",%s", name.c_str());
    std::fputc('\n', events_.get());
  }

  void event(int index, double t, const double* z) override {
    if (!events_) return;
    std::fprintf(events_.get(), "%s,%.17g", event_names_[std::size_t(index)].c_str(), t);
    for (std::size_t i = 0; i < n_state_; ++i) std::fprintf(events_.get(), ",%.17g", z[i]);
    std::fputc('\n', events_.get());
  }

  void operator()(double t, const double* z, double H, const double* invariants) override {
    progress_(t);
    last_[0] = t;
    std::copy(z, z + n_state_, last_.begin() + 1);
    last_[n_state_ + 1] = H;
    std::copy(invariants, invariants + n_invariants_, last_.begin() + std::ptrdiff_t(n_state_ + 2));
    pending_ = nodes_++ % every_ != 0;
    if (!pending_) write_last();
  }
  // Writes the last node if --every skipped it, and flushes; false if a write failed.
  bool finish() {
    if (pending_) write_last();
    pending_ = false;
    std::fflush(file_.get());
    if (events_) std::fflush(events_.get());
    return !std::ferror(file_.get()) && !(events_ && std::ferror(events_.get()));
  }
  std::size_t rows() const { return rows_; }

 private:
  void write_last() {
    std::fprintf(file_.get(), "%.17g", last_[0]);
    for (std::size_t i = 1; i < last_.size(); ++i) std::fprintf(file_.get(), ",%.17g", last_[i]);
    std::fputc('\n', file_.get());
    ++rows_;
  }
  struct closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, closer> file_, events_;
  std::vector<std::string> event_names_;
  std::size_t every_;
  progress_bar& progress_;
  std::size_t n_state_, n_invariants_;
  std::vector<double> last_;
  std::size_t nodes_ = 0, rows_ = 0;
  bool pending_ = false;
};

// A relative energy error above this is not a discretisation error worth keeping: the step
// is too large for the dynamics. It gets a warning (the run still converged: status ok).
constexpr double energy_warning_level = 1e-2;

// --scan NAME=FROM:TO:COUNT (swept_value.hpp).
swept_value parse_scan(const std::string& text, const scheme_description& d) {
  return parse_swept_value("--scan", text, d, "g=1:20:64");
}

// Receives the nodes of a scan run: only the progress is shown.
class no_output final : public node_sink {
 public:
  void operator()(double, const double*, double, const double*) override {}
};

// Runs every scan value with the same compiled stepper and writes DIR/scan.csv: the value,
// status, steps, H0, max |dH| (absolute and relative), each invariant's drift, the final
// H, Newton iterations per step and ns per step. A value whose run fails keeps its row
// (status says why, the numbers are where it stopped) and makes the exit status 2.
int run_scan(const scheme_runner& scheme, const scheme_description& d, const run_request& base, const swept_value& scan,
             const std::string& out, bool quiet) {
  namespace fs = std::filesystem;
  fs::create_directories(out);
  const std::string path = (fs::path(out) / "scan.csv").string();
  std::ofstream csv(path);
  if (!csv) throw std::runtime_error("cannot open " + path + " for writing");
  csv << scan.name << ",status,steps,H0,max_abs_dH,relative_max_abs_dH";
  for (const auto& n : d.invariant_names) csv << ",max_abs_d" << n;
  csv << ",H_final,newton_iterations_per_step,ns_per_step\n";
  std::size_t failed = 0;
  no_output sink;
  for (std::size_t i = 0; i < scan.values.size(); ++i) {
    run_request request = base;
    const double value = scan.values[i];
    if (scan.parameter) {
      request.parameters[scan.index] = value;
    } else {
      if (request.initial_state.empty()) request.initial_state = scheme.initial_state(request.parameters);
      request.initial_state[scan.index] = value;
    }
    const run_outcome o = scheme.run(request, sink);
    const auto& r = o.result;
    if (!r.ok()) ++failed;
    const double H0 = std::fabs(o.H0);
    char line[512];
    std::snprintf(line, sizeof line, "%.17g,\"%s\",%zu,%.17g,%.17g,", value, r.message().c_str(), r.steps, o.H0,
                  o.max_abs_dH);
    csv << line;
    if (H0 >= tiny_energy) csv << format_g(o.max_abs_dH / H0);
    for (double dI : o.max_abs_dI) csv << "," << format_g(dI);
    const double per = r.steps ? 1.0 / double(r.steps) : 0.0;
    csv << "," << format_g(o.H_final) << "," << format_g(double(r.newton_iterations) * per) << ","
        << (r.steps ? format_g(1e9 * o.wall_seconds / double(r.steps)) : std::string()) << "\n";
    if (!quiet) std::fprintf(stderr, "\rtfem: scan %s: %zu of %zu", scan.name.c_str(), i + 1, scan.values.size());
  }
  if (!quiet) std::fputc('\n', stderr);
  csv.flush();
  if (!csv) throw std::runtime_error("writing " + path + " failed");
  if (!quiet)
    std::printf("%s  cG(%d)  %s: scan of %s over %zu values, %zu failed\n  wrote              %s\n", d.model_name.c_str(),
                d.k, d.quadrature_name.c_str(), scan.name.c_str(), scan.values.size(), failed, path.c_str());
  if (failed > 0) {
    std::fprintf(stderr, "tfem: error: --scan: %zu of %zu runs failed (their rows in %s say why)\n", failed,
                 scan.values.size(), path.c_str());
    return 2;
  }
  return 0;
}

// An ensemble's options for its journal: the command line without the program's path and
// without what cannot change a row (the threads, ranks, output folder, --quiet, --resume), so
// that the same ensemble resumed with other threads, with or without MPI, is still the same.
std::string ensemble_options(int argc, char** argv) {
  std::string options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" || a == "--out" || a == "--scheme-id") {  // the scheme is a line of its own
      ++i;
      continue;
    }
    if (a == "--quiet" || a == "--resume" || a == "--mpi" || a.rfind("--threads=", 0) == 0 || a.rfind("--out=", 0) == 0)
      continue;
    options += (options.empty() ? "" : " ") + a;
  }
  return options;
}

}  // namespace

int main(int argc, char** argv, const scheme_runner& scheme) {
  scheme_description d = scheme.describe();
  double h = NAN, T = NAN, t0 = 0.0;
  std::string out = ".";
  newton_options options;
  bool quiet = false;
  std::string steps_file, random_steps;
  std::vector<std::string> sets, initials;
  std::size_t every = 1;

  CLI::App app{"tfem runner: " + d.model_name + ", cG(" + std::to_string(d.k) + "), " + d.quadrature_name};
  auto* h_option = app.add_option("--h", h, "time step (required unless --steps or --random-steps)");
  auto* T_option = app.add_option("--T", T, "end time (required, except with --steps)");
  auto* steps_option =
      app.add_option("--steps", steps_file, "file of step sizes, one per line (# comments); T = t0 + their sum");
  auto* random_option = app.add_option("--random-steps", random_steps,
                                       "HMIN:HMAX:SEED: steps uniform in [HMIN, HMAX] (mt19937_64), the last one "
                                       "shortened to end on T");
  app.add_option("--t0", t0, "start time")->capture_default_str();
  app.add_option("--out", out, "output directory")->capture_default_str();
  app.add_option("--max-iterations", options.max_iterations, "Newton iterations per step")->capture_default_str();
  std::string iteration_name = "auto";
  app.add_option("--iteration", iteration_name,
                 "fixed-point, simplified-newton, newton or auto (fixed point while it contracts fast, then "
                 "simplified Newton, then Newton, per step)")
      ->capture_default_str();
  app.add_option("--max-sweeps", options.max_sweeps, "fixed-point sweeps per step")->capture_default_str();
  integrate_options retry;
  app.add_option("--retry-halvings", retry.max_halvings,
                 "retry a failed element as two halves, up to N times nested (default 0: a failure is an error)")
      ->capture_default_str();
  std::string tol_text;
  double h_min_limit = NAN, h_max_limit = NAN;
  auto* tol_option = app.add_option("--tol", tol_text,
                                    "RTOL[:ATOL]: step size control from the first step --h (ATOL default RTOL)");
  auto* h_min_option = app.add_option("--h-min", h_min_limit, "with --tol: the smallest step allowed");
  auto* h_max_option = app.add_option("--h-max", h_max_limit, "with --tol: the largest step allowed");
  std::string step_control_name = "fixed";
  auto* step_control_option = app.add_option(
      "--step-control", step_control_name,
      "fixed, standard (with --tol) or reversible (steps follow the model's [step_control] time_scale, first step --h)");
  app.add_option("--set", sets, "NAME=VALUE: a parameter of the model (repeatable; default: the model file's)");
  app.add_option("--initial", initials,
                 "NAME=VALUE[,NAME=VALUE...]: initial values of state variables (default: the model's [initial])");
  std::string grid_text, samples_path;
  app.add_option("--grid", grid_text,
                 "NAME=FROM:TO:COUNT[,NAME=FROM:TO:COUNT...]: an ensemble of every combination of these "
                 "parameters and initial values; one row per member in DIR/ensemble.csv (no trajectory)");
  app.add_option("--samples", samples_path,
                 "FILE.csv: an ensemble of one member per row (a header row of parameter and state names)");
  bool ensemble_events = false;
  auto* events_option =
      app.add_flag("--events", ensemble_events, "with --grid or --samples: every member's [events] in DIR/events.csv");
  unsigned threads = 0;
  auto* threads_option =
      app.add_option("--threads", threads, "with --grid or --samples: threads (default 0: all cores)");
  double lyapunov_tau = NAN, lyapunov_d0 = 1e-8;
  auto* tau_option = app.add_option("--lyapunov-tau", lyapunov_tau,
                                    "with --grid or --samples: segment length of the Lyapunov indicator (default "
                                    "100 h; 0: none)");
  auto* d0_option = app.add_option("--lyapunov-d0", lyapunov_d0, "with --grid or --samples: the neighbour's distance")
                        ->capture_default_str();
  bool resume = false, mpi = false;
  auto* resume_option = app.add_flag(
      "--resume", resume, "with --grid or --samples: run only the members DIR/ensemble.journal does not hold");
  auto* mpi_option = app.add_flag("--mpi", mpi, "with --grid or --samples: one rank of an MPI job (runner built with MPI)");
  std::string scheme_identity;
  // tfem says what identifies the compiled scheme (its code, not the runner's MPI or not),
  // for the journal of an ensemble.
  app.add_option("--scheme-id", scheme_identity, "")->group("");
  std::string scan_text;
  app.add_option("--scan", scan_text,
                 "NAME=FROM:TO:COUNT: run COUNT equally spaced values of a parameter or an initial value with "
                 "this one compiled stepper; one row per value in DIR/scan.csv (no trajectory)");
  app.add_option("--every", every, "write every N-th time node to trajectory.csv (the last one always)")
      ->capture_default_str();
  double dt_out = 0.0;
  auto* dt_option = app.add_option("--dt-out", dt_out,
                                   "write the state at t0, t0 + DT, ... (from each element's polynomial, no extra "
                                   "steps) and at the last node, instead of every node");
  app.add_flag("--quiet", quiet, "no summary or progress output");
  bool no_refinement = false;
  app.add_flag("--no-refinement", no_refinement,
               "(26) and (47) only: skip the long-double refinement of each step (faster; energy then "
               "random-walks at the residual's rounding)");
  // tfem compiles schemes that differ only in their quadrature's name (gauss:1, midpoint)
  // once, and says here which one this run is.
  app.add_option("--quadrature-name", d.quadrature_name, "the name of the quadrature, for the output")->group("");
  bool from_file = false, from_random = false;
  try {
    app.parse(argc, argv);
    from_file = steps_option->count() > 0;
    from_random = random_option->count() > 0;
    // Without --steps or --random-steps, --h and --T are required.
    if (!from_file && !from_random) {
      if (h_option->count() == 0) throw CLI::RequiredError("--h");
      if (T_option->count() == 0) throw CLI::RequiredError("--T");
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  auto error = [](const std::string& message) {
    std::fprintf(stderr, "tfem: error: %s\n", message.c_str());
    return 2;
  };
  const bool variable = from_file || from_random;
  if (from_file && from_random) return error("--steps and --random-steps are mutually exclusive");
  if (variable && h_option->count() > 0)
    return error(std::string("--h is not allowed with ") + (from_file ? "--steps" : "--random-steps"));
  if (from_file && T_option->count() > 0)
    return error("--T is not allowed with --steps: the end time is --t0 plus the sum of the step sizes");
  if (from_random && T_option->count() == 0) return error("--random-steps requires --T");
  if (!variable && !(std::isfinite(h) && h > 0)) return error("--h must be a positive finite number, got " + text_g(h));
  if (!std::isfinite(t0)) return error("--t0 must be finite, got " + text_g(t0));
  if (!from_file) {
    if (!(std::isfinite(T) && T >= 0)) return error("--T must be a finite number >= 0, got " + text_g(T));
    if (T < t0) return error("--T (end time) must not be before --t0");
  }
  if (options.max_iterations < 1) return error("--max-iterations must be at least 1");
  if (options.max_sweeps < 1) return error("--max-sweeps must be at least 1");
  if (every < 1) return error("--every must be at least 1");
  if (dt_option->count() > 0 && !(std::isfinite(dt_out) && dt_out > 0))
    return error("--dt-out must be a positive finite number, got " + text_g(dt_out));
  if (dt_option->count() > 0 && every != 1) return error("--dt-out and --every are mutually exclusive");
  if (!parse_iteration(iteration_name.c_str(), options.iteration))
    return error("--iteration: expected fixed-point, simplified-newton, newton or auto, got '" + iteration_name + "'");
  if (!scheme.supports(options.iteration))
    return error(std::string("--iteration ") + iteration_name +
                 ": not available in this stepper (its header was generated without what it needs; "
                 "regenerate with --iteration " + iteration_name + " or auto)");
  if (retry.max_halvings < 0 || retry.max_halvings > 30) return error("--retry-halvings must be between 0 and 30");
  const bool adaptive = tol_option->count() > 0;
  const bool reversible = step_control_name == "reversible";
  if (step_control_option->count() > 0) {
    if (step_control_name != "fixed" && step_control_name != "standard" && !reversible)
      return error("--step-control: expected fixed, standard or reversible, got '" + step_control_name + "'");
    if (step_control_name == "fixed" && adaptive) return error("--step-control fixed contradicts --tol");
    if (step_control_name == "standard" && !adaptive)
      return error("--step-control standard needs --tol RTOL[:ATOL] (the error tolerance it controls)");
  }
  if (reversible) {
    if (adaptive)
      return error("--tol is not allowed with --step-control reversible: the steps follow the model's time scale, "
                   "and --h (the first step) sets their size");
    if (variable)
      return error(std::string("--step-control reversible is not allowed with ") +
                   (from_file ? "--steps" : "--random-steps"));
    if (retry.max_halvings != 0)
      return error("--retry-halvings is not allowed with --step-control reversible: a retried step would break "
                   "its time symmetry");
    if (h_max_option->count())
      return error("--h-max is not allowed with --step-control reversible: a clipped step would break its time "
                   "symmetry");
    if (!d.has_time_scale)
      return error("--step-control reversible: model '" + d.model_name +
                   "' has no [step_control] time_scale (the time scale sigma(q, p) > 0 the steps follow, "
                   "docs/model-format.md)");
  }
  step_tolerances tolerances;
  step_size_control control;
  if (adaptive) {
    const auto colon = tol_text.find(':');
    const std::string rtol_text = tol_text.substr(0, colon);
    const std::string atol_text = colon == std::string::npos ? rtol_text : tol_text.substr(colon + 1);
    if (!parse_double(rtol_text, tolerances.rtol) || !parse_double(atol_text, tolerances.atol) ||
        !(std::isfinite(tolerances.rtol) && std::isfinite(tolerances.atol)) || tolerances.rtol < 0 ||
        tolerances.atol < 0 || (tolerances.rtol == 0 && tolerances.atol == 0))
      return error("--tol: expected RTOL or RTOL:ATOL, numbers >= 0 and not both 0, got '" + tol_text + "'");
    if (variable) return error(std::string("--tol is not allowed with ") + (from_file ? "--steps" : "--random-steps"));
    if (retry.max_halvings != 0)
      return error("--retry-halvings is not allowed with --tol: the step size control retries failed steps itself");
  } else if (h_max_option->count() > 0 || (h_min_option->count() > 0 && !reversible)) {
    return error(std::string(h_min_option->count() ? "--h-min" : "--h-max") + " needs --tol (step size control)");
  }
  if (h_min_option->count()) {
    if (!(std::isfinite(h_min_limit) && h_min_limit > 0))
      return error("--h-min must be a positive finite number, got " + text_g(h_min_limit));
    control.h_min = h_min_limit;
  }
  if (h_max_option->count()) {
    if (!(h_max_limit > 0)) return error("--h-max must be a positive number, got " + text_g(h_max_limit));
    control.h_max = h_max_limit;
  }
  if (control.h_min > control.h_max) return error("--h-min must not exceed --h-max");

  run_request request;
  try {
    request.parameters = d.parameter_defaults;
    for (const auto& [i, v] : parse_assignments(sets, d.parameter_names, "--set", "parameters")) request.parameters[i] = v;
    if (!initials.empty()) {
      request.initial_state = scheme.initial_state(request.parameters);
      for (const auto& [i, v] : parse_assignments(initials, d.state_names, "--initial", "state variables"))
        request.initial_state[i] = v;
    }
  } catch (const std::exception& e) {
    return error(e.what());
  }

  // The step sequence: nodes t_0 .. t_N for integrate_times with --steps / --random-steps,
  // else uniform steps h (integrate_const). h_min and h_max are the step sizes actually
  // passed to the stepper; with variable steps, the reported h is the mean (T - t0) / N.
  std::vector<double> nodes;
  double h_min = h, h_max = h;
  std::string last_step_rule;  // uniform steps whose count is not (T - t0) / h: how the last one ends
  const char* steps_source = from_file ? "file" : from_random ? "random" : adaptive ? "adaptive" : reversible ? "reversible" : "uniform";
  try {
    if (adaptive || reversible) {
      // Known after the run: the extremes of the accepted steps.
    } else if (variable) {
      nodes = from_file ? nodes_from_file(steps_file, t0) : random_nodes(parse_random_steps(random_steps), t0, T);
      if (from_file) T = nodes.back();
      const std::size_t n = nodes.size() - 1;
      h = n > 0 ? (T - t0) / double(n) : NAN;
      h_min = n > 0 ? INFINITY : NAN;
      h_max = n > 0 ? 0.0 : NAN;
      for (std::size_t i = 0; i < n; ++i) {
        h_min = std::min(h_min, nodes[i + 1] - nodes[i]);
        h_max = std::max(h_max, nodes[i + 1] - nodes[i]);
      }
    } else {
      // The same step count and last step as integrate_const.
      const double ratio = (T - t0) / h;
      if (ratio > 0.0) {
        const double nearest = std::round(ratio);
        const bool whole = std::fabs(ratio - nearest) <= 1e-9 * std::fmax(1.0, ratio);
        const auto uniform = static_cast<std::size_t>(whole ? nearest : std::floor(ratio));
        const std::size_t n = whole ? uniform : uniform + 1;
        const double last = T - (t0 + double(n - 1) * h);
        h_min = n > 1 ? std::min(h, last) : last;
        h_max = n > 1 ? std::max(h, last) : last;
        if (!whole)
          last_step_rule = "T - t0 is not a multiple of h: the last step is shortened to " + text_g(last) +
                           " to end on T";
      }
    }
  } catch (const std::exception& e) {
    return error(e.what());
  }
  request.t0 = t0;
  request.T = T;
  request.h = h;
  request.nodes = variable ? &nodes : nullptr;
  request.options = options;
  request.retry = retry;
  request.adaptive = adaptive;
  request.reversible = reversible;
  request.tolerances = tolerances;
  request.control = control;
  request.extended_refinement = !no_refinement;
  request.dt_out = dt_out;

  if (grid_text.empty() && samples_path.empty() &&
      threads_option->count() + tau_option->count() + d0_option->count() + events_option->count() +
          resume_option->count() + mpi_option->count())
    return error("--threads, --lyapunov-tau, --lyapunov-d0, --events, --resume and --mpi need an ensemble (--grid or "
                 "--samples)");
  if (!grid_text.empty() || !samples_path.empty()) {
    if (!grid_text.empty() && !samples_path.empty()) return error("--grid and --samples are mutually exclusive");
    if (!scan_text.empty()) return error("--scan is not allowed with --grid or --samples");
    if (variable)
      return error(std::string(from_file ? "--steps" : "--random-steps") + " is not allowed with --grid or --samples");
    if (dt_option->count() > 0 || every != 1)
      return error("--dt-out and --every are not allowed with --grid or --samples (an ensemble writes no trajectory)");
    ensemble_settings settings;
    settings.grid = grid_text;
    settings.samples = samples_path;
    settings.threads = threads;
    settings.events = ensemble_events;
    settings.lyapunov.tau = tau_option->count() ? lyapunov_tau : 100.0 * h;
    settings.lyapunov.d0 = lyapunov_d0;
    if (!(std::isfinite(settings.lyapunov.tau) && settings.lyapunov.tau >= 0))
      return error("--lyapunov-tau must be a finite number >= 0, got " + text_g(settings.lyapunov.tau));
    if (!(std::isfinite(lyapunov_d0) && lyapunov_d0 > 0))
      return error("--lyapunov-d0 must be a positive finite number, got " + text_g(lyapunov_d0));
    settings.out = out;
    settings.quiet = quiet;
    settings.resume = resume;
    settings.mpi = mpi;
    settings.scheme_identity =
        scheme_identity.empty() ? d.model_name + " cG(" + std::to_string(d.k) + ") " + d.quadrature_name : scheme_identity;
    settings.options = ensemble_options(argc, argv);
    try {
      settings.initial = parse_assignments(initials, d.state_names, "--initial", "state variables");
      request.initial_state.clear();  // each member's own, from its parameters
      return run_ensemble(scheme, d, request, settings);
    } catch (const std::exception& e) {
      return error(e.what());
    }
  }

  if (!scan_text.empty()) {
    try {
      return run_scan(scheme, d, request, parse_scan(scan_text, d), out, quiet);
    } catch (const std::exception& e) {
      return error(e.what());
    }
  }

  try {
    namespace fs = std::filesystem;
    fs::create_directories(out);
    const std::string csv_path = (fs::path(out) / "trajectory.csv").string();
    const std::string json_path = (fs::path(out) / "summary.json").string();
    const std::string events_path = (fs::path(out) / "events.csv").string();
    // A stale events.csv from an earlier run of another model would look like this run's.
    if (d.event_names.empty()) fs::remove(events_path);

    run_outcome outcome;
    std::size_t rows = 0;
    {
      progress_bar progress(t0, T, !quiet);
      csv_sink csv(csv_path, d, every, progress);
      if (!d.event_names.empty()) csv.open_events(events_path, d);
      outcome = scheme.run(request, csv);
      progress.finish();
      if (!csv.finish()) return error("writing " + csv_path + " failed");
      rows = csv.rows();
    }
    const integrate_result& result = outcome.result;
    if (adaptive || reversible) {
      h_min = result.h_min_used;
      h_max = result.h_max_used;
    }
    const double dH = outcome.max_abs_dH, H0 = std::fabs(outcome.H0);
    const bool relative = H0 >= tiny_energy;
    std::vector<std::string> warnings;
    // Only for a run that succeeded: a failed one says why, and its energy on the way to the
    // failure is no news.
    if (result.ok() && (!std::isfinite(dH) || (relative && dH / H0 > energy_warning_level))) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "relative energy error %.3g (max |H_n - H_0| / |H_0|): the step is too large for the "
                    "dynamics; try a smaller --h",
                    dH / H0);
      warnings.emplace_back(text);
    }
    const double ns_per_step = result.steps ? 1e9 * outcome.wall_seconds / double(result.steps) : NAN;

    nlohmann::json summary = {
        {"model", d.model_name}, {"k", d.k}, {"quadrature", d.quadrature_name},
        {"form", d.form}, {"h", h}, {"T", T}, {"t0", t0}, {"steps", result.steps},
        {"newton_iterations", result.newton_iterations}, {"H0", outcome.H0}, {"H_final", outcome.H_final},
        {"max_abs_dH", dH}, {"e_H", outcome.e_H}};
    summary["relative_max_abs_dH"] = relative ? nlohmann::json(dH / H0) : nlohmann::json(nullptr);
    for (std::size_t i = 0; i < d.invariant_names.size(); ++i)
      summary["max_abs_d" + d.invariant_names[i]] = outcome.max_abs_dI[i];
    summary["iteration"] = to_string(options.iteration);
    summary["steps_fixed_point"] = result.steps_by_kind[static_cast<int>(iteration_kind::fixed_point)];
    summary["steps_simplified_newton"] = result.steps_by_kind[static_cast<int>(iteration_kind::simplified_newton)];
    summary["steps_newton"] = result.steps_by_kind[static_cast<int>(iteration_kind::newton)];
    summary["fixed_point_sweeps"] = result.fixed_point_sweeps;
    summary["jacobians"] = result.jacobians;
    summary["extended_refinement"] = d.supports_extended_refinement && !no_refinement;
    summary["h_min"] = h_min;
    summary["h_max"] = h_max;
    summary["steps_source"] = steps_source;
    summary["last_step"] = adaptive || reversible
                               ? "step size control; a step that would pass T is shortened to end on T"
                           : last_step_rule.empty() ? "every step is h"
                                                    : last_step_rule;
    summary["step_halvings"] = result.halvings;
    summary["step_control"] = adaptive ? "adaptive" : reversible ? "reversible" : "fixed";
    if (reversible) summary["h_first"] = h;
    if (adaptive) {
      summary["rtol"] = tolerances.rtol;
      summary["atol"] = tolerances.atol;
      summary["h_first"] = h;
      summary["steps_accepted"] = result.steps;
      summary["steps_rejected"] = result.rejected;
    }
    nlohmann::json parameters = nlohmann::json::object(), initial = nlohmann::json::object();
    for (std::size_t i = 0; i < d.parameter_names.size(); ++i) parameters[d.parameter_names[i]] = request.parameters[i];
    for (std::size_t i = 0; i < d.state_names.size(); ++i) initial[d.state_names[i]] = outcome.initial_state[i];
    summary["parameters"] = parameters;
    summary["initial_state"] = initial;
    summary["output_every"] = every;
    summary["output_dt"] = dt_out > 0 ? nlohmann::json(dt_out) : nlohmann::json(nullptr);
    summary["output_rows"] = rows;
    summary["wall_seconds"] = outcome.wall_seconds;
    summary["ns_per_step"] = std::isfinite(ns_per_step) ? nlohmann::json(ns_per_step) : nlohmann::json(nullptr);
    if (!d.event_names.empty()) {
      nlohmann::json counts = nlohmann::json::object();
      for (std::size_t i = 0; i < d.event_names.size(); ++i) counts[d.event_names[i]] = outcome.event_counts[i];
      summary["events"] = counts;
      summary["stopped_by_event"] = outcome.stopped_by_event >= 0
                                        ? nlohmann::json(d.event_names[std::size_t(outcome.stopped_by_event)])
                                        : nlohmann::json(nullptr);
    }
    summary["t_end"] = outcome.t_end;
    summary["warnings"] = warnings;
    summary["status"] = result.message();
    std::ofstream json_file(json_path);
    json_file << summary.dump(2) << '\n';
    if (!json_file) return error("writing " + json_path + " failed");

    for (const auto& w : warnings) std::fprintf(stderr, "tfem: warning: %s\n", w.c_str());
    if (!quiet) {
      std::printf("%s  cG(%d)  %s  (%s form)\n", d.model_name.c_str(), d.k, d.quadrature_name.c_str(), d.form.c_str());
      if (adaptive)
        std::printf("  steps              %zu accepted, %zu rejected  (tol %g:%g: h = %g .. %g, t = %g .. %g)\n",
                    result.steps, result.rejected, tolerances.rtol, tolerances.atol, h_min, h_max, t0, T);
      else if (reversible)
        std::printf("  steps              %zu  (reversible control from h = %g: h = %g .. %g, t = %g .. %g)\n",
                    result.steps, h, h_min, h_max, t0, T);
      else if (variable)
        std::printf("  steps              %zu  (%s: h = %g .. %g, mean %g, t = %g .. %g)\n", result.steps,
                    from_file ? steps_file.c_str() : "random", h_min, h_max, h, t0, T);
      else
        std::printf("  steps              %zu  (h = %g, t = %g .. %g)\n", result.steps, h, t0, T);
      if (!last_step_rule.empty()) std::printf("  last step          %s\n", last_step_rule.c_str());
      const double per = result.steps ? 1.0 / double(result.steps) : 0.0;
      std::printf("  iteration          %s: fixed point %zu, simplified Newton %zu, Newton %zu steps\n",
                  to_string(options.iteration),
                  result.steps_by_kind[static_cast<int>(iteration_kind::fixed_point)],
                  result.steps_by_kind[static_cast<int>(iteration_kind::simplified_newton)],
                  result.steps_by_kind[static_cast<int>(iteration_kind::newton)]);
      std::printf("  per step           %.2f fixed-point sweeps, %.2f linear solves, %.2f Jacobians\n",
                  double(result.fixed_point_sweeps) * per, double(result.newton_iterations) * per,
                  double(result.jacobians) * per);
      std::printf("  H0                 %.17g\n", outcome.H0);
      if (relative)
        std::printf("  max |H_n - H_0|    %.3e  (relative %.3e)\n", dH, dH / H0);
      else
        std::printf("  max |H_n - H_0|    %.3e  (relative: n/a, |H0| < 1e-12)\n", dH);
      for (std::size_t i = 0; i < d.invariant_names.size(); ++i)
        std::printf("  max |%s_n - %s_0|%*s%.3e\n", d.invariant_names[i].c_str(), d.invariant_names[i].c_str(),
                    int(std::max<long>(1, 6 - 2 * long(d.invariant_names[i].size()))), "", outcome.max_abs_dI[i]);
      if (!d.event_names.empty()) {
        std::string counts;
        for (std::size_t i = 0; i < d.event_names.size(); ++i)
          counts += (i ? ", " : "") + d.event_names[i] + " " + std::to_string(outcome.event_counts[i]);
        std::printf("  events             %s%s\n", counts.c_str(),
                    outcome.stopped_by_event >= 0 ? "  (stopped by a terminal event)" : "");
        if (outcome.stopped_by_event >= 0)
          std::printf("  stopped            at t = %.17g by %s\n", outcome.t_end,
                      d.event_names[std::size_t(outcome.stopped_by_event)].c_str());
      }
      std::printf("  wall time          %.3f s (%.0f ns per step, output included)\n", outcome.wall_seconds,
                  std::isfinite(ns_per_step) ? ns_per_step : 0.0);
      std::printf("  wrote              %s (%zu rows)\n                     %s\n", csv_path.c_str(), rows,
                  json_path.c_str());
      if (!d.event_names.empty()) std::printf("                     %s\n", events_path.c_str());
    }
    if (!result.ok()) return error(result.message());
    return 0;
  } catch (const std::exception& e) {
    return error(e.what());
  }
}

}  // namespace tfem::runner
