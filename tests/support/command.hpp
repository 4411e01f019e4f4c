// Running shell commands (the tfem binary) from the end-to-end tests: in the source
// tree, with the tests' own stepper cache, stdout and stderr together.
#pragma once
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace tfem_test {

struct command_result {
  int code;         // exit status; 128 + N for a signal N (as timeout(1) reports it)
  std::string out;  // stdout and stderr together
};

inline command_result run_command(const std::string& command, const std::string& source_dir,
                                  const std::string& cache_dir) {
  const std::string full = "cd '" + source_dir + "' && TFEM_CACHE_DIR='" + cache_dir + "' " + command + " 2>&1";
  FILE* p = popen(full.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0), out};
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace tfem_test
