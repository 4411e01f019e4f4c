// `tfem ensemble` end to end: the finite-time Lyapunov indicator (FTLI) of orbits whose
// behaviour is known, one compiled stepper on 1 and 2 threads writing the same bytes, and
// a member that fails (a NaN initial value, a Newton failure) reported in its row while
// the others are exactly what a single `tfem run` of the same inputs gives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/command.hpp"
#include "ensemble_csv.hpp"

namespace {

using tfem_test::fields;
using tfem_test::number;
using tfem_test::read_rows;
using tfem_test::row;

const std::string tfem = TFEM_BINARY, src = TFEM_SOURCE_DIR, work = TFEM_TEST_WORK_DIR;

tfem_test::command_result sh(const std::string& cmd) { return tfem_test::run_command(cmd, src, work + "/cache"); }

// The harmonic oscillator's flow is a rotation, and so is each midpoint step of it: the
// distance of two trajectories is constant, the exponent 0. With h = 1/8 and tau = 1 every
// node time and step is exact in binary, so the only error is the rounding of the offset
// z + d0 u and of the difference at each segment's end, about eps |z| / d0 = 4.4e-8 in
// log(d / d0) at |z| = 2 per segment: 64 segments over T = 64 give |FTLI| <= 4.4e-8 even if
// every rounding went the same way (measured: 1e-9).
TEST(Ensemble, HarmonicOscillatorIndicatorIsZero) {
  const std::string dir = work + "/oscillator";
  const auto r = sh(tfem + " ensemble tests/ensemble/harmonic_oscillator.toml --grid q=-2:2:5,p=-1:1:2 --h 0.125 --T 64 "
                           "--lyapunov-tau 1 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ensemble of 10 members (q, p from --grid), 0 failed"), std::string::npos) << r.out;
  const auto rows = read_rows(dir + "/ensemble.csv");
  ASSERT_EQ(rows.size(), 10u);
  for (const auto& m : rows) {
    EXPECT_EQ(m.at("status"), "ok");
    EXPECT_EQ(m.at("steps"), "512");
    EXPECT_LE(std::fabs(number(m, "ftli")), 4.4e-8) << m.at("q") << " " << m.at("p");
  }
  // The first name varies slowest: (q, p) = (-2, -1), (-2, 1), (-1, -1), ...
  EXPECT_EQ(rows[1].at("q"), "-2");
  EXPECT_EQ(rows[1].at("p"), "1");
  EXPECT_EQ(rows[2].at("q"), "-1");
  EXPECT_EQ(rows[2].at("p"), "-1");
}

// Henon-Heiles at the model's E0 = 1/8: the model's own start (q2 = 0.1) lies on an
// invariant torus, where neighbours separate linearly in t and the FTLI is about
// log(t) / T (measured 0.009, 0.005, 0.003 at T = 500, 1000, 2000); q2 = -0.2 (p1 from the
// same formula, so H = 0.148) lies in the chaotic sea, FTLI 0.080, 0.090, 0.082 at the
// same T: a positive exponent, not a transient. At T = 1000 the two differ by a factor 18;
// the thresholds leave a factor 2 to each.
TEST(Ensemble, ChaoticHenonHeilesOrbitHasAPositiveIndicator) {
  const std::string dir = work + "/henon_heiles", samples = work + "/henon_heiles_samples.csv";
  tfem_test::write_file(samples, "q2\n0.1\n-0.2\n");
  const auto r = sh(tfem + " ensemble models/henon_heiles.toml --samples " + samples + " --T 1000 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_rows(dir + "/ensemble.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_LT(number(rows[0], "ftli"), 0.01);
  EXPECT_GT(number(rows[0], "ftli"), 0.0);
  EXPECT_GT(number(rows[1], "ftli"), 0.05);
  // Energy-exact for a cubic H (gauss:2, cG(1)): the drift is round-off.
  for (const auto& m : rows) EXPECT_LT(number(m, "relative_max_abs_dH"), 1e-13);
}

// Members run in any order on any thread; the file is written in member order from
// results that depend on the member only.
TEST(Ensemble, OneAndTwoThreadsWriteTheSameCsv) {
  const std::string one = work + "/threads_1", two = work + "/threads_2";
  for (const auto& [dir, threads] : {std::pair{one, "1"}, std::pair{two, "2"}}) {
    const auto r = sh(tfem + " ensemble models/henon_heiles.toml --grid q2=-0.2:0.2:4,p2=-0.1:0.1:4 --T 100 --threads " +
                      threads + " --out " + dir);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(std::string("threads            ") + threads), std::string::npos) << r.out;
  }
  const std::string a = tfem_test::read_file(one + "/ensemble.csv"), b = tfem_test::read_file(two + "/ensemble.csv");
  EXPECT_EQ(tfem_test::count_lines(a), 1 + 16);
  EXPECT_EQ(a, b);
}

