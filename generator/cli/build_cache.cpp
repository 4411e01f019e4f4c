#include "build_cache.hpp"

#include "file_lock.hpp"
#include "installation.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#ifndef TFEM_EIGEN_INCLUDE_DIR
#define TFEM_EIGEN_INCLUDE_DIR "/usr/include/eigen3"
#endif
#ifndef TFEM_BINARY_DIR_FOR_PCH
#define TFEM_BINARY_DIR_FOR_PCH "/nonexistent"
#endif
#ifndef TFEM_RUNNER_LINK_FLAGS
#define TFEM_RUNNER_LINK_FLAGS ""
#endif
#ifndef TFEM_RUNNER_MPI_LINK_FLAGS
#define TFEM_RUNNER_MPI_LINK_FLAGS ""
#endif

namespace fs = std::filesystem;

namespace tfem::cli {

std::uint64_t fnv1a(const std::string& data, std::uint64_t h) {
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string pch_root() {
  if (const char* e = std::getenv("TFEM_PCH_DIR")) return e;
  // An installed tfem keeps it in the cache: the build tree is not its business.
  if (this_installation().installed) return cache_dir();
  // The build tree tfem came from, when it is still there and writable: one precompiled
  // header for every cache (the tests use a cache each), built with tfem itself.
  std::error_code ec;
  const fs::path tree = fs::path(TFEM_BINARY_DIR_FOR_PCH) / "runtime-pch";
  fs::create_directories(tree, ec);
  if (!ec && access(tree.c_str(), W_OK) == 0) return tree.string();
  return cache_dir();
}

std::string cache_dir() {
  if (const char* e = std::getenv("TFEM_CACHE_DIR")) return e;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return std::string(x) + "/tfem";
  if (const char* h = std::getenv("HOME")) return std::string(h) + "/.cache/tfem";
  return (fs::temp_directory_path() / "tfem-cache").string();
}

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string() +
                             " (set TFEM_RUNTIME_DIR to a folder with tfem/ and runner/, like the source tree's "
                             "runtime/, and TFEM_RUNNER_LIBRARY to libtfem_runner.a)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

// Runs argv without a shell (no quoting problems), capturing stdout+stderr.
int run_capture(const std::vector<std::string>& argv, std::string& output) {
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(pipefd[1], 1);
    dup2(pipefd[1], 2);
    close(pipefd[0]);
    close(pipefd[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::perror(("cannot run " + argv[0]).c_str());
    _exit(127);
  }
  close(pipefd[1]);
  char buf[4096];
  ssize_t n;
  while ((n = read(pipefd[0], buf, sizeof buf)) > 0) output.append(buf, static_cast<std::size_t>(n));
  close(pipefd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

namespace {

// The identity lines of the first processor in /proc/cpuinfo; empty if there is none.
std::string cpuinfo_identity() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, id;
  static const char* const keys[] = {"vendor_id",       "cpu family",       "model",       "model name", "flags",
                                     "CPU implementer", "CPU architecture", "CPU variant", "CPU part",   "Features"};
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) {
      if (!id.empty()) break;  // the end of the first processor's block
      continue;
    }
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t") + 1);
    for (const char* k : keys)
      if (key == k) id += line + "\n";
  }
  return id;
}

// The host CPU as -march=native sees it, for the cache key: a runner built with
// -march=native on one machine may die of SIGILL on another that shares the cache
// (a network home, a copied ~/.cache), so the key must change with the CPU. This reads
// the first processor's identity lines of /proc/cpuinfo: vendor, family, model and the
// feature flags on x86 (the flags are what matters: in a VM the model name can be a bare
// "AMD EPYC", and GCC's -march=native reads the same CPUID bits), implementer, part and
// Features on ARM. It is one small file read, with no dependence on the compiler; the
// alternative, the resolved target of `$CXX -march=native -Q --help=target`, costs a
// compiler start on every `tfem run` (0.27 s measured on the 2-core development machine,
// under load) and exists only for GCC. Without /proc/cpuinfo (not Linux) the compiler
// query is the fallback; without either the key holds "unknown", and a cache shared by
// different CPUs is then unsafe (TFEM_PORTABLE=1 is not). Computed once per process.
std::string host_cpu_identity(const std::string& cxx) {
  static const std::string id = [&] {
    std::string s = cpuinfo_identity();
    if (!s.empty()) return s;
    std::string out;
    if (run_capture({cxx, "-march=native", "-Q", "--help=target"}, out) == 0) return out;
    return std::string("unknown");
  }();
  return id;
}

// The runtime headers every runner includes (runner/runner_pch.hpp), precompiled once per
// cache for the given flags: parsing them and instantiating their common templates is about
// half the compile of a small stepper (pendulum: 7.2 s without, 3.5 s with, measured; see
// docs/first-run.md). Built beside a copy of the header, as GCC looks for X.gch next to X,
// and renamed into place atomically. Returns the header to pass with -include, or an empty
// path if the compiler could not build it (the runner then compiles without it).
fs::path precompiled_runtime(const std::string& cxx, const std::vector<std::string>& flags,
                             const std::string& runtime_content, const fs::path& runner_dir, bool verbose) {
  char key[17];
  std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(fnv1a("pch\n" + runtime_content)));
  const fs::path dir = fs::path(pch_root()) / (std::string("runtime-pch-") + key);
  const fs::path header = dir / "runner_pch.hpp";
  if (fs::exists(dir / "runner_pch.hpp.gch")) return header;
  fs::create_directories(dir);
  const file_lock lock((dir / "lock").string());  // one compiler for P processes started at once
  if (fs::exists(dir / "runner_pch.hpp.gch")) return header;
  if (!fs::exists(header)) {
    const std::string tmp_header = header.string() + ".tmp." + std::to_string(getpid());
    spit(tmp_header, slurp(runner_dir / "runner" / "runner_pch.hpp"));
    fs::rename(tmp_header, header);
  }
  if (verbose)
    std::fprintf(stderr, "tfem: precompiling the runtime headers (once for these flags; cached in %s)\n",
                 dir.c_str());
  const std::string tmp = (dir / ("runner_pch.hpp.gch.tmp." + std::to_string(getpid()))).string();
  std::vector<std::string> argv = {cxx};
  argv.insert(argv.end(), flags.begin(), flags.end());
  argv.insert(argv.end(), {"-x", "c++-header", header.string(), "-o", tmp});
  std::string out;
  if (run_capture(argv, out) != 0) {
    fs::remove(tmp);
    return {};
  }
  fs::rename(tmp, dir / "runner_pch.hpp.gch");
  return header;
}

// What is compiled for a header: the header without its comments, in the namespace
// tfem_generated::cached, with its quadrature name left to the command line
// (--quadrature-name). Schemes that differ only in name (gauss:1 and midpoint, and
// `exact` on a quadratic H) are then one text, so one cache entry and one compile.
// Every generated line that is not a comment is kept as it is (trailing comments are cut
// where no string literal is open).
std::string canonical_header(const std::string& text, const std::string& ns, std::string& quadrature_name) {
  std::istringstream in(text);
  std::string out, line;
  const std::string ns_line = "namespace " + ns + " {", q_key = "quadrature_name = \"";
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, 2, "//") == 0) continue;
    bool quoted = false;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      if (line[i] == '"' && (i == 0 || line[i - 1] != '\\')) quoted = !quoted;
      if (!quoted && line[i] == '/' && line[i + 1] == '/') {
        line.erase(i);
        while (!line.empty() && line.back() == ' ') line.pop_back();
        break;
      }
    }
    if (line == ns_line) line = "namespace tfem_generated::cached {";
    if (const auto q = line.find(q_key); q != std::string::npos) {
      const auto end = line.find('"', q + q_key.size());
      quadrature_name = line.substr(q + q_key.size(), end - q - q_key.size());
      line = line.substr(0, q + q_key.size()) + "(given at run time)" + line.substr(end);
    }
    out += line + "\n";
  }
  return out;
}

