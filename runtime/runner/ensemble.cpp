// Running an ensemble on all local cores and writing ensemble.csv (ensemble.hpp).
#include "ensemble.hpp"

#include <unistd.h>  // isatty

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "ensemble_members.hpp"
#include "runner_text.hpp"

namespace tfem::runner {

namespace {

struct located_event {
  int index;  // in event_names
  double t;
  std::vector<double> z;  // from the element polynomial (tfem/events.hpp)
};

struct member_result {
  std::string status = "ok";  // else "failed: " and the reason
  bool ran = false;           // the reference run happened: outcome and final_state are its
  run_outcome outcome;
  std::vector<double> final_state;
  double ftli = NAN;
  std::vector<located_event> events;  // with ensemble_settings::events
};

// The reference run's sink: the recorder's nodes, and the located events when asked for.
class member_sink final : public node_sink {
 public:
  member_sink(reference_recorder& recorder, std::vector<located_event>* events, std::size_t n_state)
      : recorder_(recorder), events_(events), n_state_(n_state) {}
  void operator()(double t, const double* z, double H, const double* invariants) override {
    recorder_(t, z, H, invariants);
  }
  void event(int index, double t, const double* z) override {
    if (events_) events_->push_back({index, t, std::vector<double>(z, z + n_state_)});
  }

