#include "compare.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include <tfem/gen/pipeline.hpp>

#include "build_cache.hpp"

namespace fs = std::filesystem;

namespace tfem::cli {

// The generator's stages, used throughout.
using namespace tfem::gen;

std::vector<compared_scheme> parse_scheme_list(const std::string& text) {
  std::vector<compared_scheme> out;
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    const auto first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    if (first == std::string::npos) throw std::invalid_argument("--schemes: an empty entry in '" + text + "'");
    item = item.substr(first, last - first + 1);
    compared_scheme s;
    s.label = item;
    std::string quadrature = item;
    if (item.rfind("k=", 0) == 0) {
      const auto colon = item.find(':');
      const std::string k = item.substr(2, colon == std::string::npos ? std::string::npos : colon - 2);
      if (colon == std::string::npos || k.empty() || k.find_first_not_of("0123456789") != std::string::npos ||
          k.size() > 3)
        throw std::invalid_argument("--schemes: '" + item + "': expected k=K:QUADRATURE, e.g. k=2:gauss:2");
      s.k = std::stoi(k);
      quadrature = item.substr(colon + 1);
    }
    try {
      s.quadrature = parse_quadrature(quadrature).name();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--schemes: " + std::string(e.what()));
    }
    out.push_back(s);
  }
  if (out.empty()) throw std::invalid_argument("--schemes: no scheme given");
  return out;
}

