// TOML text of the scaling models (scaling_models.hpp).
#include "scaling_models.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace bench {
namespace {

// The shortest decimal that reads back as x.
std::string number(double x) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string quoted_list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", \"" : "\"") + items[i] + "\"";
  return s + "]";
}

// Diagonal mass matrix with the given diagonal expressions, one row per line.
std::string diagonal_matrix(const std::vector<std::string>& diagonal) {
  const std::size_t n = diagonal.size();
  std::string s = "mass_matrix = [\n";
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::string> row(n, "0");
    row[i] = diagonal[i];
    s += "  " + quoted_list(row) + (i + 1 < n ? ",\n" : "\n");
  }
  return s + "]\n";
}

struct body {
  double m, q[3], v[3];
};

// GNI Table 2.1 (as models/solar_system.toml): Sun with the inner planets, Jupiter, Saturn,
// Uranus, Neptune, Pluto.
const body solar_system[6] = {
    {1.00000597682, {0, 0, 0}, {0, 0, 0}},
    {0.000954786104043, {-3.5023653, -3.8169847, -1.5507963}, {0.00565429, -0.0041249, -0.00190589}},
    {0.000285583733151, {9.0755314, -3.0458353, -1.6483708}, {0.00168318, 0.00483525, 0.00192462}},
    {0.0000437273164546, {8.310142, -16.2901086, -7.2521278}, {0.00354178, 0.00137102, 0.00055029}},
    {0.0000517759138449, {11.4707666, -25.7294829, -10.8169456}, {0.0028893, 0.00114527, 0.00039677}},
    {7.692307692307692e-9, {-15.5387357, -25.2225594, -3.1902382}, {0.00276725, -0.00170702, -0.00136504}},
};
constexpr double gravitational_constant = 2.95912208286e-4;

std::vector<body> circular_system(int bodies) {
  std::vector<body> out;
  out.push_back({1.0, {0, 0, 0}, {0, 0, 0}});
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  for (int j = 0; j + 1 < bodies; ++j) {
    body b;
    b.m = 1e-5 * double(1 + j % 4);
    const double a = 3.0 * std::pow(1.25, j);
    const double phase = golden_angle * j, inclination = 0.02 * std::sin(1.0 + j);
    // Speed within 1% of circular: eccentricities up to about 0.02.
    const double speed = std::sqrt(gravitational_constant * (1.0 + b.m) / a) * (1.0 + 0.01 * double(j % 3 - 1));
    const double ci = std::cos(inclination), si = std::sin(inclination);
    b.q[0] = a * std::cos(phase), b.q[1] = a * std::sin(phase) * ci, b.q[2] = a * std::sin(phase) * si;
    b.v[0] = -speed * std::sin(phase), b.v[1] = speed * std::cos(phase) * ci, b.v[2] = speed * std::cos(phase) * si;
    out.push_back(b);
  }
  return out;
}

}  // namespace

scaling_model fpu_model(int m) {
  if (m < 1) throw std::invalid_argument("fpu_model: m >= 1");
  const int n = 2 * m;
  scaling_model s;
  s.family = "fpu";
  s.name = "fpu_m" + std::to_string(m);
  s.size = m;
  s.n_state = 2 * n;
  s.h = 0.01;
  std::vector<std::string> q, p, ones(n, "1"), q0(n, "0"), p0(n, "0");
  for (int i = 1; i <= n; ++i) q.push_back("q" + std::to_string(i)), p.push_back("p" + std::to_string(i));
  auto qi = [&](int i) { return "q" + std::to_string(i); };
  std::string stiff, soft = qi(1) + "^4";
  for (int i = 1; i <= m; ++i) stiff += std::string(i > 1 ? " + " : "") + "(" + qi(2 * i) + " - " + qi(2 * i - 1) + ")^2";
  for (int i = 1; i < m; ++i) soft += " + (" + qi(2 * i + 1) + " - " + qi(2 * i) + ")^4";
  soft += " + " + qi(n) + "^4";
  q0[0] = "(1 - 1/omega)/sqrt(2)", q0[1] = "(1 + 1/omega)/sqrt(2)", p0[1] = "sqrt(2)";
  std::ostringstream t;
  t << "# Written by tfem bench --only scaling (bench/scaling_models.cpp): the FPU chain of\n"
       "# models/fpu.toml with m = "
    << m << " stiff springs.\n"
    << "name = \"" << s.name << "\"\n"
    << "title = \"Fermi-Pasta-Ulam chain, m = " << m << "\"\n\n"
    << "[parameters]\nomega = 50.0\n\n"
    << "[coordinates]\nq = " << quoted_list(q) << "\np = " << quoted_list(p) << "\n\n"
    << "[natural]\n"
    << diagonal_matrix(ones) << "potential = \"omega^2/4*(" << stiff << ") + " << soft << "\"\n\n"
    << "[initial]\nq = " << quoted_list(q0) << "\np = " << quoted_list(p0) << "\n";
  s.toml = t.str();
  return s;
}

scaling_model nbody_model(int bodies) {
  if (bodies < 2) throw std::invalid_argument("nbody_model: at least 2 bodies");
  std::vector<body> system;
  if (bodies == 6) system.assign(solar_system, solar_system + 6);
  else if (bodies == 3) system.assign(solar_system, solar_system + 3);
  else system = circular_system(bodies);
  scaling_model s;
  s.family = "nbody";
  s.name = "nbody_" + std::to_string(bodies);
  s.size = bodies;
  s.n_state = 6 * bodies;
  s.h = 10.0;
  const char* axes[3] = {"x", "y", "z"};
  std::vector<std::string> q, p, diagonal, q0, p0;
  for (int i = 0; i < bodies; ++i)
    for (int c = 0; c < 3; ++c) {
      const std::string id = std::to_string(i);
      q.push_back(axes[c] + id);
      p.push_back(std::string("p") + axes[c] + id);
      diagonal.push_back("m" + id);
      q0.push_back(number(system[i].q[c]));
      const double v = system[i].v[c];
      p0.push_back(v < 0 ? "-m" + id + "*" + number(-v) : "m" + id + "*" + number(v));
    }
  std::string potential = "-G*(";
  bool first = true;
  for (int i = 0; i < bodies; ++i)
    for (int j = i + 1; j < bodies; ++j) {
      const std::string a = std::to_string(i), b = std::to_string(j);
      potential += std::string(first ? "" : " + ") + "m" + a + "*m" + b + "/sqrt((x" + a + " - x" + b + ")^2 + (y" + a +
                   " - y" + b + ")^2 + (z" + a + " - z" + b + ")^2)";
      first = false;
    }
  potential += ")";
  std::ostringstream t;
  t << "# Written by tfem bench --only scaling (bench/scaling_models.cpp): " << bodies
    << " gravitating bodies in 3D\n# (AU, days, solar masses; see bench/scaling_models.hpp for the initial data).\n"
    << "name = \"" << s.name << "\"\n"
    << "title = \"Gravitational " << bodies << "-body problem\"\n\n"
    << "[parameters]\nG = " << number(gravitational_constant) << "\n";
  for (int i = 0; i < bodies; ++i) t << "m" << i << " = " << number(system[i].m) << "\n";
  t << "\n[coordinates]\nq = " << quoted_list(q) << "\np = " << quoted_list(p) << "\n\n"
    << "[natural]\n"
    << diagonal_matrix(diagonal) << "potential = \"" << potential << "\"\n\n"
    << "[initial]\nq = " << quoted_list(q0) << "\np = " << quoted_list(p0) << "\n";
  s.toml = t.str();
  return s;
}

}  // namespace bench
