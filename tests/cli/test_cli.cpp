// The `tfem` command line end to end: run (generate, compile into the cache,
// run, write the spec's outputs), the cache, Newton failure, bad input, the
// tableau as JSON and the golden check of generated/.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../support/command.hpp"
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string tfem = TFEM_BINARY;
const std::string src = TFEM_SOURCE_DIR;
const std::string work = TFEM_TEST_WORK_DIR;

using result = tfem_test::command_result;
result sh(const std::string& cmd) { return tfem_test::run_command(cmd, src, work + "/cache"); }
std::string slurp(const std::string& path) { return tfem_test::read_file(path); }
using tfem_test::count_lines;

TEST(Cli, RunWritesTrajectoryAndSummaryAsTheSpecSays) {
  const std::string dir = work + "/run_ok";
  fs::remove_all(dir);
  const auto r = sh(tfem + " run models/pendulum.toml --k 1 --quadrature midpoint --h 0.1 --T 8 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = slurp(dir + "/trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,q,p,H");
  EXPECT_EQ(count_lines(csv), 1 + 81);  // header, t_0 .. t_80
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  for (const char* key : {"model", "k", "quadrature", "h", "T", "steps", "newton_iterations", "H0", "H_final",
                          "max_abs_dH", "e_H", "wall_seconds", "status"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["steps"], 80);
  EXPECT_EQ(j["model"], "pendulum");
  // The implicit midpoint rule is not energy conserving, but its error is small and bounded here.
  EXPECT_GT(j["max_abs_dH"].get<double>(), 1e-6);
  EXPECT_LT(j["max_abs_dH"].get<double>(), 1.0);
}

TEST(Cli, SecondRunOfTheSameSchemeDoesNotCompileAndIsByteIdentical) {
  const std::string a = work + "/run_a", b = work + "/run_b";
  const std::string cmd = tfem + " run models/pendulum.toml --k 1 --quadrature midpoint --h 0.05 --T 2 --out ";
  const auto first = sh(cmd + a);
  ASSERT_EQ(first.code, 0) << first.out;
  const auto second = sh(cmd + b);
  ASSERT_EQ(second.code, 0) << second.out;
  EXPECT_EQ(second.out.find("compiling"), std::string::npos) << second.out;
  EXPECT_EQ(slurp(a + "/trajectory.csv"), slurp(b + "/trajectory.csv"));
}

// The runner is compiled with -O3 -march=native, for the host CPU, unless TFEM_PORTABLE=1
// asks for the portable -O2: two different binaries, so two cache entries, and the
// compile line says which flags. A cache of its own, so that the entries can be counted.
TEST(Cli, PortableAndNativeRunnersAreCachedSeparatelyAndNamedOnStderr) {
  const std::string cache = work + "/cache_flags", out = work + "/run_flags";
  fs::remove_all(cache);
  const std::string run = " run models/pendulum.toml --k 1 --quadrature midpoint --h 0.1 --T 1 --out " + out;
  const std::string native_cmd = "env -u TFEM_PORTABLE " + tfem + run, portable_cmd = "TFEM_PORTABLE=1 " + tfem + run;
  const auto native = tfem_test::run_command(native_cmd, src, cache);
  ASSERT_EQ(native.code, 0) << native.out;
  const std::string native_line =
      "compiling tfem_generated::pendulum_k1_midpoint with -O3 -march=native -ffp-contract=off (once; cached in ";
  EXPECT_NE(native.out.find(native_line), std::string::npos) << native.out;
  const auto portable = tfem_test::run_command(portable_cmd, src, cache);
  ASSERT_EQ(portable.code, 0) << portable.out;
  EXPECT_NE(portable.out.find("compiling tfem_generated::pendulum_k1_midpoint with -O2 (portable"), std::string::npos)
      << portable.out;
  EXPECT_EQ(portable.out.find("-march"), std::string::npos) << portable.out;
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(cache)) entries.push_back(e.path().filename().string());
  ASSERT_EQ(entries.size(), 2u) << "one cache entry per flag set";
  for (const auto& e : entries) EXPECT_EQ(e.rfind("pendulum-", 0), 0u) << e;  // named after the model
  // And each is found again: neither compiles a second time.
  for (const auto& cmd : {native_cmd, portable_cmd}) {
    const auto again = tfem_test::run_command(cmd, src, cache);
    ASSERT_EQ(again.code, 0) << again.out;
    EXPECT_EQ(again.out.find("compiling"), std::string::npos) << cmd << "\n" << again.out;
  }
}

// The long-double refinement of (26)/(47) is on by default, said in summary.json, and
// --no-refinement switches it off. summary.json's max |H_n - H_0| is that of the stored
// double state, whose own rounding eps |z| |grad H| is a floor for both (pendulum, 2e4
// steps of h = 0.01: measured 3.0e-15 refined, 8.3e-15 without); that the refinement
// removes the residual's rounding is shown on the tracked state in test_refinement.cpp.
TEST(Cli, RefinementIsOnByDefaultAndNoRefinementSwitchesItOff) {
  const std::string on = work + "/refine_on", off = work + "/refine_off";
  // Newton, as measured above: without the refinement the fixed point's solution carries the
  // rounding of the quotients of (26) one sweep further (measured 1.4e-13 with --iteration
  // fixed-point), which is what the refinement is for.
  const std::string cmd =
      tfem + " run models/pendulum.toml --k 1 --quadrature exact --iteration newton --h 0.01 --T 200 --quiet --out ";
  const auto a = sh(cmd + on);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto b = sh(cmd + off + " --no-refinement");
  ASSERT_EQ(b.code, 0) << b.out;
  const auto ja = nlohmann::json::parse(slurp(on + "/summary.json"));
  const auto jb = nlohmann::json::parse(slurp(off + "/summary.json"));
  EXPECT_TRUE(ja["extended_refinement"].get<bool>());
  EXPECT_FALSE(jb["extended_refinement"].get<bool>());
  const double dh_on = ja["max_abs_dH"].get<double>(), dh_off = jb["max_abs_dH"].get<double>();
  std::printf("  max |H_n - H_0|: refined %.3e, --no-refinement %.3e\n", dh_on, dh_off);
  EXPECT_LE(dh_on, 1e-14);
  EXPECT_LE(dh_off, 1e-13);
  // A scheme without (26)/(47) reports false and accepts the flag.
  const auto c = sh(tfem + " run models/pendulum.toml --k 1 --quadrature midpoint --h 0.01 --T 1 --quiet --no-refinement --out " + off);
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_FALSE(nlohmann::json::parse(slurp(off + "/summary.json"))["extended_refinement"].get<bool>());
}

TEST(Cli, NewtonFailureExitsNonZeroKeepsOutputAndSaysWhy) {
  const std::string dir = work + "/run_fail";
  fs::remove_all(dir);
  const auto r = sh(tfem + " run models/pendulum.toml --k 1 --quadrature midpoint --h 2 --T 8 --out " + dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("Newton did not converge at t = 0 (step 1)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_NE(j["status"].get<std::string>().find("Newton did not converge"), std::string::npos);
  EXPECT_EQ(count_lines(slurp(dir + "/trajectory.csv")), 2);  // header and t_0
}

TEST(Cli, BadInputGivesOneLineErrorsAndNonZeroExit) {
  const std::string bad = work + "/bad.toml";
  std::ofstream(bad) << "name = \"bad\"\nhamiltonian = \"p^2/2 + w*q\"\n[coordinates]\nq = [\"q\"]\np = [\"p\"]\n"
                        "[initial]\nq = [\"1\"]\np = [\"0\"]\n";
  struct expectation { std::string args, fragment; };
  const std::vector<expectation> cases = {
      {"gen " + bad + " --k 1 --quadrature midpoint -o /dev/null", bad + ": hamiltonian: unknown name 'w'"},
      {"gen models/pendulum.toml --k 0 --quadrature midpoint -o /dev/null", "--k: the polynomial degree must be >= 1"},
      {"gen models/pendulum.toml --k 1 --quadrature gauss:0 -o /dev/null", "gauss:0"},
      {"gen models/pendulum.toml --k 1 --quadrature simpson -o /dev/null", "unknown quadrature"},
      {"run models/pendulum.toml --h -1", "--h: the time step must be a positive"},
      {"run models/pendulum.toml --T -1", "--T: the end time must be"},
      {"run /nonexistent.toml", "/nonexistent.toml: cannot open"},
      {"tableau --k 2 --quadrature exact", "has no fixed nodes and weights"},
      {"gen models/double_pendulum.toml --k 1 --quadrature exact -o /dev/null", "does not apply to model 'double_pendulum'"},
      {"gen models/pendulum.toml --k 2 --quadrature discrete-gradient --iteration newton -o /dev/null",
       "fixed-point iteration only"},
      {"gen models/double_pendulum.toml --k 1 --quadrature midpoint --form eliminated -o /dev/null", "--form eliminated: needs"},
  };
  for (const auto& c : cases) {
    const auto r = sh(tfem + " " + c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.fragment), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(count_lines(r.out), 1) << c.args << "\n" << r.out;
  }
}

TEST(Cli, TableauJsonIsTwoStageGauss) {
  const auto r = sh(tfem + " tableau --k 2 --quadrature gauss:2 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const double s = std::sqrt(3.0) / 6;
  EXPECT_DOUBLE_EQ(j["A"][0][0].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["A"][0][1].get<double>(), 0.25 - s);
  EXPECT_DOUBLE_EQ(j["A"][1][0].get<double>(), 0.25 + s);
  EXPECT_DOUBLE_EQ(j["c"][0].get<double>(), 0.5 - s);
  EXPECT_DOUBLE_EQ(j["b"][1].get<double>(), 0.5);
}

TEST(Cli, TablesJsonAreTablesIIToIVAsExactRationals) {
  const auto r = sh(tfem + " tables --k 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // Table IV: p_2 = (m l^2 / h) [-175/54 q1 + 13/6 q2 + 7/6 q3 - 5/54 q4] - 11/27 p1
  EXPECT_EQ(j["eliminated"]["momentum_q"][0], nlohmann::json({"-175/54", "13/6", "7/6", "-5/54"}));
  EXPECT_EQ(j["eliminated"]["momentum_p1"][0], "-11/27");
  EXPECT_EQ(j["eliminated"]["K1"][2], nlohmann::json({"15", "-12", "4"}));
  EXPECT_EQ(j["table_I"]["q_tilde"][0], nlohmann::json({"-11/2", "9", "-9/2", "1"}));
}

TEST(Cli, GenSaysWhichFormAndRuleItChose) {
  const auto a = sh(tfem + " gen models/fpu.toml --k 2 --quadrature exact -o /dev/null");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("polynomial of degree 4"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("gauss:4"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("eliminated form"), std::string::npos) << a.out;
  const auto b = sh(tfem + " gen models/double_pendulum.toml --k 1 --quadrature gauss:2 -o /dev/null");
  EXPECT_NE(b.out.find("full form"), std::string::npos) << b.out;
}

TEST(Golden, GeneratedHeadersAreByteIdenticalToTheGenerator) {
  const auto r = sh("tools/regenerate.sh " + tfem + " --check");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("DIFFERS"), std::string::npos) << r.out;
}

// The t column of a trajectory.csv, parsed back (every number is %.17g, so exactly).
std::vector<double> times_of(const std::string& csv) {
  std::vector<double> t;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  return t;
}

TEST(Cli, RandomStepsAreNonUniformEndExactlyOnTAndReproducible) {
  const std::string a = work + "/random_a", b = work + "/random_b";
  fs::remove_all(a);
  fs::remove_all(b);
  const std::string cmd =
      tfem + " run models/pendulum.toml --k 1 --quadrature gauss:2 --random-steps 0.01:0.1:42 --T 8 --out ";
  const auto first = sh(cmd + a);
  ASSERT_EQ(first.code, 0) << first.out;
  const std::string csv = slurp(a + "/trajectory.csv");
  const std::vector<double> t = times_of(csv);
  ASSERT_GE(t.size(), 3u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 8.0);  // exactly: the last step is shortened to land on T
  double h_min = INFINITY, h_max = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    ASSERT_GT(t[i], t[i - 1]) << "row " << i;
    h_min = std::min(h_min, t[i] - t[i - 1]);
    h_max = std::max(h_max, t[i] - t[i - 1]);
  }
  EXPECT_LT(h_min, h_max);
  EXPECT_LE(h_max, 0.1 + 1e-15);
  const auto j = nlohmann::json::parse(slurp(a + "/summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["steps_source"], "random");
  EXPECT_EQ(j["steps"].get<std::size_t>(), t.size() - 1);
  EXPECT_EQ(j["T"].get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(j["h"].get<double>(), 8.0 / double(t.size() - 1));  // the mean step
  EXPECT_DOUBLE_EQ(j["h_min"].get<double>(), h_min);
  EXPECT_DOUBLE_EQ(j["h_max"].get<double>(), h_max);
  const auto second = sh(cmd + b);
  ASSERT_EQ(second.code, 0) << second.out;
  EXPECT_EQ(csv, slurp(b + "/trajectory.csv"));
}

TEST(Cli, StepsFileGivesOneRowPerStepAndEndsOnTheirSum) {
  const std::string dir = work + "/steps_file", steps = work + "/steps.txt";
  fs::remove_all(dir);
  std::ofstream(steps) << "# five step sizes\n0.1\n0.25\n\n0.05\n0.3\n0.125\n";
  const auto r = sh(tfem + " run models/pendulum.toml --k 1 --quadrature gauss:2 --steps " + steps + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string csv = slurp(dir + "/trajectory.csv");
  EXPECT_EQ(count_lines(csv), 1 + 6);  // header, t_0 .. t_5
  const std::vector<double> t = times_of(csv);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_NEAR(t.back(), 0.825, 1e-15);
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["steps_source"], "file");
  EXPECT_EQ(j["steps"], 5);
  EXPECT_EQ(j["T"].get<double>(), t.back());
  EXPECT_NEAR(j["h_min"].get<double>(), 0.05, 1e-15);
  EXPECT_NEAR(j["h_max"].get<double>(), 0.3, 1e-15);
}

TEST(Cli, BadStepsFileGivesOneLineErrorNamingFileAndLine) {
  struct expectation { std::string text, fragment; };
  const std::vector<expectation> cases = {
      {"0.1\n0.2\n-0.05\n0.1\n", ":3: a step size must be a positive finite number"},  // negative
      {"# steps\n0.1\n\nfast\n", ":4: not a number"},                                   // text
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string steps = work + "/bad_steps_" + std::to_string(i) + ".txt";
    std::ofstream(steps) << cases[i].text;
    const auto r = sh(tfem + " run models/pendulum.toml --k 1 --quadrature gauss:2 --steps " + steps + " --out " + work +
                      "/bad_steps_out --quiet");
    EXPECT_NE(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(steps + cases[i].fragment), std::string::npos) << r.out;
    EXPECT_EQ(count_lines(r.out), 1) << r.out;
  }
}

}  // namespace
