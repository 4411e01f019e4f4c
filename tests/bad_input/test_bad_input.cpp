// Bad input end to end (every file in this folder names its error) and determinism of `tfem run`.
//
// Every tests/bad_input/*.toml is one malformed model; its leading comment lines say
// what must happen:
//   # expect: <fragment>     required: the error line contains it
//   # key: <key>             the line contains "<file>: <key>: " (file cases)
//   # command: <args>        default "gen {file} -o /dev/null"; {file} is the case's
//                            path relative to the source tree, {work} a scratch dir
//   # names-file: no (why)   the error does not name the file (a run-time fault)
//   # timeout: <seconds>     default 20 for gen, 300 for run (run compiles a stepper)
//   # known-bug: <why>       a bug outside model.cpp/derive.cpp: the line is right except
//                            for the "<file>: <key>: " part; the case is then skipped with
//                            the reason (and passes once the bug is fixed)
// tests/bad_input/command_lines.txt lists bad command lines as "<args> ==> <fragment>"
// [" ==> known-bug: <why>"]: a known-bug command line is skipped while it fails the
// checks, but must still exit normally (no signal, no timeout).
// Each case runs the real `tfem` under `timeout` and must give exit status 2 (not 0,
// not a signal, not a timeout) and exactly one line "tfem: error: ...".
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

#include "../support/command.hpp"

namespace {

const std::string tfem = TFEM_BINARY;
const std::string src = TFEM_SOURCE_DIR;
const std::string work = TFEM_TEST_WORK_DIR;
const std::string corpus_dir = "tests/bad_input";  // relative to src: error lines name it so

using result = tfem_test::command_result;  // code 124 on timeout

result sh(const std::string& args, int timeout_seconds) {
  return tfem_test::run_command("timeout -k 5 " + std::to_string(timeout_seconds) + " " + tfem + " " + args + " </dev/null",
                                src, work + "/cache");
}

std::string slurp(const std::string& path) { return tfem_test::read_file(path); }

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// The assertions shared by every case: status 2 and one line "tfem: error: ... <fragment> ...".
void expect_one_line_error(const result& r, const std::string& fragment, const std::string& what) {
  EXPECT_EQ(r.code, 2) << what << "\n" << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << what << "\n" << r.out;
  EXPECT_TRUE(!r.out.empty() && r.out.back() == '\n') << what << "\n" << r.out;
  EXPECT_EQ(r.out.rfind("tfem: error: ", 0), 0u) << what << "\n" << r.out;
  EXPECT_NE(r.out.find(fragment), std::string::npos) << what << ": expected '" << fragment << "'\n" << r.out;
}

// ---- model files ---------------------------------------------------------------------

struct file_case {
  std::string name, path, expect, key, command, known_bug;
  bool names_file = true;
  int timeout = 20;
};

std::vector<file_case> file_cases() {
  std::vector<file_case> cases;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(src) / corpus_dir))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    file_case c;
    c.name = f.stem().string();
    c.path = corpus_dir + "/" + f.filename().string();
    c.command = "gen {file} -o /dev/null";
    std::ifstream in(f, std::ios::binary);
    std::string line;
    bool timeout_given = false;
    while (std::getline(in, line) && line.rfind("#", 0) == 0) {
      auto directive = [&](const std::string& d) { return line.rfind("# " + d + ":", 0) == 0; };
      const std::string value = trim(line.substr(line.find(':') + 1));
      if (directive("expect")) c.expect = value;
      else if (directive("key")) c.key = value;
      else if (directive("command")) c.command = value;
      else if (directive("known-bug")) c.known_bug = value;
      else if (directive("names-file")) c.names_file = value.rfind("no", 0) != 0;
      else if (directive("timeout")) { c.timeout = std::stoi(value); timeout_given = true; }
    }
    if (!timeout_given && c.command.rfind("run", 0) == 0) c.timeout = 300;
    cases.push_back(c);
  }
  return cases;
}

void check_file_case(const file_case& c) {
  ASSERT_FALSE(c.expect.empty()) << c.path << ": no '# expect:' line";
  const std::string args = replace_all(replace_all(c.command, "{file}", c.path), "{work}", work);
  const auto r = sh(args, c.timeout);
  expect_one_line_error(r, c.expect, args);
  if (c.names_file) {
    const std::string where = c.path + ": " + (c.key.empty() ? "" : c.key + ": ");
    if (!c.known_bug.empty() && r.out.find("tfem: error: " + where) == std::string::npos)
      GTEST_SKIP() << "known bug: " << c.known_bug << "\n" << r.out;
    EXPECT_NE(r.out.find("tfem: error: " + where), std::string::npos) << args << ": expected '" << where << "'\n" << r.out;
  }
}


// ---- command lines ------------------------------------------------------------------

struct command_case {
  int line = 0;
  std::string args, expect, known_bug;
};

std::vector<command_case> command_cases() {
  std::vector<command_case> cases;
  std::ifstream in(fs::path(src) / corpus_dir / "command_lines.txt");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto sep = line.find(" ==> ");
    command_case c;
    c.line = n;
    c.args = trim(line.substr(0, sep));
    c.expect = sep == std::string::npos ? "" : trim(line.substr(sep + 5));
    const auto bug = c.expect.find(" ==> known-bug:");
    if (bug != std::string::npos) {
      c.known_bug = trim(c.expect.substr(bug + 15));
      c.expect = trim(c.expect.substr(0, bug));
    }
    cases.push_back(c);
  }
  return cases;
}

