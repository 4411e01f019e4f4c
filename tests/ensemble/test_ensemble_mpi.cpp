// `mpirun -np 2 tfem ensemble` end to end: rank 0 hands out members to both ranks and
// writes the bytes one process writes; a rank killed midway makes the run exit non-zero
// naming the members not computed, and the same command with --resume completes it to the
// same bytes. 2 ranks of 1 thread each, oversubscribed if need be (the CI machine has 2 cores).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <unistd.h>

#include "../support/command.hpp"
#include "ensemble_csv.hpp"

namespace {

const std::string tfem = TFEM_BINARY, src = TFEM_SOURCE_DIR, work = TFEM_TEST_WORK_DIR, mpiexec = TFEM_TEST_MPIEXEC;

tfem_test::command_result sh(const std::string& cmd) { return tfem_test::run_command(cmd, src, work + "/cache"); }

// OpenMPI refuses root without being told twice (CI containers run as root), and 2 ranks
// on a machine with fewer free slots need --oversubscribe.
std::string mpirun(int ranks) {
  const std::string root = geteuid() == 0 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " : "";
  return root + mpiexec + " --oversubscribe -np " + std::to_string(ranks) + " -x TFEM_ENSEMBLE_TEST_KILL ";
}

// The double pendulum released at rest with the energy-exact discrete gradient (47):
// regular members near (0, 0), chaotic ones (more iterations per step) further out, so
// that the ranks' members differ in cost.
const std::string ensemble =
    " ensemble models/double_pendulum.toml --quadrature discrete-gradient --h 0.02 --T 5 --grid q1=-3:3:8,q2=-3:3:6 "
    "--threads 1";

std::string one_process_csv() {
  const std::string dir = work + "/mpi_one_process";
  const auto r = sh(tfem + ensemble + " --quiet --out " + dir);
  EXPECT_EQ(r.code, 0) << r.out;
  return tfem_test::read_file(dir + "/ensemble.csv");
}

#define SKIP_WITHOUT_MPI() \
  if (mpiexec.empty()) GTEST_SKIP() << "tfem was configured without MPI (CMake found none): no mpirun tests"

TEST(EnsembleMpi, TwoRanksWriteTheBytesOfOneProcess) {
  SKIP_WITHOUT_MPI();
  const std::string dir = work + "/mpi_two_ranks";
  const auto r = sh("TFEM_ENSEMBLE_TEST_KILL= " + mpirun(2) + tfem + ensemble + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  // Both ranks ran members: rank 0 n0 of them, the other rank the remaining 48 - n0 > 0.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("ranks              2: rank 0 ran ([0-9]+) members, the other ranks ([0-9]+)")))
      << r.out;
  EXPECT_EQ(std::stoi(m[1]) + std::stoi(m[2]), 48);
  EXPECT_GT(std::stoi(m[2]), 0);
  const std::string csv = tfem_test::read_file(dir + "/ensemble.csv");
  EXPECT_EQ(tfem_test::count_lines(csv), 1 + 48);
  EXPECT_EQ(csv, one_process_csv());
  const auto rows = tfem_test::read_rows(dir + "/ensemble.csv");
  ASSERT_EQ(rows.size(), 48u);
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("status"), "ok");
    EXPECT_EQ(row.at("steps"), "250");
    EXPECT_LT(tfem_test::number(row, "max_abs_dH"), 1e-12);  // energy-exact to round-off (measured 7.5e-14, |H0| <= 29)
  }
}

// Rank 1 kills itself (SIGKILL) once it has sent 2 rows and holds more; mpirun then stops
// rank 0 (SIGTERM), which names the members missing. --resume (again on 2 ranks) runs
// exactly those.
TEST(EnsembleMpi, KilledRankIsNamedAndResumeCompletesTheSameBytes) {
  SKIP_WITHOUT_MPI();
  const std::string dir = work + "/mpi_killed";
  std::filesystem::remove_all(dir);
  const auto k = sh("TFEM_ENSEMBLE_TEST_KILL=1:2 " + mpirun(2) + tfem + ensemble + " --out " + dir);
  EXPECT_NE(k.code, 0) << k.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(k.out, m,
                                std::regex("tfem: ensemble: stopped \\(signal 15\\): ([0-9]+) of 48 members not "
                                           "computed: ([-0-9, ]+); the ([0-9]+) rows finished are in (.*)ensemble.journal")))
      << k.out;
  const int missing = std::stoi(m[1]);
  EXPECT_GE(missing, 1);
  EXPECT_EQ(std::stoi(m[3]), 48 - missing);
  EXPECT_FALSE(std::filesystem::exists(dir + "/ensemble.csv"));
  const auto r = sh("TFEM_ENSEMBLE_TEST_KILL= " + mpirun(2) + tfem + ensemble + " --resume --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("running the other " + std::to_string(missing) + " (members " + std::string(m[2]) + ")"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("resumed            " + std::to_string(48 - missing) + " members from the journal, ran " +
                       std::to_string(missing)),
            std::string::npos)
      << r.out;
  EXPECT_EQ(tfem_test::read_file(dir + "/ensemble.csv"), one_process_csv());
}

}  // namespace
