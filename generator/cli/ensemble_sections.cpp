#include "ensemble_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "build_cache.hpp"

namespace fs = std::filesystem;

namespace tfem::cli {

namespace {

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}

// More panels than this do not fit one PNG.
constexpr std::size_t max_panels = 12;

}  // namespace

int plot_ensemble_sections(const std::string& dir, const std::string& axes) {
  try {
    const fs::path csv = fs::path(dir) / "events.csv";
    std::ifstream in(csv);
    if (!in) throw std::runtime_error(csv.string() + ": cannot open (tfem ensemble writes it with --events)");
    std::string line;
    std::getline(in, line);
    const auto header = split_commas(line);
    const auto event_at = std::find(header.begin(), header.end(), "event");
    if (header.empty() || header[0] != "member" || event_at == header.end() || event_at + 1 == header.end() ||
        *(event_at + 1) != "t" || event_at == header.begin() + 1)
      throw std::runtime_error(csv.string() + ": not an events.csv of tfem ensemble (header member,<inputs>,event,t,...)");
    const std::vector<std::string> state(event_at + 2, header.end());
    if (state.size() < 2 || state.size() % 2 != 0) throw std::runtime_error(csv.string() + ": no state columns");
    std::string x = state[state.size() / 2 - 1], y = state.back();
    if (!axes.empty()) {
      const auto colon = axes.find(':');
      if (colon == std::string::npos) throw std::runtime_error("--section: expected X:Y (two state variables), got '" + axes + "'");
      x = axes.substr(0, colon);
      y = axes.substr(colon + 1);
    }
    auto column = [&](const std::string& name) {
      const auto it = std::find(state.begin(), state.end(), name);
      if (it == state.end()) {
        std::string list;
        for (const auto& n : state) list += (list.empty() ? "" : ", ") + n;
        throw std::runtime_error("--section: '" + name + "' is not a state variable (" + list + ")");
      }
      return std::size_t(event_at - header.begin()) + 2 + std::size_t(it - state.begin()) + 1;  // gnuplot counts from 1
    };
    const std::size_t cx = column(x), cy = column(y);
    // The panels: the distinct values of the first input column, as written (%.17g).
    const std::string panel_name = header[1];
    std::set<double> values;
    std::vector<std::string> texts;
    std::size_t points = 0;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      ++points;
      const std::string text = split_commas(line).at(1);
      if (values.insert(std::stod(text)).second) texts.push_back(text);
    }
    if (points == 0) throw std::runtime_error(csv.string() + ": no events (the members crossed no [events] surface)");
    if (values.size() > max_panels)
      throw std::runtime_error("--section: " + std::to_string(values.size()) + " values of " + panel_name +
                               ", one panel each: at most " + std::to_string(max_panels));
    std::sort(texts.begin(), texts.end(), [](const std::string& a, const std::string& b) { return std::stod(a) < std::stod(b); });
    const std::size_t n = texts.size(), cols = n <= 3 ? n : (n <= 4 ? 2 : 3), rows = (n + cols - 1) / cols;
    std::ofstream gp(fs::path(dir) / "sections.gp");
    gp << "# gnuplot sections.gp (in this folder): written by tfem plot --section\n"
       << "set terminal pngcairo size " << 420 * cols << "," << 400 * rows + 40 << " noenhanced\n"
       << "set output 'sections.png'\nset datafile separator ','\n"
       << "set multiplot layout " << rows << "," << cols << " title 'events in (" << x << ", " << y << "): "
       << points << " points, one panel per " << panel_name << "'\n"
       << "set xlabel '" << x << "'\nset ylabel '" << y << "'\n";
    for (const auto& v : texts) {
      char shown[32];
      std::snprintf(shown, sizeof shown, "%.6g", std::stod(v));
      gp << "set title '" << panel_name << " = " << shown << "'\n"
         << "plot 'events.csv' every ::1 using ($2 == " << v << " ? $" << cx << " : 1/0):" << cy
         << " with points pointtype 7 pointsize 0.2 linecolor rgb '#1f3f9f' title ''\n";
    }
    gp << "unset multiplot\n";
    gp.close();
    std::string out;
    if (run_capture({"sh", "-c", "cd '" + dir + "' && gnuplot sections.gp"}, out) != 0)
      throw std::runtime_error("gnuplot failed in " + dir + " (is gnuplot installed? apt-get install gnuplot-nox): " +
                               out.substr(0, out.find('\n')));
    std::printf("wrote %s/sections.png (%zu panels, %zu points; script: sections.gp)\n", dir.c_str(), n, points);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfem: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace tfem::cli
