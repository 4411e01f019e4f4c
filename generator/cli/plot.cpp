#include "plot.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "build_cache.hpp"

namespace fs = std::filesystem;

namespace tfem::cli {

namespace {
// The header of a CSV file; empty if it cannot be read.
std::vector<std::string> csv_header(const fs::path& path, std::size_t& data_rows) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> columns;
  data_rows = 0;
  if (!in || !std::getline(in, line)) return columns;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
  while (std::getline(in, line))
    if (!line.empty()) ++data_rows;
  return columns;
}

// gnuplot commands for section.png: the points of events.csv (header event,t,<state>) in
// the plane of two state variables, one colour per event. Empty string: nothing to plot.
// Throws std::runtime_error for a --section that names no state variables.
std::string section_plot(const fs::path& events_csv, const std::vector<std::string>& state, std::size_t ndof,
                         const std::string& section) {
  std::size_t rows = 0;
  const auto columns = csv_header(events_csv, rows);
  if (columns.size() < 3 || columns[0] != "event" || columns[1] != "t") {
    if (!section.empty()) throw std::runtime_error("--section: " + events_csv.string() + " is missing or not an events.csv of tfem run");
    return "";
  }
  std::string x = state[ndof - 1], y = state[2 * ndof - 1];
  if (!section.empty()) {
    const auto colon = section.find(':');
    if (colon == std::string::npos) throw std::runtime_error("--section: expected X:Y (two state variables), got '" + section + "'");
    x = section.substr(0, colon);
    y = section.substr(colon + 1);
  }
  auto column = [&](const std::string& name) {
    for (std::size_t i = 2; i < columns.size(); ++i)
      if (columns[i] == name) return i + 1;  // gnuplot counts from 1
    std::string list;
    for (std::size_t i = 2; i < columns.size(); ++i) list += (i > 2 ? ", " : "") + columns[i];
    throw std::runtime_error("--section: '" + name + "' is not a state variable (" + list + ")");
  };
  const std::size_t cx = column(x), cy = column(y);
  if (rows == 0) return "";
  std::ostringstream gp;
  gp << "set output 'section.png'\nset title 'events: " << x << ", " << y << " (" << rows << " points)'\n"
     << "unset logscale y\nset format y '%g'\nset xlabel '" << x << "'\nset ylabel '" << y << "'\n"
     << "plot 'events.csv' every ::1 using " << cx << ":" << cy << " with points pointtype 7 pointsize 0.3 title ''\n";
  return gp.str();
}
}  // namespace

int plot_run(const std::string& dir, const std::string& section) {
  const fs::path csv = fs::path(dir) / "trajectory.csv";
  std::ifstream in(csv);
  if (!in) {
    std::fprintf(stderr, "tfem: error: %s: cannot open (tfem plot needs the folder of a tfem run)\n", csv.c_str());
    return 2;
  }
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  std::vector<std::string> columns;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
  std::size_t h_col = 0;
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == "H") h_col = i;
  if (columns.size() < 4 || columns[0] != "t" || h_col < 3 || (h_col - 1) % 2 != 0) {
    std::fprintf(stderr, "tfem: error: %s: not a trajectory.csv of tfem run (header t,q...,p...,H,...)\n", csv.c_str());
    return 2;
  }
  std::vector<double> v0;
  std::stringstream fs0(first);
  for (std::string c; std::getline(fs0, c, ',');) v0.push_back(std::stod(c));
  const std::size_t ndof = (h_col - 1) / 2;
  auto value0 = [&](std::size_t c) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", c < v0.size() ? v0[c] : 0.0);
    return std::string(b);
  };
  // gnuplot columns are 1-based.
  std::ofstream gp(fs::path(dir) / "plot.gp");
  gp << "# gnuplot plot.gp (in this folder): written by tfem plot\n"
     << "set terminal pngcairo size 900,560 noenhanced\nset datafile separator ','\nset key outside right\n"
     << "set xlabel 't'\n";
  gp << "set output 'coordinates.png'\nset title 'coordinates'\nplot ";
  for (std::size_t i = 0; i < ndof; ++i)
    gp << (i ? ", " : "") << "'trajectory.csv' every ::1 using 1:" << i + 2 << " with lines title '" << columns[i + 1]
       << "'";
  gp << "\nset output 'phase.png'\nset title 'phase portrait'\nset xlabel 'q'\nset ylabel 'p'\nplot ";
  for (std::size_t i = 0; i < ndof; ++i)
    gp << (i ? ", " : "") << "'trajectory.csv' every ::1 using " << i + 2 << ":" << i + 2 + ndof
       << " with lines title '" << columns[i + 1] << ", " << columns[i + 1 + ndof] << "'";
  gp << "\nset xlabel 't'\nset ylabel ''\nset logscale y\nset format y '%.0e'\n"
     << "set output 'energy.png'\nset title '|H - H0|'\nplot 'trajectory.csv' every ::1 using 1:(abs($" << h_col + 1
     << " - (" << value0(h_col) << "))) with lines title '|H - H0|'\n";
  if (columns.size() > h_col + 1) {
    gp << "set output 'invariants.png'\nset title 'invariant drift |I - I0|'\nplot ";
    for (std::size_t c = h_col + 1; c < columns.size(); ++c)
      gp << (c > h_col + 1 ? ", " : "") << "'trajectory.csv' every ::1 using 1:(abs($" << c + 1 << " - (" << value0(c)
         << "))) with lines title '" << columns[c] << "'";
    gp << "\n";
  }
  std::string events_plot;
  try {
    std::vector<std::string> state(columns.begin() + 1, columns.begin() + std::ptrdiff_t(h_col));
    events_plot = section_plot(fs::path(dir) / "events.csv", state, ndof, section);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfem: error: %s\n", e.what());
    return 2;
  }
  gp << events_plot;
  gp.close();
  std::string out;
  if (run_capture({"sh", "-c", "cd '" + dir + "' && gnuplot plot.gp"}, out) != 0) {
    std::string line = out.substr(0, out.find('\n'));
    std::fprintf(stderr, "tfem: error: gnuplot failed in %s (is gnuplot installed? apt-get install gnuplot-nox): %s\n",
                 dir.c_str(), line.c_str());
    return 2;
  }
  std::printf("wrote %s/coordinates.png, phase.png, energy.png%s%s (script: plot.gp)\n", dir.c_str(),
              columns.size() > h_col + 1 ? ", invariants.png" : "", events_plot.empty() ? "" : ", section.png");
  return 0;
}

}  // namespace tfem::cli