// A NaN initial value fails before any step, a start above the escape energy fails in
// the iteration; each is reported in its row, the run goes on, and the exit status is 3.
// The other members are, to the last digit, what `tfem run` gives for the same inputs.
TEST(Ensemble, FailedMembersAreReportedAndTheOthersMatchSingleRuns) {
  const std::string dir = work + "/faults", samples = work + "/faults_samples.csv";
  tfem_test::write_file(samples, "# q2, p2 and the energy of the start\nq2,p2,E0\n0.1,0,0.125\nnan,0,0.125\n"
                                 "0.3,0,0.1666666666666666\n-0.2,0.05,0.125\n");
  const std::string scheme = " models/henon_heiles.toml --T 200 --quiet";
  const auto r = sh(tfem + " ensemble" + scheme + " --samples " + samples + " --out " + dir);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("2 of 4 members failed"), std::string::npos) << r.out;
  const auto rows = read_rows(dir + "/ensemble.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].at("status"), "failed: initial value q2 = nan is not finite");
  EXPECT_EQ(rows[1].at("steps"), "");
  EXPECT_EQ(rows[2].at("status").rfind("failed: Newton did not converge at t = ", 0), 0u) << rows[2].at("status");
  for (const int m : {0, 3}) {
    const row& e = rows[std::size_t(m)];
    EXPECT_EQ(e.at("status"), "ok");
    const std::string single = work + "/faults_single_" + std::to_string(m);
    const auto s = sh(tfem + " run" + scheme + " --set E0=" + e.at("E0") + " --initial q2=" + e.at("q2") +
                      ",p2=" + e.at("p2") + " --out " + single);
    ASSERT_EQ(s.code, 0) << s.out;
    const auto j = nlohmann::json::parse(tfem_test::read_file(single + "/summary.json"));
    EXPECT_EQ(number(e, "steps"), j["steps"].get<double>());
    EXPECT_EQ(number(e, "H0"), j["H0"].get<double>());
    EXPECT_EQ(number(e, "H_final"), j["H_final"].get<double>());
    EXPECT_EQ(number(e, "max_abs_dH"), j["max_abs_dH"].get<double>());
    EXPECT_EQ(number(e, "section_events"), j["events"]["section"].get<double>());
    const std::string csv = tfem_test::read_file(single + "/trajectory.csv");
    const auto last = fields(csv.substr(csv.rfind('\n', csv.size() - 2) + 1, csv.size() - csv.rfind('\n', csv.size() - 2) - 2));
    ASSERT_EQ(last.size(), 6u);  // t, q1, q2, p1, p2, H
    EXPECT_EQ(e.at("t_end"), last[0]);
    EXPECT_EQ(e.at("q1_final"), last[1]);
    EXPECT_EQ(e.at("q2_final"), last[2]);
    EXPECT_EQ(e.at("p1_final"), last[3]);
    EXPECT_EQ(e.at("p2_final"), last[4]);
  }
}

}  // namespace

