// Small output helpers shared by the cases: number formatting, CSV tables, least-squares
// slopes and gnuplot.
#pragma once
#include <string>
#include <vector>

namespace tfem_stress {

// printf-style formatting into a std::string (for the lines of stress.md).
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

// A CSV file written row by row; numbers as %.17g so that nothing is lost.
class csv_table {
 public:
  csv_table(const std::string& path, const std::vector<std::string>& columns);
  ~csv_table();  // writes the file
  // One row: every cell is already text (use cell() for numbers).
  void row(const std::vector<std::string>& cells);
  static std::string cell(double x);
  static std::string cell(long long n);

 private:
  std::string path_;
  std::string text_;
  std::size_t columns_;
};

// Least-squares slope of log y against log x over the points with x, y > 0.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

// Runs gnuplot on a script; returns false (and says so on stderr) if that failed.
bool run_gnuplot(const std::string& script_path);

// Seconds of wall time since start, for run times.
double seconds_since(double start);
double now_seconds();

}  // namespace tfem_stress