 private:
  reference_recorder& recorder_;
  std::vector<located_event>* events_;
  std::size_t n_state_;
};

// One member: the base request with the member's parameters, the model's [initial] at
// them, --initial, then the member's own initial values; the reference run, then the
// Lyapunov neighbours. Never throws: whatever goes wrong is the member's status.
member_result run_member(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                         const ensemble_members& members, std::size_t m, const ensemble_settings& settings) {
  member_result r;
  try {
    run_request request = base;
    for (std::size_t c = 0; c < members.columns.size(); ++c)
      if (members.columns[c].parameter) request.parameters[members.columns[c].index] = members.value(m, c);
    for (std::size_t i = 0; i < request.parameters.size(); ++i)
      if (!std::isfinite(request.parameters[i])) {
        r.status = "failed: parameter " + d.parameter_names[i] + " = " + text_g(request.parameters[i]) +
                   " is not finite";
        return r;
      }
    request.initial_state = scheme.initial_state(request.parameters);
    for (const auto& [i, v] : settings.initial) request.initial_state[i] = v;
    for (std::size_t c = 0; c < members.columns.size(); ++c)
      if (!members.columns[c].parameter) request.initial_state[members.columns[c].index] = members.value(m, c);
    for (std::size_t i = 0; i < request.initial_state.size(); ++i)
      if (!std::isfinite(request.initial_state[i])) {
        r.status = "failed: initial value " + d.state_names[i] + " = " + text_g(request.initial_state[i]) +
                   " is not finite";
        return r;
      }
    reference_recorder recorder(request.t0, settings.lyapunov.tau, !uniform_steps(request), d.state_names.size());
    member_sink sink(recorder, settings.events ? &r.events : nullptr, d.state_names.size());
    r.outcome = scheme.run(request, sink);
    r.ran = true;
    r.final_state = recorder.last_state();
    if (!r.outcome.result.ok()) {
      r.status = "failed: " + r.outcome.result.message();
      return r;
    }
    if (settings.lyapunov.tau > 0) {
      const lyapunov_result l = finite_time_lyapunov(scheme, request, r.outcome, recorder, settings.lyapunov);
      if (!l.failure.empty()) r.status = "failed: " + l.failure;
      r.ftli = l.ftli;
    }
  } catch (const std::exception& e) {
    r.status = std::string("failed: ") + e.what();
  } catch (...) {
    r.status = "failed: an unknown exception";
  }
  return r;
}

// A CSV field in double quotes, inner quotes doubled (RFC 4180).
std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (char ch : text) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

struct file_closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// ensemble.csv: one row per member in member order, whatever the thread count; every
// number %.17g; the cells of what a member did not compute are empty.
void write_csv(const std::string& path, const scheme_description& d, const ensemble_members& members,
               const std::vector<member_result>& results) {
  std::unique_ptr<std::FILE, file_closer> file(std::fopen(path.c_str(), "w"));
  if (!file) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
  std::FILE* f = file.get();
  std::fputs("member", f);
  for (const auto& c : members.columns) std::fprintf(f, ",%s", c.name.c_str());
  std::fputs(",status,steps,t_end,newton_iterations", f);
  for (const auto& n : d.state_names) std::fprintf(f, ",%s_final", n.c_str());
  std::fputs(",H0,H_final,max_abs_dH,relative_max_abs_dH", f);
  for (const auto& n : d.invariant_names) std::fprintf(f, ",max_abs_d%s", n.c_str());
  for (const auto& n : d.event_names) std::fprintf(f, ",%s_events", n.c_str());
  std::fputs(",ftli\n", f);
  auto number = [f](double x) { std::fprintf(f, ",%.17g", x); };
  for (std::size_t m = 0; m < results.size(); ++m) {
    const member_result& r = results[m];
    std::fprintf(f, "%zu", m + 1);
    for (std::size_t c = 0; c < members.columns.size(); ++c) number(members.value(m, c));
    std::fprintf(f, ",%s", quoted(r.status).c_str());
    const std::size_t empty_cells = 3 + d.state_names.size() + 4 + d.invariant_names.size() + d.event_names.size();
    if (!r.ran) {
      for (std::size_t i = 0; i < empty_cells; ++i) std::fputc(',', f);
    } else {
      const run_outcome& o = r.outcome;
      std::fprintf(f, ",%zu", o.result.steps);
      number(o.t_end);
      std::fprintf(f, ",%zu", o.result.newton_iterations);
      for (double z : r.final_state) number(z);
      number(o.H0);
      number(o.H_final);
      number(o.max_abs_dH);
      if (std::fabs(o.H0) >= tiny_energy)
        number(o.max_abs_dH / std::fabs(o.H0));
      else
        std::fputc(',', f);
      for (double dI : o.max_abs_dI) number(dI);
      for (std::size_t count : o.event_counts) std::fprintf(f, ",%zu", count);
    }
    if (std::isfinite(r.ftli))
      number(r.ftli);
    else
      std::fputc(',', f);
    std::fputc('\n', f);
  }
  if (std::fflush(f) != 0 || std::ferror(f)) throw std::runtime_error("writing " + path + " failed");
}

// events.csv: header member,<inputs>,event,t,<state names>; each member's events in time
// order, the members in member order.
void write_events_csv(const std::string& path, const scheme_description& d, const ensemble_members& members,
                      const std::vector<member_result>& results) {
  std::unique_ptr<std::FILE, file_closer> file(std::fopen(path.c_str(), "w"));
  if (!file) throw std::runtime_error("cannot open " + path + " for writing: " + std::strerror(errno));
  std::FILE* f = file.get();
  std::fputs("member", f);
  for (const auto& c : members.columns) std::fprintf(f, ",%s", c.name.c_str());
  std::fputs(",event,t", f);
  for (const auto& n : d.state_names) std::fprintf(f, ",%s", n.c_str());
  std::fputc('\n', f);
  for (std::size_t m = 0; m < results.size(); ++m)
    for (const auto& e : results[m].events) {
      std::fprintf(f, "%zu", m + 1);
      for (std::size_t c = 0; c < members.columns.size(); ++c) std::fprintf(f, ",%.17g", members.value(m, c));
      std::fprintf(f, ",%s,%.17g", d.event_names[std::size_t(e.index)].c_str(), e.t);
      for (double z : e.z) std::fprintf(f, ",%.17g", z);
      std::fputc('\n', f);
    }
  if (std::fflush(f) != 0 || std::ferror(f)) throw std::runtime_error("writing " + path + " failed");
}

// Members done so far, on stderr: redrawn in place at most 5 times a second on a terminal,
// a line every 10 s otherwise, nothing in the first second.
class member_progress {
 public:
  using clock = std::chrono::steady_clock;
  member_progress(std::size_t members, bool enabled)
      : members_(members), enabled_(enabled), terminal_(isatty(fileno(stderr))), start_(clock::now()),
        last_(start_) {}
  void show(std::size_t done, std::size_t failed, bool last = false) {
    const auto now = clock::now();
    if (!enabled_ || now - start_ < std::chrono::seconds(1)) return;
    if (shown_ && !last && now - last_ < (terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(10)))
      return;
    if (last && !(shown_ && terminal_)) return;  // the count is complete: only a bar on the screen needs it
    shown_ = true;
    last_ = now;
    std::fprintf(stderr, "%stfem: ensemble: %zu of %zu members (%.0f%%), %zu failed, %.0f s%s", terminal_ ? "\r" : "",
                 done, members_, 100.0 * double(done) / double(members_), failed,
                 std::chrono::duration<double>(now - start_).count(), terminal_ ? "" : "\n");
  }
  void finish(std::size_t failed) {
    show(members_, failed, true);
    if (shown_ && terminal_) std::fputc('\n', stderr);
  }