void check_command_case(const command_case& c) {
  ASSERT_FALSE(c.expect.empty()) << "command_lines.txt:" << c.line << ": no ' ==> <fragment>'";
  const std::string args = replace_all(c.args, "{work}", work);
  // The commands that may compile a runner first.
  const int timeout = args.rfind("run", 0) == 0 || args.rfind("ensemble", 0) == 0 ? 300 : 20;
  const auto r = sh(args, timeout);
  const std::string what = "command_lines.txt:" + std::to_string(c.line) + ": " + args;
  if (!c.known_bug.empty()) {
    ASSERT_LT(r.code, 124) << what << ": a signal or a timeout\n" << r.out;
    const bool ok = r.code == 2 && std::count(r.out.begin(), r.out.end(), '\n') == 1 &&
                    r.out.rfind("tfem: error: ", 0) == 0 && r.out.find(c.expect) != std::string::npos;
    if (!ok) GTEST_SKIP() << "known bug: " << c.known_bug << "\n" << what << " -> status " << r.code << "\n" << r.out;
  }
  expect_one_line_error(r, c.expect, what);
}


// ---- files that cannot be in the corpus ---------------------------------------------

TEST(BadInputFiles, DirectoryInsteadOfModelFile) {
  const std::string dir = work + "/a_directory.toml";
  fs::create_directories(dir);
  const auto r = sh("gen " + dir + " -o /dev/null", 20);
  expect_one_line_error(r, dir + ": is a directory", "gen " + dir);
}

TEST(BadInputFiles, NonexistentModelFile) {
  const std::string path = work + "/does_not_exist.toml";
  const auto r = sh("gen " + path + " -o /dev/null", 20);
  expect_one_line_error(r, path + ": cannot open the file for reading", "gen " + path);
}

TEST(BadInputFiles, FileWithoutReadPermission) {
  // root reads a file whatever its mode, so this can only be tested as another user.
  if (geteuid() == 0) GTEST_SKIP() << "running as root: a file without read permission is readable";
  const std::string path = work + "/unreadable.toml";
  fs::copy_file(src + "/models/pendulum.toml", path, fs::copy_options::overwrite_existing);
  ::chmod(path.c_str(), 0);
  const auto r = sh("gen " + path + " -o /dev/null", 20);
  ::chmod(path.c_str(), 0644);
  expect_one_line_error(r, path + ": cannot open the file for reading", "gen " + path);
}

// ---- determinism ---------------------------------------------------------------------

TEST(BadInputDeterminism, TwoRunsOfTheSameSceneGiveByteIdenticalTrajectories) {
  const std::string scene = "run models/pendulum.toml --k 2 --quadrature gauss:2 --h 0.05 --T 8 --quiet --out ";
  const std::string a = work + "/determinism_a", b = work + "/determinism_b";
  fs::remove_all(a);
  fs::remove_all(b);
  const auto first = sh(scene + a, 300);
  ASSERT_EQ(first.code, 0) << first.out;
  const auto second = sh(scene + b, 300);
  ASSERT_EQ(second.code, 0) << second.out;
  const std::string csv_a = slurp(a + "/trajectory.csv"), csv_b = slurp(b + "/trajectory.csv");
  ASSERT_EQ(std::count(csv_a.begin(), csv_a.end(), '\n'), 1 + 161);  // header, t_0 .. t_160
  EXPECT_TRUE(csv_a == csv_b) << "trajectory.csv differs between two runs of the same scene";
  // The generator itself is deterministic too (the cache key is the header's content).
  const std::string h1 = work + "/determinism_1.hpp", h2 = work + "/determinism_2.hpp";
  ASSERT_EQ(sh("gen models/pendulum.toml --k 2 --quadrature gauss:2 -o " + h1, 60).code, 0);
  ASSERT_EQ(sh("gen models/pendulum.toml --k 2 --quadrature gauss:2 -o " + h2, 60).code, 0);
  EXPECT_TRUE(slurp(h1) == slurp(h2));
}

// One test per case, named BadInputFile.<file stem> and BadInputCommandLine.line_<N>
// (registered by hand: value-parameterised tests would put GetParam() dumps in ctest's names).
template <class Case>
class case_test : public testing::Test {
 public:
  case_test(Case c, void (*check)(const Case&)) : c_(std::move(c)), check_(check) {}
  void TestBody() override { check_(c_); }

 private:
  Case c_;
  void (*check_)(const Case&);
};

template <class Case>
void register_case(const char* suite, const std::string& name, const Case& c, void (*check)(const Case&)) {
  testing::RegisterTest(suite, name.c_str(), nullptr, nullptr, __FILE__, __LINE__,
                        [c, check]() -> testing::Test* { return new case_test<Case>(c, check); });
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  for (const auto& c : file_cases()) register_case("BadInputFile", c.name, c, check_file_case);
  for (const auto& c : command_cases())
    register_case("BadInputCommandLine", "line_" + std::to_string(c.line), c, check_command_case);
  return RUN_ALL_TESTS();
}
