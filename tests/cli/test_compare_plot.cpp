// `tfem compare` (several schemes on one scene: table, reference error, energy plot) and
// `tfem plot` (PNGs of one run), end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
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

bool is_png(const std::string& path) { return tfem_test::read_file(path).rfind("\x89PNG", 0) == 0; }

// compare.csv as rows of named cells (no commas inside the cells used here).
std::vector<std::map<std::string, std::string>> read_table(const std::string& path) {
  std::istringstream in(tfem_test::read_file(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream rs(line);
    std::map<std::string, std::string> row;
    std::size_t i = 0;
    for (std::string c; std::getline(rs, c, ',') && i < names.size(); ++i) row[names[i]] = c;
    rows.push_back(row);
  }
  return rows;
}

// Pendulum, h = 0.1 to T = 2: the midpoint rule (order 2, energy error ~1e-3), the exact
// integrals (26) (energy to round-off) and cG(2) gauss:2 (order 4), against cG(3) gauss:3
// at h/16. The orders show in the final errors, the conservation in max |dH|.
TEST(Compare, TableReferenceErrorAndEnergyPlot) {
  const std::string dir = work + "/compare";
  fs::remove_all(dir);
  const auto r = sh(tfem + " compare models/pendulum.toml --schemes midpoint,exact,k=2:gauss:2 --h 0.1 --T 2"
                           " --reference k=3:gauss:3 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_table(dir + "/compare.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("scheme"), "\"midpoint\"");
  EXPECT_EQ(rows[2].at("scheme"), "\"k=2:gauss:2\"");
  for (const auto& row : rows) EXPECT_EQ(row.at("status"), "\"ok\"");
  const double dH_midpoint = std::stod(rows[0].at("max_abs_dH")), dH_exact = std::stod(rows[1].at("max_abs_dH"));
  EXPECT_GT(dH_midpoint, 1e-4);
  EXPECT_LT(dH_exact, 1e-13);
  const double e_midpoint = std::stod(rows[0].at("final_error")), e_gauss2 = std::stod(rows[2].at("final_error"));
  EXPECT_GT(e_midpoint, 1e-4);
  EXPECT_LT(e_gauss2, 1e-2 * e_midpoint);
  EXPECT_GT(std::stod(rows[2].at("ns_per_step")), 0.0);
  // compare.md is a well-formed Markdown table: as many "---" as cells in a row.
  std::istringstream md(tfem_test::read_file(dir + "/compare.md"));
  std::string line, rule_line, row_line;
  while (std::getline(md, line)) {
    if (line.rfind("| ---", 0) == 0) rule_line = line;
    else if (line.rfind("| midpoint", 0) == 0) row_line = line;
  }
  auto count = [](const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(rule_line, "---"), count(row_line, "|") - 1) << rule_line << "\n" << row_line;
  EXPECT_TRUE(is_png(dir + "/energy.png")) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/midpoint/trajectory.csv"));
  EXPECT_TRUE(fs::exists(dir + "/k_2_gauss_2/summary.json"));
}

TEST(Compare, BadSchemeListIsOneLine) {
  const auto r = sh(tfem + " compare models/pendulum.toml --schemes midpoint,simpson --out " + work + "/compare_bad");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("tfem: error: --schemes: 'simpson': unknown quadrature"), std::string::npos) << r.out;
}

// Kepler has an invariant (the angular momentum): four PNGs.
TEST(Plot, WritesThePngsOfARun) {
  const std::string dir = work + "/plot_kepler";
  const auto run = sh(tfem + " run models/kepler.toml --T 5 --quiet --out " + dir);
  ASSERT_EQ(run.code, 0) << run.out;
  const auto r = sh(tfem + " plot " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* png : {"coordinates.png", "phase.png", "energy.png", "invariants.png"})
    EXPECT_TRUE(is_png(dir + "/" + png)) << png;
  const auto missing = sh(tfem + " plot " + work + "/no_such_run");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("trajectory.csv: cannot open"), std::string::npos) << missing.out;
}

}  // namespace
