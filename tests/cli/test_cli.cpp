// The `tfem` command line end to end: run (generate, compile into the cache,
// run, write the spec's outputs), the cache, Newton failure, bad input, the
// tableau as JSON and the golden check of generated/.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string tfem = TFEM_BINARY;
const std::string src = TFEM_SOURCE_DIR;
const std::string work = TFEM_TEST_WORK_DIR;

struct result {
  int code;
  std::string out;  // stdout and stderr together
};

result sh(const std::string& cmd) {
  const std::string full = "cd '" + src + "' && TFEM_CACHE_DIR='" + work + "/cache' " + cmd + " 2>&1";
  FILE* p = popen(full.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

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
      {"tableau --k 2 --quadrature exact", "not implemented yet"},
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

TEST(Golden, GeneratedHeadersAreByteIdenticalToTheGenerator) {
  const auto r = sh("tools/regenerate.sh " + tfem + " --check");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("DIFFERS"), std::string::npos) << r.out;
}

}  // namespace
