// No silent failure: each fault is injected through a real model and a generated
// stepper, and `tfem run` must stop with exit status 2, a one-line reason with time,
// step, iteration count and residual norm, the trajectory written so far, and the
// reason in summary.json. The optional retry with halved steps is counted.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/command.hpp"

namespace {

const std::string tfem = TFEM_BINARY, src = TFEM_SOURCE_DIR, work = TFEM_TEST_WORK_DIR;

using result = tfem_test::command_result;
result sh(const std::string& cmd) { return tfem_test::run_command(cmd, src, work + "/cache"); }
std::string slurp(const std::string& path) { return tfem_test::read_file(path); }
int lines(const std::string& s) { return tfem_test::count_lines(s); }

void expect_fault(const std::string& model, const std::string& extra, const std::string& reason) {
  const std::string dir = work + "/" + model;
  std::filesystem::remove_all(dir);
  const auto r = sh(tfem + " run tests/faults/" + model + ".toml --quiet --out " + dir + " " + extra);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  for (const char* part : {"at t = ", "(step ", "iteration", "residual norm"})
    EXPECT_NE(r.out.find(part), std::string::npos) << "'" << part << "' missing in: " << r.out;
  EXPECT_NE(r.out.find(reason), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_NE(j["status"].get<std::string>().find(reason), std::string::npos) << j.dump();
  EXPECT_GE(lines(slurp(dir + "/trajectory.csv")), 2) << "header and at least t_0 are kept";
}

TEST(Faults, NonFiniteDerivativeIsReported) { expect_fault("nan_derivative", "", "non-finite value"); }

TEST(Faults, SingularMassMatrixIsReported) { expect_fault("singular_mass_matrix", "", "singular mass matrix"); }

TEST(Faults, SingularTangentIsReported) { expect_fault("singular_tangent", "", "singular Newton tangent"); }

TEST(Faults, NewtonNonConvergenceIsReported) {
  expect_fault("../../models/pendulum", "--k 1 --quadrature midpoint --h 2 --T 8", "Newton did not converge");
}

TEST(Faults, RetryWithHalvedStepsRecoversAndIsCounted) {
  const std::string dir = work + "/retry";
  const auto r = sh(tfem + " run models/pendulum.toml --k 1 --quadrature midpoint --h 2 --T 8 --retry-halvings 4 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GT(j["step_halvings"].get<int>(), 0);
  // Off by default: the same run without retries fails (NewtonNonConvergenceIsReported).
  const auto csv = slurp(dir + "/trajectory.csv");
  EXPECT_GT(lines(csv), 5);
}

}  // namespace
