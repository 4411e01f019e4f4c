#include "output.hpp"

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace tfem_stress {

std::string format(const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

csv_table::csv_table(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns.size()) {
  row(columns);
}

void csv_table::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_) throw std::logic_error(path_ + ": row with the wrong number of cells");
  for (std::size_t i = 0; i < cells.size(); ++i) text_ += (i ? "," : "") + cells[i];
  text_ += "\n";
}

std::string csv_table::cell(double x) { return std::isfinite(x) ? format("%.17g", x) : std::string("nan"); }
std::string csv_table::cell(long long n) { return format("%lld", n); }

csv_table::~csv_table() {
  std::ofstream out(path_);
  out << text_;
  if (!out) std::fprintf(stderr, "tfem stress: cannot write %s\n", path_.c_str());
}

double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) continue;
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a; sy += b; sxx += a * a; sxy += a * b; n += 1;
  }
  return n < 2 ? NAN : (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

bool run_gnuplot(const std::string& script_path) {
  // The path comes from --out; quote it for the shell.
  std::string quoted = "'";
  for (char c : script_path) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const int rc = std::system(("gnuplot " + quoted).c_str());
  if (rc != 0) std::fprintf(stderr, "tfem stress: gnuplot %s failed (status %d)\n", script_path.c_str(), rc);
  return rc == 0;
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double seconds_since(double start) { return now_seconds() - start; }

}  // namespace tfem_stress
