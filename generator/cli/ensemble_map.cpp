#include "ensemble_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "build_cache.hpp"

namespace fs = std::filesystem;

namespace tfem::cli {

namespace {

// One line of ensemble.csv into fields: the status field is quoted and may hold commas.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

struct map_point {
  double x, y, ftli;
};

// The points of the map: x, y and the indicator of every member (NaN: none).
std::vector<map_point> read_points(const fs::path& csv, const std::string& x, const std::string& y) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open (tfem plot --map needs the folder of a tfem ensemble)");
  std::string line;
  std::getline(in, line);
  const auto header = csv_fields(line);
  const auto status_at = std::find(header.begin(), header.end(), "status");
  if (header.empty() || header[0] != "member" || status_at == header.end() || header.back() != "ftli")
    throw std::runtime_error(csv.string() + ": not an ensemble.csv of tfem ensemble (header member,...,status,...,ftli)");
  const std::vector<std::string> inputs(header.begin() + 1, status_at);
  auto column = [&](const std::string& name) {
    const auto it = std::find(inputs.begin(), inputs.end(), name);
    if (it == inputs.end()) {
      std::string list;
      for (const auto& n : inputs) list += (list.empty() ? "" : ", ") + n;
      throw std::runtime_error("--map: '" + name + "' is not an input column of " + csv.string() + " (" + list + ")");
    }
    return std::size_t(it - inputs.begin()) + 1;
  };
  const std::size_t cx = column(x), cy = column(y);
  std::vector<map_point> points;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto cells = csv_fields(line);
    if (cells.size() != header.size())
      throw std::runtime_error(csv.string() + ":" + std::to_string(number) + ": expected " +
                               std::to_string(header.size()) + " fields, got " + std::to_string(cells.size()));
    try {
      points.push_back({std::stod(cells[cx]), std::stod(cells[cy]), cells.back().empty() ? NAN : std::stod(cells.back())});
    } catch (const std::exception&) {
      throw std::runtime_error(csv.string() + ":" + std::to_string(number) + ": not a number in " + x + ", " + y +
                               " or ftli");
    }
  }
  if (points.empty()) throw std::runtime_error(csv.string() + ": no members");
  return points;
}

}  // namespace

int plot_ensemble_map(const std::string& dir, const std::string& axes) {
  try {
    const auto colon = axes.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == axes.size())
      throw std::runtime_error("--map: expected X:Y (two input columns of ensemble.csv), got '" + axes + "'");
    const std::string x = axes.substr(0, colon), y = axes.substr(colon + 1);
    const auto points = read_points(fs::path(dir) / "ensemble.csv", x, y);
    // gnuplot's `with image` wants a full grid, one scan line per y: every (x, y) once.
    std::set<double> xs, ys;
    std::map<std::pair<double, double>, double> at;
    for (const auto& p : points) {
      xs.insert(p.x);
      ys.insert(p.y);
      if (!at.emplace(std::pair{p.y, p.x}, p.ftli).second)
        throw std::runtime_error("--map " + axes + ": two members at the same (" + x + ", " + y +
                                 ") (a grid over more than these two?)");
    }
    if (at.size() != xs.size() * ys.size() || xs.size() < 2 || ys.size() < 2)
      throw std::runtime_error("--map " + axes + ": the members are not a grid of at least 2 x 2 values of " + x +
                               " and " + y + " (tfem ensemble --grid " + x + "=...," + y + "=...)");
    std::ofstream dat(fs::path(dir) / "map.dat");
    dat << "# " << x << " " << y << " ftli (NaN: failed or none), written by tfem plot --map\n";
    double y_last = NAN;
    for (const auto& [yx, ftli] : at) {
      if (yx.first != y_last && !std::isnan(y_last)) dat << "\n";
      y_last = yx.first;
      char row[96];
      std::snprintf(row, sizeof row, "%.17g %.17g %.17g\n", yx.second, yx.first, ftli);
      dat << row;
    }
    dat.close();
    std::size_t with_ftli = 0;
    for (const auto& p : points) with_ftli += std::isfinite(p.ftli) ? 1 : 0;
    std::ofstream gp(fs::path(dir) / "map.gp");
    gp << "# gnuplot map.gp (in this folder): written by tfem plot --map\n"
       << "set terminal pngcairo size 820,700 noenhanced\nset output 'map.png'\n"
       << "set title 'finite-time Lyapunov indicator (" << points.size() << " members, " << points.size() - with_ftli
       << " blank: failed or none)'\n"
       << "set xlabel '" << x << "'\nset ylabel '" << y << "'\nset cblabel 'FTLI'\n"
       << "set cbrange [0:*]\nset palette defined (0 'black', 1 'blue', 2 'red', 3 'yellow')\n"
       << "set size ratio -1\nset autoscale fix\nset datafile missing 'NaN'\n"
       << "plot 'map.dat' using 1:2:3 with image title ''\n";
    gp.close();
    std::string out;
    if (run_capture({"sh", "-c", "cd '" + dir + "' && gnuplot map.gp"}, out) != 0)
      throw std::runtime_error("gnuplot failed in " + dir + " (is gnuplot installed? apt-get install gnuplot-nox): " +
                               out.substr(0, out.find('\n')));
    std::printf("wrote %s/map.png (%zu x %zu members; script: map.gp, data: map.dat)\n", dir.c_str(), xs.size(),
                ys.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfem: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace tfem::cli
