// `tfem run` inputs and summaries end to end: parameters and initial values set at run
// time without recompiling, --every, the energy warning, the last-step rule, ns per step,
// the per-model output folder, --version, and a generator whose output does not vary
// from run to run (the runner cache is keyed by it).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>
#include <sstream>
#include <string>

#include "../support/command.hpp"

namespace fs = std::filesystem;

namespace {

const std::string tfem = TFEM_BINARY;
const std::string src = TFEM_SOURCE_DIR;
const std::string work = TFEM_TEST_WORK_DIR;

tfem_test::command_result sh(const std::string& cmd) { return tfem_test::run_command(cmd, src, work + "/cache"); }
nlohmann::json summary(const std::string& dir) {
  return nlohmann::json::parse(tfem_test::read_file(dir + "/summary.json"));
}
const std::string pendulum_midpoint = " run models/pendulum.toml --k 1 --quadrature midpoint";

// H = p^2 / (2 m l^2) - m g l cos(q) (models/pendulum.toml) at the state the run reports.
TEST(RunInputs, SetAndInitialChangeTheRunWithoutRecompiling) {
  const std::string a = work + "/inputs_default", b = work + "/inputs_set";
  const auto first = sh(tfem + pendulum_midpoint + " --h 0.1 --T 1 --out " + a);
  ASSERT_EQ(first.code, 0) << first.out;
  const auto second =
      sh(tfem + pendulum_midpoint + " --h 0.1 --T 1 --set g=3.7 --set l=2 --initial q=1.2 --out " + b);
  ASSERT_EQ(second.code, 0) << second.out;
  EXPECT_EQ(second.out.find("compiling"), std::string::npos) << second.out;

  const auto j = summary(b);
  EXPECT_EQ(j["parameters"]["g"], 3.7);
  EXPECT_EQ(j["parameters"]["l"], 2.0);
  EXPECT_EQ(j["parameters"]["m"], 1.0);
  EXPECT_EQ(j["initial_state"]["q"], 1.2);
  EXPECT_EQ(j["initial_state"]["p"], 0.0);
  // H0 = -m g l cos(q0), rounded as the generated H rounds it: a few ulps (4 roundings).
  const double H0 = -1.0 * 3.7 * 2.0 * std::cos(1.2);
  EXPECT_NEAR(j["H0"].get<double>(), H0, 1e-15 * std::fabs(H0));
  // The first CSV row is the initial state.
  const std::string csv = tfem_test::read_file(b + "/trajectory.csv");
  const std::string row = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_EQ(row.substr(0, row.find(",", row.find(",") + 1)), "0,1.2") << row;
  // The defaults are recorded too, and they give a different trajectory.
  const auto d = summary(a);
  EXPECT_EQ(d["parameters"]["g"], 9.81);
  EXPECT_NE(d["H_final"], j["H_final"]);
}

// One compiled stepper for every value: H0 = -m g l cos(q0) in each row.
TEST(RunInputs, ScanRunsEveryValueAndWritesOneRowEach) {
  const std::string dir = work + "/inputs_scan";
  const auto r = sh(tfem + pendulum_midpoint + " --h 0.1 --T 1 --initial q=1 --scan g=1:4:4 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("compiling"), std::string::npos) << r.out;  // the earlier tests compiled it
  std::istringstream csv(tfem_test::read_file(dir + "/scan.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.substr(0, line.find(",H0")), "g,status,steps");
  for (int g = 1; g <= 4; ++g) {
    ASSERT_TRUE(std::getline(csv, line)) << g;
    std::istringstream row(line);
    std::string value, status, steps, H0;
    std::getline(row, value, ',');
    std::getline(row, status, ',');
    std::getline(row, steps, ',');
    std::getline(row, H0, ',');
    EXPECT_EQ(std::stod(value), double(g));
    EXPECT_EQ(status, "\"ok\"");
    EXPECT_EQ(steps, "10");
    EXPECT_NEAR(std::stod(H0), -double(g) * std::cos(1.0), 1e-15 * g);
  }
  EXPECT_FALSE(std::getline(csv, line));
  // An initial value scans the same way.
  const auto q = sh(tfem + pendulum_midpoint + " --h 0.1 --T 1 --scan q=0.5:1.5:3 --quiet --out " + dir);
  ASSERT_EQ(q.code, 0) << q.out;
  EXPECT_EQ(tfem_test::count_lines(tfem_test::read_file(dir + "/scan.csv")), 1 + 3);
}

TEST(RunInputs, EveryWritesEveryNthNodeAndTheLastOne) {
  const std::string dir = work + "/inputs_every";
  const auto r = sh(tfem + pendulum_midpoint + " --h 0.1 --T 8 --every 7 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  // 81 nodes t_0 .. t_80: t_0, t_7, ..., t_77 (12 rows) and t_80.
  const std::string csv = tfem_test::read_file(dir + "/trajectory.csv");
  EXPECT_EQ(tfem_test::count_lines(csv), 1 + 13);
  const auto last_row = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(last_row.substr(0, last_row.find(',')), "8");
  const auto j = summary(dir);
  EXPECT_EQ(j["output_rows"], 13);
  EXPECT_EQ(j["output_every"], 7);
  EXPECT_EQ(j["steps"], 80);
}

// --dt-out: values between the nodes from the element polynomial (43), the nodes themselves
// unchanged. cG(3) gauss:3 at h = 0.1: the polynomial's error inside an element is
// O(h^(k+1)); against a run with h = 0.005 (whose nodes include the output times).
TEST(RunInputs, DtOutEvaluatesTheElementPolynomial) {
  const std::string dense = work + "/inputs_dense", nodes = work + "/inputs_nodes", fine = work + "/inputs_fine";
  const std::string scheme = " run models/pendulum.toml --k 3 --quadrature gauss:3 --T 1 --quiet";
  for (const auto& [dir, extra] : std::vector<std::pair<std::string, std::string>>{
           {dense, " --h 0.1 --dt-out 0.05"}, {nodes, " --h 0.1"}, {fine, " --h 0.005"}}) {
    const auto r = sh(tfem + scheme + extra + " --out " + dir);
    ASSERT_EQ(r.code, 0) << r.out;
  }
  auto rows = [](const std::string& dir) {
    std::vector<std::vector<double>> out;
    std::istringstream in(tfem_test::read_file(dir + "/trajectory.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<double> v;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
      out.push_back(v);
    }
    return out;
  };
  const auto d = rows(dense), n = rows(nodes), f = rows(fine);
  ASSERT_EQ(d.size(), 21u);  // t = 0, 0.05, ..., 1
  ASSERT_EQ(n.size(), 11u);
  ASSERT_EQ(f.size(), 201u);
  double worst = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(d[i][0], 0.05 * double(i), 1e-15) << i;
    if (i % 2 == 0) {
      EXPECT_EQ(d[i], n[i / 2]) << "node row " << i;  // a node is the node, bit for bit
    } else {
      for (int c = 1; c <= 2; ++c) worst = std::fmax(worst, std::fabs(d[i][c] - f[10 * i][c]));
    }
  }
  std::printf("dense output: max |z(t) - z_fine(t)| between nodes = %.2e\n", worst);
  // Measured 6.1e-5 (h^4 = 1e-4 times the solution's scale); the bound leaves a factor 3.
  EXPECT_LT(worst, 2e-4);
  EXPECT_EQ(summary(dense)["output_dt"], 0.05);
}

// The midpoint rule at h = 0.5 on the pendulum from q = 1 (H0 = -5.3): a relative energy
// error of 2.6e-2, above the 1e-2 the runner warns at. The run converged: status ok, exit 0.
TEST(RunInputs, LargeEnergyErrorWarnsButTheRunSucceeds) {
  const std::string dir = work + "/inputs_warning";
  const auto r = sh(tfem + pendulum_midpoint + " --initial q=1 --h 0.5 --T 50 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tfem: warning: relative energy error"), std::string::npos) << r.out;
  const auto j = summary(dir);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_GT(j["relative_max_abs_dH"].get<double>(), 1e-2);
  // The paper's scene (released from the horizontal, H0 = 0 to rounding): no relative error,
  // no warning, and the summary says why.
  const std::string scene = work + "/inputs_scene";
  const auto s = sh(tfem + " run models/pendulum.toml --out " + scene);
  ASSERT_EQ(s.code, 0) << s.out;
  EXPECT_EQ(s.out.find("warning"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("(relative: n/a, |H0| < 1e-12)"), std::string::npos) << s.out;
  EXPECT_TRUE(summary(scene)["relative_max_abs_dH"].is_null());
  EXPECT_EQ(summary(scene)["warnings"].size(), 0u);
}

TEST(RunInputs, SummaryStatesTheLastStepRuleAndTheCostPerStep) {
  const std::string dir = work + "/inputs_last_step";
  const auto r = sh(tfem + pendulum_midpoint + " --h 0.3 --T 1 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("last step          T - t0 is not a multiple of h: the last step is shortened to 0.1"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" ns per step"), std::string::npos) << r.out;
  const auto j = summary(dir);
  EXPECT_EQ(j["steps"], 4);
  EXPECT_NE(j["last_step"].get<std::string>().find("shortened"), std::string::npos);
  EXPECT_GT(j["ns_per_step"].get<double>(), 0.0);
  const auto whole = sh(tfem + pendulum_midpoint + " --h 0.25 --T 1 --quiet --out " + dir);
  ASSERT_EQ(whole.code, 0) << whole.out;
  EXPECT_EQ(summary(dir)["last_step"], "every step is h");
}

TEST(RunInputs, DefaultOutputFolderIsPerModel) {
  const std::string cwd = work + "/inputs_cwd";
  fs::remove_all(cwd);
  fs::create_directories(cwd);
  const auto r = sh("cd '" + cwd + "' && " + tfem + " run '" + src + "/models/pendulum.toml' --T 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(cwd + "/tfem-out/pendulum/summary.json"));
  EXPECT_TRUE(fs::exists(cwd + "/tfem-out/pendulum/trajectory.csv"));
}

// gauss:1 and midpoint generate the same code under two names: one compile, and each run
// reports the quadrature it was asked for.
TEST(RunInputs, IdenticalGeneratedCodeCompilesOnce) {
  const std::string cache = work + "/cache_identical", out = work + "/inputs_identical";
  fs::remove_all(cache);
  const std::string run = " run models/pendulum.toml --k 1 --h 0.1 --T 1 --out " + out + " --quadrature ";
  const auto gauss = tfem_test::run_command(tfem + run + "gauss:1", src, cache);
  ASSERT_EQ(gauss.code, 0) << gauss.out;
  EXPECT_NE(gauss.out.find("compiling"), std::string::npos) << gauss.out;
  EXPECT_EQ(summary(out)["quadrature"], "gauss:1");
  const std::string gauss_csv = tfem_test::read_file(out + "/trajectory.csv");
  const auto midpoint = tfem_test::run_command(tfem + run + "midpoint", src, cache);
  ASSERT_EQ(midpoint.code, 0) << midpoint.out;
  EXPECT_EQ(midpoint.out.find("compiling"), std::string::npos) << midpoint.out;
  EXPECT_NE(midpoint.out.find("pendulum  cG(1)  midpoint"), std::string::npos) << midpoint.out;
  EXPECT_EQ(summary(out)["quadrature"], "midpoint");
  EXPECT_EQ(tfem_test::read_file(out + "/trajectory.csv"), gauss_csv);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(cache)) entries += e.is_directory();
  EXPECT_EQ(entries, 1u);
}

TEST(RunInputs, VersionIsPrinted) {
  const auto r = sh(tfem + " --version");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "tfem 0.1.0\n");
}

// The outer solar system's header is long enough that GiNaC's run-dependent term order
// showed (a sum came out as (-1) * (-x) in some runs, printed "(x)"). Five runs, one text.
TEST(RunInputs, GeneratedHeaderIsTheSameInEveryRun) {
  std::set<std::string> texts;
  for (int i = 0; i < 5; ++i) {
    const std::string out = work + "/gen_determinism_" + std::to_string(i) + ".hpp";
    const auto r = sh(tfem + " gen models/solar_system.toml --k 2 -o " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    texts.insert(tfem_test::read_file(out));
  }
  EXPECT_EQ(texts.size(), 1u);
}

}  // namespace

// --tol: step size control end to end. The discrete gradient keeps H to round-off whatever
// the steps; summary.json records the controller's figures, and the trajectory has one row
// per accepted step (its times strictly increasing, the last one exactly T).
namespace {
TEST(RunInputs, TolChoosesTheStepsAndSummaryCountsThem) {
  const std::string dir = work + "/inputs_tol";
  const auto r = sh(tfem + " run models/kepler.toml --k 1 --quadrature discrete-gradient --set e=0.9 --tol 1e-5 "
                           "--h 0.01 --T 6.283185307179586 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = summary(dir);
  EXPECT_EQ(j["step_control"], "adaptive");
  EXPECT_EQ(j["steps_source"], "adaptive");
  EXPECT_EQ(j["rtol"], 1e-5);
  EXPECT_EQ(j["atol"], 1e-5);
  EXPECT_EQ(j["h_first"], 0.01);
  EXPECT_EQ(j["steps_accepted"], j["steps"]);
  EXPECT_GE(j["steps_rejected"].get<int>(), 0);
  // Kepler e = 0.9: the pericentre needs far smaller steps than the apocentre.
  EXPECT_GT(j["h_max"].get<double>() / j["h_min"].get<double>(), 20.0);
  EXPECT_LE(j["max_abs_dH"].get<double>(), 1e-13);  // |H0| = 1/2: the bound 1e-13 max(1, |H0|)
  std::istringstream csv(tfem_test::read_file(dir + "/trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  std::size_t rows = 0;
  double t_prev = -1.0, t = 0.0;
  while (std::getline(csv, line)) {
    t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, t_prev);
    t_prev = t;
    ++rows;
  }
  EXPECT_EQ(rows, j["steps"].get<std::size_t>() + 1);
  EXPECT_EQ(t, 6.283185307179586);
}

// --step-control reversible: the steps follow the model's [step_control] time_scale
// (r^(3/2) for Kepler), energy kept to round-off by the discrete gradient, the last step
// landing on T.
TEST(RunInputs, ReversibleStepControlFollowsTheTimeScale) {
  const std::string dir = work + "/inputs_reversible";
  const auto r = sh(tfem + " run models/kepler.toml --k 1 --quadrature discrete-gradient --set e=0.9 "
                           "--step-control reversible --h 0.002 --T 6.283185307179586 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = summary(dir);
  EXPECT_EQ(j["step_control"], "reversible");
  EXPECT_EQ(j["steps_source"], "reversible");
  EXPECT_EQ(j["h_first"], 0.002);
  EXPECT_EQ(j["status"], "ok");
  // From the pericentre r = 0.1 to the apocentre r = 1.9: (19)^(3/2) = 83 between the steps.
  EXPECT_GT(j["h_max"].get<double>() / j["h_min"].get<double>(), 60.0);
  EXPECT_LE(j["max_abs_dH"].get<double>(), 1e-13);
  EXPECT_EQ(j["T"], 6.283185307179586);
}
// [events] end to end: events.csv (event, t, state) from the element polynomial, the counts
// in summary.json, and a terminal event ending the run on the event itself. The pendulum
// released at pi/2 passes q = 0 falling at T/4 and reaches its left turning point (p rising
// through 0) at T/2, T = 4 K(sin(pi/4)) / sqrt(g) = 2.36784...
TEST(RunInputs, EventsAreLocatedAndATerminalEventEndsTheRun) {
  const std::string dir = work + "/inputs_events", model = work + "/pendulum_events.toml";
  std::string text = tfem_test::read_file(src + "/models/pendulum.toml");
  const std::string from = "lowest_point = \"q\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               from + "\nturn = { expression = \"p\", direction = \"rising\", terminal = true }");
  tfem_test::write_file(model, text);
  const auto r = sh(tfem + " run " + model + " --k 2 --quadrature gauss:2 --h 0.01 --T 10 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("stopped            at t = "), std::string::npos) << r.out;
  const double T = 2.367841947576237;  // 4 * boost::math::ellint_1(sin(pi/4)) / sqrt(9.81)
  const auto j = summary(dir);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["events"]["lowest_point"], 1);
  EXPECT_EQ(j["events"]["turn"], 1);
  EXPECT_EQ(j["stopped_by_event"], "turn");
  // cG(2) gauss:2, h = 0.01: the turning point, where p' = -g sin q is largest, to 1e-8.
  EXPECT_NEAR(j["t_end"].get<double>(), 0.5 * T, 1e-8);
  EXPECT_EQ(j["steps"], 119);  // the step that holds T/2 = 1.184 is the last one taken
  // events.csv: header, then one row per event in time order.
  std::istringstream events(tfem_test::read_file(dir + "/events.csv"));
  std::string line;
  std::getline(events, line);
  EXPECT_EQ(line, "event,t,q,p");
  std::getline(events, line);
  EXPECT_EQ(line.substr(0, line.find(',')), "lowest_point");
  const double t1 = std::stod(line.substr(line.find(',') + 1));
  // At q = 0 the error is the degree-2 polynomial's between the nodes, O(h^3): measured 7.8e-8.
  EXPECT_NEAR(t1, 0.25 * T, 2e-7);
  std::getline(events, line);
  EXPECT_EQ(line.substr(0, line.find(',')), "turn");
  EXPECT_FALSE(std::getline(events, line));
  // trajectory.csv ends on the event: its last row is at t_end.
  std::istringstream trajectory(tfem_test::read_file(dir + "/trajectory.csv"));
  std::string last;
  while (std::getline(trajectory, line))
    if (!line.empty()) last = line;
  EXPECT_EQ(std::stod(last.substr(0, last.find(','))), j["t_end"].get<double>());
  // A model without [events] leaves no events.csv behind in the same folder.
  const auto plain = sh(tfem + " run models/kepler.toml --k 1 --quadrature gauss:1 --h 0.01 --T 0.1 --quiet --out " + dir);
  ASSERT_EQ(plain.code, 0) << plain.out;
  EXPECT_FALSE(fs::exists(dir + "/events.csv"));
}

}  // namespace
