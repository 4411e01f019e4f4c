// `tfem compare`: several schemes on one model's scene, side by side: a table (energy and
// invariant drift, cost per step, iterations, the final error against a reference run)
// and a plot of |H - H0| over time for all of them.
#pragma once
#include <string>
#include <vector>

#include <tfem/gen/model.hpp>

namespace tfem::cli {

// One scheme of --schemes: "QUADRATURE" or "k=K:QUADRATURE" (k defaults to 1).
struct compared_scheme {
  int k = 1;
  std::string quadrature;
  std::string label;  // as given, e.g. "k=2:gauss:2"
};

// Parses "midpoint,gauss:3,k=2:gauss:2"; throws std::invalid_argument naming --schemes.
std::vector<compared_scheme> parse_scheme_list(const std::string& text);

struct compare_request {
  std::vector<compared_scheme> schemes;
  double h = 0, T = 0;
  std::string out_dir;
  std::string reference;  // a scheme run at h / reference_refinement, or empty: no error column
  int reference_refinement = 16;
  std::string iteration = "auto";
  std::vector<std::string> sets;  // --set NAME=VALUE, passed to every run
  bool quiet = false;
};

// Runs every scheme (each compiled once, cached), writes DIR/compare.csv, DIR/compare.md,
// DIR/energy.gp and, with gnuplot installed, DIR/energy.png; prints the table. Returns the
// exit status: 2 if any run failed (its row says why).
int compare_schemes(const gen::model& m, const std::string& model_path, const compare_request& request);

}  // namespace tfem::cli
