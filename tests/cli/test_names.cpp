// Model names that are also C++ keywords or identifiers of the generated code (R, K, h, g,
// T, hs, P, z, std, int, ...) are ordinary names: the generator renames their C++ side
// (cxx_names.hpp). Each model below runs to the same trajectory (to rounding: term order
// follows the names) as the same model with plain names.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/command.hpp"

namespace fs = std::filesystem;

namespace {

const std::string tfem = TFEM_BINARY;
const std::string src = TFEM_SOURCE_DIR;
const std::string work = TFEM_TEST_WORK_DIR;

tfem_test::command_result sh(const std::string& cmd) { return tfem_test::run_command(cmd, src, work + "/cache"); }

std::string substitute(std::string text, const std::vector<std::pair<std::string, std::string>>& names) {
  for (const auto& [from, to] : names) {
    for (std::size_t at = text.find("@" + from + "@"); at != std::string::npos; at = text.find("@" + from + "@"))
      text.replace(at, from.size() + 2, to);
  }
  return text;
}

std::vector<std::vector<double>> trajectory(const std::string& dir) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(tfem_test::read_file(dir + "/trajectory.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    rows.push_back(v);
  }
  return rows;
}

// Runs the template with both name sets and compares the trajectories.
void expect_same_run(const std::string& name, const std::string& model,
                     const std::vector<std::pair<std::string, std::string>>& clashing,
                     const std::vector<std::pair<std::string, std::string>>& plain, const std::string& options) {
  std::vector<std::vector<double>> runs[2];
  for (int i = 0; i < 2; ++i) {
    const std::string file = work + "/" + name + (i ? "_plain" : "_clashing") + ".toml";
    std::ofstream(file) << substitute(model, i ? plain : clashing);
    const std::string out = work + "/" + name + (i ? "_plain" : "_clashing");
    const auto r = sh(tfem + " run " + file + " " + options + " --quiet --out " + out);
    ASSERT_EQ(r.code, 0) << name << (i ? " plain: " : " clashing: ") << r.out;
    runs[i] = trajectory(out);
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  ASSERT_GT(runs[0].size(), 10u);
  double worst = 0;
  for (std::size_t n = 0; n < runs[0].size(); ++n)
    for (std::size_t c = 0; c < runs[0][n].size(); ++c)
      worst = std::fmax(worst, std::fabs(runs[0][n][c] - runs[1][n][c]) / std::fmax(1.0, std::fabs(runs[1][n][c])));
  // Only the order of terms differs: rounding, grown over 100 steps.
  EXPECT_LT(worst, 1e-12) << name;
}

TEST(ModelNames, EmitterAndKeywordNamesAreOrdinaryNames) {
  const std::string hamiltonian = R"toml(
name = "clash"
hamiltonian = "(@p1@^2 + @p2@^2 + @p3@^2 + @p4@^2)/2 + @c1@*(1 - cos(@q1@)) + @c2@*@q2@^2/2 + @c3@*@q3@^4 + @c4@*@q4@^2*@q1@^2"
[parameters]
@c1@ = 9.81
@c2@ = 2.0
@c3@ = 0.5
@c4@ = 0.25
[coordinates]
q = ["@q1@", "@q2@", "@q3@", "@q4@"]
p = ["@p1@", "@p2@", "@p3@", "@p4@"]
[initial]
q = [1, 0.5, 0.2, -0.3]
p = [0, 0.1, 0, 0.2]
)toml";
  expect_same_run("hamiltonian", hamiltonian,
                  {{"q1", "g"}, {"q2", "T"}, {"q3", "hs"}, {"q4", "int"}, {"p1", "P"}, {"p2", "z"}, {"p3", "std"},
                   {"p4", "out"}, {"c1", "R"}, {"c2", "K"}, {"c3", "h"}, {"c4", "double"}},
                  {{"q1", "a"}, {"q2", "b"}, {"q3", "c"}, {"q4", "e"}, {"p1", "pa"}, {"p2", "pb"}, {"p3", "pc"},
                   {"p4", "pe"}, {"c1", "r1"}, {"c2", "r2"}, {"c3", "r3"}, {"c4", "r4"}},
                  "--k 1 --quadrature midpoint --iteration simplified-newton --h 0.01 --T 1");
  // The natural form with n > 3 and a q-dependent M: its kernels have locals p, v, i, Md, ...
  const std::string natural = R"toml(
name = "clash_natural"
[coordinates]
q = ["@q1@", "@q2@", "@q3@", "@q4@"]
p = ["@p1@", "@p2@", "@p3@", "@p4@"]
[natural]
mass_matrix = [["2 + cos(@q2@)", "0.1", "0", "0"], ["0.1", "2", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1 + @q4@^2"]]
potential = "@q1@^2 + @q2@^2 + @q3@^2 + @q4@^2 + @q1@*@q3@^3"
[initial]
q = [0.3, 0.2, 0.1, 0.4]
p = [0, 0.5, 0.2, 0]
)toml";
  expect_same_run("natural", natural,
                  {{"q1", "p"}, {"q2", "v"}, {"q3", "i"}, {"q4", "Md"}, {"p1", "w0"}, {"p2", "dM1"}, {"p3", "llt"},
                   {"p4", "Hqq"}},
                  {{"q1", "a"}, {"q2", "b"}, {"q3", "c"}, {"q4", "e"}, {"p1", "pa"}, {"p2", "pb"}, {"p3", "pc"},
                   {"p4", "pe"}},
                  "--k 1 --quadrature midpoint --iteration newton --h 0.01 --T 1");
}

}  // namespace