namespace {

std::string format(double x, const char* f = "%.3g") {
  char b[40];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// The folder name of a scheme's run: its label with ':' and '=' replaced.
std::string folder_of(const std::string& label) {
  std::string s = label;
  for (char& c : s)
    if (c == ':' || c == '=' || c == '/') c = '_';
  return s;
}

// The last row of a trajectory.csv as numbers (t, state, H, invariants).
std::vector<double> last_row(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<double> v;
  std::stringstream ss(last);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

// 1-based column of `name` in a trajectory.csv header, 0 if absent.
int column_of(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  std::stringstream ss(header);
  int i = 0;
  for (std::string cell; std::getline(ss, cell, ',');) {
    ++i;
    if (cell == name) return i;
  }
  return 0;
}

struct run_result {
  int status = 0;
  std::string output;
  nlohmann::json summary;
  std::string dir;
};

// Generates, compiles (cached) and runs one scheme with the given step into dir.
run_result run_scheme(const model& m, const std::string& model_path, const compared_scheme& s, double h, double T,
                      const std::string& dir, const compare_request& request) {
  const generated_scheme g = generate(m, s.k, parse_quadrature(s.quadrature), model_path);
  const compiled_runner r = build_runner(g.header, g.namespace_name, !request.quiet);
  run_result out;
  out.dir = dir;
  std::vector<std::string> argv = {r.executable, "--h", format(h, "%.17g"), "--T", format(T, "%.17g"),
                                   "--out", dir, "--quiet", "--iteration", request.iteration,
                                   "--quadrature-name", r.quadrature_name};
  for (const auto& a : request.sets) argv.insert(argv.end(), {"--set", a});
  out.status = run_capture(argv, out.output);
  std::ifstream in(fs::path(dir) / "summary.json");
  if (in) out.summary = nlohmann::json::parse(in, nullptr, false);
  if (out.summary.is_discarded() || !out.summary.is_object())
    throw std::runtime_error(s.label + ": the run wrote no summary.json: " + out.output);
  return out;
}

}  // namespace

int compare_schemes(const model& m, const std::string& model_path, const compare_request& request) {
  fs::create_directories(request.out_dir);
  std::vector<double> reference;
  std::string reference_text;
  if (!request.reference.empty()) {
    const auto ref = parse_scheme_list(request.reference);
    if (ref.size() != 1) throw std::invalid_argument("--reference: give one scheme");
    const double h_ref = request.h / request.reference_refinement;
    const auto r = run_scheme(m, model_path, ref[0], h_ref, request.T,
                              (fs::path(request.out_dir) / "reference").string(), request);
    if (r.status != 0) throw std::runtime_error("--reference " + request.reference + ": " + r.output);
    reference = last_row((fs::path(request.out_dir) / "reference" / "trajectory.csv").string());
    reference_text = ref[0].label + " with h = " + format(h_ref, "%g");
  }

  std::vector<run_result> results;
  int failures = 0;
  for (const auto& s : request.schemes) {
    results.push_back(run_scheme(m, model_path, s, request.h, request.T,
                                 (fs::path(request.out_dir) / folder_of(s.label)).string(), request));
    if (results.back().status != 0) ++failures;
  }

  // The table, as CSV and as Markdown (also printed).
  std::vector<std::string> invariants;
  for (const auto& [key, value] : results.front().summary.items())
    if (key.rfind("max_abs_d", 0) == 0 && key != "max_abs_dH") invariants.push_back(key.substr(9));
  std::ofstream csv(fs::path(request.out_dir) / "compare.csv");
  std::ofstream md(fs::path(request.out_dir) / "compare.md");
  csv << "scheme,k,quadrature,form,status,steps,max_abs_dH,relative_max_abs_dH";
  std::string head = "| scheme | form | steps | max \\|H - H0\\| | relative |";
  for (const auto& i : invariants) {
    csv << ",max_abs_d" << i;
    head += " max \\|" + i + " - " + i + "0\\| |";
  }
  if (!reference.empty()) {
    csv << ",final_error";
    head += " final error |";
  }
  csv << ",ns_per_step,linear_solves_per_step,fixed_point_sweeps_per_step\n";
  head += " ns per step | solves per step | sweeps per step | status |";
  std::string rule = "|";
  for (std::size_t c = 1; c < head.size(); ++c)  // one " --- |" per column: an unescaped '|' after the first
    if (head[c] == '|' && head[c - 1] != '\\') rule += " --- |";
  md << "# " << m.name << ": " << results.size() << " schemes, h = " << format(request.h, "%g") << ", T = "
     << format(request.T, "%g") << "\n\n";
  md << "Command: `tfem compare " << model_path << " ...` (this folder's energy.gp plots |H - H0| over time).";
  if (!reference.empty()) md << " Final error: max norm of the end state against " << reference_text << ".";
  md << "\n\n" << head << "\n" << rule << "\n";
  if (!request.quiet) std::printf("%s\n%s\n", head.c_str(), rule.c_str());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& j = results[i].summary;
    const auto& s = request.schemes[i];
    const double steps = j.value("steps", 0.0);
    const double per = steps > 0 ? 1.0 / steps : 0.0;
    const std::string rel = j["relative_max_abs_dH"].is_null() ? "n/a" : format(j["relative_max_abs_dH"].get<double>());
    csv << "\"" << s.label << "\"," << j.value("k", 0) << "," << j.value("quadrature", "") << "," << j.value("form", "")
        << ",\"" << j.value("status", "") << "\"," << j.value("steps", 0) << "," << format(j.value("max_abs_dH", NAN), "%.6g")
        << "," << (rel == "n/a" ? "" : rel);
    std::string row = "| " + s.label + " | " + j.value("form", "") + " | " + format(steps, "%.0f") + " | " +
                      format(j.value("max_abs_dH", NAN)) + " | " + rel + " |";
    for (const auto& name : invariants) {
      const double d = j.value("max_abs_d" + name, NAN);
      csv << "," << format(d, "%.6g");
      row += " " + format(d) + " |";
    }
    if (!reference.empty()) {
      const auto end = last_row((fs::path(results[i].dir) / "trajectory.csv").string());
      const std::size_t n = j["initial_state"].size();
      double err = NAN;
      if (end.size() > n && reference.size() > n && end[0] == reference[0]) {
        err = 0;
        for (std::size_t c = 1; c <= n; ++c) err = std::fmax(err, std::fabs(end[c] - reference[c]));
      }
      csv << "," << format(err, "%.6g");
      row += " " + format(err) + " |";
    }
    const double ns = j["ns_per_step"].is_null() ? NAN : j["ns_per_step"].get<double>();
    csv << "," << format(ns, "%.0f") << "," << format(j.value("newton_iterations", 0.0) * per, "%.2f") << ","
        << format(j.value("fixed_point_sweeps", 0.0) * per, "%.2f") << "\n";
    row += " " + format(ns, "%.0f") + " | " + format(j.value("newton_iterations", 0.0) * per, "%.2f") + " | " +
           format(j.value("fixed_point_sweeps", 0.0) * per, "%.2f") + " | " + j.value("status", "") + " |";
    md << row << "\n";
    if (!request.quiet) std::printf("%s\n", row.c_str());
  }

  // |H - H0| over time for every scheme (log scale: exact zeros are left out by gnuplot).
  const fs::path gp = fs::path(request.out_dir) / "energy.gp";
  {
    std::ofstream g(gp);
    g << "# gnuplot " << gp.filename().string() << " (run in this folder)\n"
      << "set terminal pngcairo size 900,560 noenhanced\nset output 'energy.png'\nset datafile separator ','\n"
      << "set logscale y\nset format y '%.0e'\nset xlabel 't'\nset ylabel '|H - H0|'\nset key outside right\n"
      << "set title '" << m.name << ": energy error, h = " << format(request.h, "%g") << "'\nplot ";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const std::string csv_path = folder_of(request.schemes[i].label) + "/trajectory.csv";
      const int col = column_of((fs::path(request.out_dir) / csv_path).string(), "H");
      const double H0 = results[i].summary.value("H0", 0.0);
      g << (i ? ", \\\n     " : "") << "'" << csv_path << "' every ::1 using 1:(abs($" << col << " - ("
        << format(H0, "%.17g") << "))) with lines title '" << request.schemes[i].label << "'";
    }
    g << "\n";
  }
  std::string plot_output;
  const int plotted = run_capture({"sh", "-c", "cd '" + request.out_dir + "' && gnuplot energy.gp"}, plot_output);
  if (!request.quiet) {
    std::printf("wrote %s/compare.md, compare.csv, energy.gp%s\n", request.out_dir.c_str(),
                plotted == 0 ? ", energy.png" : "");
    if (plotted != 0) std::printf("(no energy.png: gnuplot failed or is not installed: %s)\n", plot_output.c_str());
  }
  for (const auto& r : results)
    if (r.status != 0) std::fprintf(stderr, "tfem: error: %s", r.output.c_str());
  return failures ? 2 : 0;
}

}  // namespace tfem::cli
