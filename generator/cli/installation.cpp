#include "installation.hpp"

#include <cstdlib>
#include <system_error>

#ifndef TFEM_SOURCE_DIR
#define TFEM_SOURCE_DIR "."
#endif
#ifndef TFEM_SOURCE_RUNTIME_DIR
#define TFEM_SOURCE_RUNTIME_DIR "runtime"
#endif
#ifndef TFEM_RUNNER_LIBRARY
#define TFEM_RUNNER_LIBRARY "libtfem_runner.a"
#endif
#ifndef TFEM_RUNNER_MPI_LIBRARY
#define TFEM_RUNNER_MPI_LIBRARY ""
#endif
#ifndef TFEM_INSTALL_BINDIR
#define TFEM_INSTALL_BINDIR "bin"
#endif
#ifndef TFEM_INSTALL_INCLUDEDIR
#define TFEM_INSTALL_INCLUDEDIR "include"
#endif
#ifndef TFEM_INSTALL_LIBDIR
#define TFEM_INSTALL_LIBDIR "lib"
#endif
#ifndef TFEM_INSTALL_DATADIR
#define TFEM_INSTALL_DATADIR "share"
#endif

namespace fs = std::filesystem;

namespace tfem::cli {

namespace {

// The prefix an installed binary sits under: its folder with TFEM_INSTALL_BINDIR taken off
// (bin/tfem -> the prefix). Empty if the binary's place is unknown or the folders differ.
fs::path install_prefix() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  fs::path prefix = exe.parent_path();
  for (const auto& part : fs::path(TFEM_INSTALL_BINDIR)) {
    (void)part;
    prefix = prefix.parent_path();
  }
  if (fs::weakly_canonical(prefix / TFEM_INSTALL_BINDIR, ec) != fs::weakly_canonical(exe.parent_path(), ec))
    return {};
  return prefix;
}

installation locate() {
  installation at;
  const fs::path prefix = install_prefix();
  const fs::path installed_runner = prefix / TFEM_INSTALL_DATADIR / "tfem";
  std::error_code ec;
  if (!prefix.empty() && fs::exists(installed_runner / "runner" / "scheme_main.cpp", ec)) {
    at.installed = true;
    at.runtime_include_dir = prefix / TFEM_INSTALL_INCLUDEDIR;
    at.runner_source_dir = installed_runner;
    at.runner_library = prefix / TFEM_INSTALL_LIBDIR / "libtfem_runner.a";
    if (*TFEM_RUNNER_MPI_LIBRARY && fs::exists(prefix / TFEM_INSTALL_LIBDIR / "libtfem_runner_mpi.a", ec))
      at.runner_mpi_library = prefix / TFEM_INSTALL_LIBDIR / "libtfem_runner_mpi.a";
    at.models_dir = installed_runner / "models";
  } else {
    at.runtime_include_dir = at.runner_source_dir = TFEM_SOURCE_RUNTIME_DIR;
    at.runner_library = TFEM_RUNNER_LIBRARY;
    at.runner_mpi_library = TFEM_RUNNER_MPI_LIBRARY;
    at.models_dir = fs::path(TFEM_SOURCE_DIR) / "models";
  }
  if (const char* e = std::getenv("TFEM_RUNTIME_DIR"); e && *e) at.runtime_include_dir = at.runner_source_dir = e;
  if (const char* e = std::getenv("TFEM_RUNNER_LIBRARY"); e && *e) at.runner_library = e;
  if (const char* e = std::getenv("TFEM_RUNNER_MPI_LIBRARY"); e && *e) at.runner_mpi_library = e;
  return at;
}

}  // namespace

const installation& this_installation() {
  static const installation at = locate();
  return at;
}

}  // namespace tfem::cli