// TFEM_PORTABLE set to anything but "" or "0".
bool portable_requested() {
  const char* e = std::getenv("TFEM_PORTABLE");
  return e && *e && std::string(e) != "0";
}

}  // namespace

compiled_runner build_runner(const std::string& header_text, const std::string& ns, bool verbose, bool mpi) {
  return build_runner_impl(&header_text, ns, verbose, mpi);
}

std::string precompile_runtime(bool verbose) { return build_runner_impl(nullptr, "", verbose).executable; }

compiled_runner build_runner_impl(const std::string* header_text_or_null, const std::string& ns, bool verbose,
                                  bool mpi) {
  const installation& at = this_installation();
  const fs::path& rt = at.runtime_include_dir;
  const fs::path& runner_dir = at.runner_source_dir;
  const char* cxx_env = std::getenv("CXX");
  const std::string cxx = cxx_env && *cxx_env ? cxx_env : "c++";
  // By default -O3 -march=native: the runner is built on the machine it runs on, for that
  // machine (docs/runner-flags.md: up to 1.5x faster steps, measured). TFEM_PORTABLE=1 restores
  // -O2 without -march=native: the same trajectory on every x86-64 machine (no FMA contraction).
  // -ffp-contract=off: with an FMA unit GCC fuses a*b+c by default (-ffp-contract=fast for
  // GNU C++), which changes the trajectory in the last bits against the portable runner and
  // against the same stepper compiled into a program by this project's CMake
  // (tfem_add_stepper, the tests: no -march, so no FMA). No test compares those bitwise, but
  // without contraction the five schemes of docs/runner-flags.md ended on bit-identical
  // states at -O2 generic and here, for steps 0-15% slower than with contraction: the
  // speed-up comes from -O3 and the wider vectors, not from FMA.
  const bool portable = portable_requested();
  const std::vector<std::string> optimisation =
      portable ? std::vector<std::string>{"-O2"}
               : std::vector<std::string>{"-O3", "-march=native", "-ffp-contract=off"};
  std::vector<std::string> common = {"-std=c++17"};
  common.insert(common.end(), optimisation.begin(), optimisation.end());
  common.insert(common.end(), {"-DNDEBUG", "-I", rt.string()});
  if (runner_dir != rt) common.insert(common.end(), {"-I", runner_dir.string()});
  common.insert(common.end(), {"-I", TFEM_EIGEN_INCLUDE_DIR});
  std::string quadrature_name;
  const std::string compiled_text =
      header_text_or_null ? canonical_header(*header_text_or_null, ns, quadrature_name) : std::string();
  std::vector<std::string> flags = common;
  flags.insert(flags.end(), {"-DTFEM_SCHEME_HEADER=\"scheme.hpp\"", "-DTFEM_SCHEME=tfem_generated::cached::scheme"});
  // The per-scheme translation unit is the header and the stepper loop only
  // (runner/scheme_main.cpp); the command line, CSV and JSON come from the runner library
  // built with tfem. The link flags are those tfem was built with (a sanitized build's
  // library needs the sanitizer runtimes).
  if (mpi && at.runner_mpi_library.empty())
    throw std::runtime_error("this tfem was built without MPI (CMake found none when it was configured: install "
                             "libopenmpi-dev and openmpi-bin, configure and build again)");
  const std::string library = (mpi ? at.runner_mpi_library : at.runner_library).string();
  std::vector<std::string> link = {library};
  {
    std::istringstream words(std::string(TFEM_RUNNER_LINK_FLAGS) + " " + (mpi ? TFEM_RUNNER_MPI_LINK_FLAGS : ""));
    for (std::string w; words >> w;) link.push_back(w);
  }
  // Every runtime and runner source (sorted, so the key does not depend on directory
  // order): a header added to runtime/ cannot be left out of the key by accident.
  std::string runtime_content;
  std::vector<fs::path> sources;
  // Named relative to their roots, so that the source tree and an installation key alike.
  for (const auto& [root, sub] : {std::pair{rt, "tfem"}, std::pair{runner_dir, "runner"}}) {  // also tfem/forms/
    const std::size_t first = sources.size();
    for (const auto& entry : fs::recursive_directory_iterator(root / sub))
      if (entry.is_regular_file()) sources.push_back(entry.path());
    std::sort(sources.begin() + static_cast<std::ptrdiff_t>(first), sources.end());
    for (std::size_t i = first; i < sources.size(); ++i)
      runtime_content += fs::relative(sources[i], root).string() + "\n" + slurp(sources[i]);
  }
  std::string common_line = cxx;
  for (const auto& f : common) common_line += " " + f;
  runtime_content += common_line;
  // -march=native means a different binary on a different CPU: the CPU is part of the key.
  if (!portable) runtime_content += "\nhost cpu:\n" + host_cpu_identity(cxx);
  std::string cmdline = cxx;
  for (const auto& f : flags) cmdline += " " + f;
  for (const auto& f : link) cmdline += " " + f;
  if (!header_text_or_null) {  // only the precompiled runtime headers (tfem precompile-runtime)
    compiled_runner r;
    r.executable = precompiled_runtime(cxx, common, runtime_content, runner_dir, verbose).string();
    return r;
  }
  // The library's bytes stand for the runner code it was built from.
  const std::string content =
      compiled_text + runtime_content + "\nrunner library\n" + slurp(library) + "\n" + cmdline;
  char key[17];
  std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(fnv1a(content)));

  // Named after the model (the part of the namespace before _k<K>_) for whoever browses
  // the cache; the key alone decides.
  std::string model_part = ns.substr(ns.rfind(':') + 1);
  if (const auto k = model_part.rfind("_k"); k != std::string::npos) model_part.erase(k);
  const fs::path dir = fs::path(cache_dir()) / (model_part + "-" + key);
  compiled_runner r;
  r.executable = (dir / "runner").string();
  r.quadrature_name = quadrature_name;
  // The code, not the library: an ensemble stopped under MPI can be resumed without it.
  std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(fnv1a(compiled_text + runtime_content)));
  r.scheme_identity = key;
  if (fs::exists(r.executable)) {
    r.cached = true;
    return r;
  }
  fs::create_directories(dir);
  // mpirun starts P processes at once, all after this entry: one compiles, the others wait
  // here and then find the runner (the lock is released when this function returns).
  const file_lock lock((dir / "lock").string());
  if (fs::exists(r.executable)) {
    r.cached = true;
    return r;
  }
  spit(dir / "scheme.hpp", compiled_text);
  if (verbose) {
    std::string shown;
    for (const auto& f : optimisation) shown += (shown.empty() ? "" : " ") + f;
    std::fprintf(stderr, "tfem: compiling %s with %s%s (once; cached in %s)\n", ns.c_str(), shown.c_str(),
                 portable ? " (portable: TFEM_PORTABLE is set)" : "", dir.c_str());
  }
  const fs::path pch = precompiled_runtime(cxx, common, runtime_content, runner_dir, verbose);
  const std::string tmp = (dir / ("runner.tmp." + std::to_string(getpid()))).string();
  std::vector<std::string> argv = {cxx};
  argv.insert(argv.end(), flags.begin(), flags.end());
  if (!pch.empty()) argv.insert(argv.end(), {"-include", pch.string()});
  argv.insert(argv.end(), {"-I", dir.string(), (runner_dir / "runner/scheme_main.cpp").string(), "-o", tmp});
  argv.insert(argv.end(), link.begin(), link.end());
  std::string out;
  const int rc = run_capture(argv, out);
  if (rc != 0) {
    fs::remove(tmp);
    throw std::runtime_error("compiling the generated stepper failed (" + cmdline + "):\n" + out);
  }
  fs::rename(tmp, r.executable);  // atomic: a concurrent run never sees half a binary
  return r;
}

}  // namespace tfem::cli