 private:
  std::size_t members_;
  bool enabled_, terminal_, shown_ = false;
  clock::time_point start_, last_;
};

}  // namespace

int run_ensemble(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                 const ensemble_settings& settings) {
  if (settings.events && d.event_names.empty())
    throw std::runtime_error("--events: model '" + d.model_name + "' has no [events]");
  const ensemble_members members =
      settings.grid.empty() ? members_from_samples(settings.samples, d) : members_from_grid(settings.grid, d);
  namespace fs = std::filesystem;
  fs::create_directories(settings.out);
  const std::string path = (fs::path(settings.out) / "ensemble.csv").string();
  const std::size_t n = members.size();
  unsigned threads = settings.threads > 0 ? settings.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<std::size_t>(threads, n));

  // std::thread and an atomic counter rather than OpenMP: the runner library is linked into
  // every runner `tfem run` compiles, with the link flags of tfem's own build
  // (build_cache.cpp), and -fopenmp would put libgomp on that line for every scheme and in
  // the installed tfem's; one fetch_add per member is all the dynamic scheduling members
  // need (each costs milliseconds to seconds, chaotic ones more than regular ones); and
  // ThreadSanitizer understands std::thread but not an uninstrumented libgomp.
  // scheme.run() is const and keeps its state on the stack (stepper, monitors, sinks); the
  // runtime's only static, simplified_newton's eigenstructure table, is a const local
  // static (initialised once, thread-safe since C++11).
  std::vector<member_result> results(n);
  std::atomic<std::size_t> next{0}, done{0}, failed{0};
  std::mutex mutex;
  std::condition_variable all_done;
  auto work = [&] {
    for (;;) {
      const std::size_t m = next.fetch_add(1);
      if (m >= n) return;
      results[m] = run_member(scheme, d, base, members, m, settings);
      if (results[m].status != "ok") failed.fetch_add(1);
      if (done.fetch_add(1) + 1 == n) {
        std::lock_guard<std::mutex> lock(mutex);
        all_done.notify_all();
      }
    }
  };
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {
    // Fewer threads than asked (the system refused one): the ones started do the work.
  }
  if (pool.empty()) work();
  member_progress progress(n, !settings.quiet);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!all_done.wait_for(lock, std::chrono::milliseconds(200), [&] { return done.load() == n; }))
      progress.show(done.load(), failed.load());
  }
  for (auto& t : pool) t.join();
  progress.finish(failed.load());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_csv(path, d, members, results);
  const std::string events_path = (fs::path(settings.out) / "events.csv").string();
  if (settings.events)
    write_events_csv(events_path, d, members, results);
  else
    fs::remove(events_path);  // a stale one would look like this ensemble's

  if (!settings.quiet) {
    std::string inputs;
    for (const auto& c : members.columns) inputs += (inputs.empty() ? "" : ", ") + c.name;
    std::printf("%s  cG(%d)  %s: ensemble of %zu members (%s from %s), %zu failed\n", d.model_name.c_str(), d.k,
                d.quadrature_name.c_str(), n, inputs.c_str(),
                settings.grid.empty() ? settings.samples.c_str() : "--grid", failed.load());
    std::printf("  threads            %zu\n", pool.empty() ? std::size_t(1) : pool.size());
    std::printf("  wall time          %.3f s\n", wall);
    if (settings.lyapunov.tau > 0)
      std::printf("  Lyapunov           tau = %g, d0 = %g (ftli column)\n", settings.lyapunov.tau, settings.lyapunov.d0);
    std::printf("  wrote              %s\n", path.c_str());
    if (settings.events) std::printf("                     %s\n", events_path.c_str());
  }
  if (failed.load() > 0) {
    std::fprintf(stderr, "tfem: ensemble: %zu of %zu members failed (the status column of %s says why)\n",
                 failed.load(), n, path.c_str());
    return some_members_failed;
  }
  return 0;
}

}  // namespace tfem::runner
