// A member's run and its rows of ensemble.csv and events.csv (ensemble_rows.hpp).
#include "ensemble_rows.hpp"

#include <unistd.h>  // getpid

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>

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
  std::vector<located_event> events;  // when events are asked for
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

// The base request with the member's parameters, the model's [initial] at them, --initial,
// then the member's own initial values; the reference run, then the Lyapunov neighbours.
member_result run_member(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                         const ensemble_members& members, std::size_t m,
                         const std::vector<std::pair<std::size_t, double>>& initial, const lyapunov_settings& lyapunov,
                         bool events) {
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
    for (const auto& [i, v] : initial) request.initial_state[i] = v;
    for (std::size_t c = 0; c < members.columns.size(); ++c)
      if (!members.columns[c].parameter) request.initial_state[members.columns[c].index] = members.value(m, c);
    for (std::size_t i = 0; i < request.initial_state.size(); ++i)
      if (!std::isfinite(request.initial_state[i])) {
        r.status = "failed: initial value " + d.state_names[i] + " = " + text_g(request.initial_state[i]) +
                   " is not finite";
        return r;
      }
    reference_recorder recorder(request.t0, lyapunov.tau, !uniform_steps(request), d.state_names.size());
    member_sink sink(recorder, events ? &r.events : nullptr, d.state_names.size());
    r.outcome = scheme.run(request, sink);
    r.ran = true;
    r.final_state = recorder.last_state();
    if (!r.outcome.result.ok()) {
      r.status = "failed: " + r.outcome.result.message();
      return r;
    }
    if (lyapunov.tau > 0) {
      const lyapunov_result l = finite_time_lyapunov(scheme, request, r.outcome, recorder, lyapunov);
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

void add_number(std::string& s, double x) { s += "," + format_g(x); }

void add_count(std::string& s, std::size_t n) { s += "," + std::to_string(n); }

// Member m's line of ensemble.csv: every number %.17g, the cells of what it did not
// compute empty.
std::string csv_row(const scheme_description& d, const ensemble_members& members, std::size_t m,
                    const member_result& r) {
  std::string s = std::to_string(m + 1);
  for (std::size_t c = 0; c < members.columns.size(); ++c) add_number(s, members.value(m, c));
  s += "," + quoted(r.status);
  if (!r.ran) {
    s.append(3 + d.state_names.size() + 4 + d.invariant_names.size() + d.event_names.size(), ',');
  } else {
    const run_outcome& o = r.outcome;
    add_count(s, o.result.steps);
    add_number(s, o.t_end);
    add_count(s, o.result.newton_iterations);
    for (double z : r.final_state) add_number(s, z);
    add_number(s, o.H0);
    add_number(s, o.H_final);
    add_number(s, o.max_abs_dH);
    if (std::fabs(o.H0) >= tiny_energy)
      add_number(s, o.max_abs_dH / std::fabs(o.H0));
    else
      s += ',';
    for (double dI : o.max_abs_dI) add_number(s, dI);
    for (std::size_t count : o.event_counts) add_count(s, count);
  }
  if (std::isfinite(r.ftli))
    add_number(s, r.ftli);
  else
    s += ',';
  return s + "\n";
}

// Member m's lines of events.csv, in time order.
std::string events_rows(const scheme_description& d, const ensemble_members& members, std::size_t m,
                        const member_result& r) {
  std::string s;
  for (const auto& e : r.events) {
    s += std::to_string(m + 1);
    for (std::size_t c = 0; c < members.columns.size(); ++c) add_number(s, members.value(m, c));
    s += "," + d.event_names[std::size_t(e.index)];
    add_number(s, e.t);
    for (double z : e.z) add_number(s, z);
    s += "\n";
  }
  return s;
}

struct file_closer {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

member_row run_member_row(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                          const ensemble_members& members, std::size_t m,
                          const std::vector<std::pair<std::size_t, double>>& initial,
                          const lyapunov_settings& lyapunov, bool events) {
  const member_result r = run_member(scheme, d, base, members, m, initial, lyapunov, events);
  member_row row;
  row.member = m;
  row.failed = r.status != "ok";
  row.row = csv_row(d, members, m, r);
  row.events = events_rows(d, members, m, r);
  return row;
}

std::string ensemble_csv_header(const scheme_description& d, const ensemble_members& members) {
  std::string s = "member";
  for (const auto& c : members.columns) s += "," + c.name;
  s += ",status,steps,t_end,newton_iterations";
  for (const auto& n : d.state_names) s += "," + n + "_final";
  s += ",H0,H_final,max_abs_dH,relative_max_abs_dH";
  for (const auto& n : d.invariant_names) s += ",max_abs_d" + n;
  for (const auto& n : d.event_names) s += "," + n + "_events";
  return s + ",ftli\n";
}

std::string events_csv_header(const scheme_description& d, const ensemble_members& members) {
  std::string s = "member";
  for (const auto& c : members.columns) s += "," + c.name;
  s += ",event,t";
  for (const auto& n : d.state_names) s += "," + n;
  return s + "\n";
}

void write_rows(const std::string& path, const std::string& header, const std::vector<member_row>& rows,
                std::string member_row::*part) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::unique_ptr<std::FILE, file_closer> file(std::fopen(tmp.c_str(), "w"));
    if (!file) throw std::runtime_error("cannot open " + tmp + " for writing: " + std::strerror(errno));
    std::FILE* f = file.get();
    std::fputs(header.c_str(), f);
    for (const auto& r : rows) std::fwrite((r.*part).data(), 1, (r.*part).size(), f);
    if (std::fflush(f) != 0 || std::ferror(f)) {
      file.reset();
      std::remove(tmp.c_str());
      throw std::runtime_error("writing " + path + " failed");
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace tfem::runner