namespace {

// tfem plot --map: each member of a grid one pixel of map.png, its colour the ftli column.
TEST(Ensemble, MapShowsEveryMembersIndicator) {
  const std::string dir = work + "/map";
  const auto r = sh(tfem + " ensemble models/henon_heiles.toml --grid q2=-0.2:0.2:3,p2=-0.1:0.1:2 --T 50 --quiet --out " +
                    dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto p = sh(tfem + " plot " + dir + " --map q2:p2");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("map.png (3 x 2 members"), std::string::npos) << p.out;
  EXPECT_EQ(tfem_test::read_file(dir + "/map.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
  // map.dat: one scan line per p2, q2 fastest; the members in the grid's order are q2 slowest.
  const auto rows = read_rows(dir + "/ensemble.csv");
  std::istringstream dat(tfem_test::read_file(dir + "/map.dat"));
  std::string line;
  std::vector<std::vector<double>> points;
  while (std::getline(dat, line))
    if (!line.empty() && line[0] != '#') {
      std::istringstream in(line);
      double x, y, f;
      in >> x >> y >> f;
      points.push_back({x, y, f});
    }
  ASSERT_EQ(points.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const row& m = rows[(i % 3) * 2 + i / 3];
    EXPECT_EQ(points[i][0], number(m, "q2"));
    EXPECT_EQ(points[i][1], number(m, "p2"));
    EXPECT_EQ(points[i][2], number(m, "ftli"));
  }
  const auto bad = sh(tfem + " plot " + dir + " --map q2:E0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--map: 'E0' is not an input column of"), std::string::npos) << bad.out;
}

}  // namespace

namespace {

// --events: every member's located events in events.csv, as many as its row counts;
// tfem plot --section on the folder draws them, one panel per value of the first input.
TEST(Ensemble, EventsOfEveryMemberAndTheirSections) {
  const std::string dir = work + "/sections";
  std::filesystem::remove_all(dir);
  const auto r = sh(tfem + " ensemble models/henon_heiles.toml --grid E0=0.08:0.12:2,q2=0:0.1:2 --T 50 --events "
                           "--lyapunov-tau 0 --quiet --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = read_rows(dir + "/ensemble.csv");
  ASSERT_EQ(rows.size(), 4u);
  std::istringstream events(tfem_test::read_file(dir + "/events.csv"));
  std::string line;
  std::getline(events, line);
  EXPECT_EQ(line, "member,E0,q2,event,t,q1,q2,p1,p2");
  std::vector<int> counted(4, 0);
  double t_last = -1;
  int member_last = 0;
  while (std::getline(events, line)) {
    const auto f = fields(line);
    ASSERT_EQ(f.size(), 9u) << line;
    const int m = std::stoi(f[0]);
    ASSERT_GE(m, 1);
    ASSERT_LE(m, 4);
    ++counted[std::size_t(m - 1)];
    EXPECT_EQ(f[1], rows[std::size_t(m - 1)].at("E0"));
    EXPECT_EQ(f[3], "section");
    EXPECT_NEAR(std::stod(f[5]), 0.0, 1e-10) << line;  // on the section q1 = 0
    if (m == member_last) EXPECT_GT(std::stod(f[4]), t_last);  // in time order
    EXPECT_GE(m, member_last);                                 // members in order
    member_last = m;
    t_last = std::stod(f[4]);
  }
  for (std::size_t m = 0; m < 4; ++m) {
    EXPECT_GT(counted[m], 3);
    EXPECT_EQ(double(counted[m]), number(rows[m], "section_events"));
  }
  EXPECT_EQ(rows[0].at("ftli"), "");  // --lyapunov-tau 0: none
  const auto p = sh(tfem + " plot " + dir + " --section q2:p2");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("sections.png (2 panels"), std::string::npos) << p.out;
  EXPECT_EQ(tfem_test::read_file(dir + "/sections.png").substr(0, 4), "\x89PNG");
}

}  // namespace

namespace {

// The journal's records: one line "row MEMBER FAILED BYTES BYTES" per finished member.
int journal_rows(const std::string& path) {
  std::istringstream in(tfem_test::read_file(path));
  int rows = 0;
  for (std::string line; std::getline(in, line);) rows += line.rfind("row ", 0) == 0 ? 1 : 0;
  return rows;
}

const std::string resumable = " ensemble models/henon_heiles.toml --grid q2=-0.2:0.2:6,p2=-0.1:0.1:4 --T 100";

// A run killed with SIGKILL (nothing of it can react) after its 5th row: the journal holds
// those 5 rows and no ensemble.csv is left; the same command with --resume runs the other
// 19 only and writes the bytes an uninterrupted run writes.
TEST(Ensemble, KilledRunResumesToTheSameBytes) {
  const std::string whole = work + "/resume_whole", killed = work + "/resume_killed";
  const auto w = sh(tfem + resumable + " --threads 2 --quiet --out " + whole);
  ASSERT_EQ(w.code, 0) << w.out;
  std::filesystem::remove_all(killed);
  const auto k = sh("TFEM_ENSEMBLE_TEST_KILL=0:5 " + tfem + resumable + " --threads 2 --quiet --out " + killed);
  EXPECT_EQ(k.code, 128 + 9) << k.out;  // SIGKILL
  EXPECT_FALSE(std::filesystem::exists(killed + "/ensemble.csv"));
  EXPECT_EQ(journal_rows(killed + "/ensemble.journal"), 5);
  const auto r = sh(tfem + resumable + " --threads 2 --resume --out " + killed);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("5 of 24 members done, running the other 19"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resumed            5 members from the journal, ran 19"), std::string::npos) << r.out;
  const std::string a = tfem_test::read_file(whole + "/ensemble.csv"), b = tfem_test::read_file(killed + "/ensemble.csv");
  EXPECT_EQ(tfem_test::count_lines(a), 1 + 24);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(std::filesystem::exists(killed + "/ensemble.journal"));  // complete: the journal goes
  const auto rows = read_rows(killed + "/ensemble.csv");
  ASSERT_EQ(rows.size(), 24u);
  for (const auto& m : rows) {
    EXPECT_EQ(m.at("status"), "ok");
    EXPECT_EQ(m.at("steps"), "1000");
    EXPECT_LT(number(m, "relative_max_abs_dH"), 1e-13);  // gauss:2 is energy-exact for the cubic H
  }
}

// --resume of another command is an error that names the journal and what differs, and
// leaves the journal as it was; without a journal there is nothing to resume.
TEST(Ensemble, ResumeOfAnotherEnsembleIsAnError) {
  const std::string dir = work + "/resume_mismatch";
  std::filesystem::remove_all(dir);
  const auto k = sh("TFEM_ENSEMBLE_TEST_KILL=0:3 " + tfem + resumable + " --threads 1 --quiet --out " + dir);
  ASSERT_EQ(k.code, 128 + 9) << k.out;
  const std::string journal = dir + "/ensemble.journal", before = tfem_test::read_file(journal);
  const auto t = sh(tfem + " ensemble models/henon_heiles.toml --grid q2=-0.2:0.2:6,p2=-0.1:0.1:4 --T 50 --resume --out " +
                    dir);
  EXPECT_EQ(t.code, 2) << t.out;
  EXPECT_NE(t.out.find("tfem: error: " + journal + ": --resume: not the same ensemble: the options differ (journal: '"),
            std::string::npos)
      << t.out;
  const auto g = sh(tfem + " ensemble models/henon_heiles.toml --grid q2=-0.2:0.2:6,p2=-0.1:0.2:4 --T 100 --resume --out " +
                    dir);
  EXPECT_EQ(g.code, 2) << g.out;
  EXPECT_NE(g.out.find("not the same ensemble: the members' values differ"), std::string::npos) << g.out;
  const auto c = sh(tfem + " ensemble models/henon_heiles.toml --grid q2=-0.2:0.2:5,p2=-0.1:0.1:4 --T 100 --resume --out " +
                    dir);
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find("not the same ensemble: it has 24 members, this command 20"), std::string::npos) << c.out;
  EXPECT_EQ(tfem_test::read_file(journal), before);
  const auto none = sh(tfem + resumable + " --resume --out " + work + "/resume_nothing");
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find("resume_nothing/ensemble.journal: --resume: cannot open"), std::string::npos) << none.out;
}

}  // namespace
