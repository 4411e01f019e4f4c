// The common-subexpression pass (the expression DAG and the C++ printer): shared
// subexpressions are computed once, integer powers become products, numbers print
// losslessly, and the printed code computes the expressions.
#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include <tfem/gen/cse.hpp>

#ifndef TFEM_TEST_CXX
#define TFEM_TEST_CXX "c++"
#endif

using GiNaC::ex;
using GiNaC::symbol;

namespace {

std::function<std::string(const symbol&)> plain() {
  return [](const symbol& s) { return s.get_name(); };
}

int count(const std::string& hay, const std::string& needle) {
  int n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

TEST(Cse, SharedSubexpressionIsComputedOnce) {
  symbol x("x"), y("y");
  tfem::gen::cse_program prog(plain());
  const int a = prog.add_output(GiNaC::sin(x + y) * x);
  const int b = prog.add_output(GiNaC::sin(x + y) * y);
  const std::string temps = prog.temporaries("");
  const std::string all = temps + prog.output_code(a) + "\n" + prog.output_code(b);
  EXPECT_EQ(count(all, "std::sin"), 1) << all;
  EXPECT_EQ(prog.temporary_count(), 1u) << all;
}

TEST(Cse, IntegerPowersAreProductsBySquaring) {
  symbol x("x");
  tfem::gen::cse_program prog(plain());
  const int a = prog.add_output(GiNaC::pow(x, 2));
  const int b = prog.add_output(GiNaC::pow(x, 5));
  const std::string all = prog.temporaries("") + prog.output_code(a) + ";" + prog.output_code(b);
  EXPECT_EQ(all.find("pow"), std::string::npos) << all;
  // x^2 is shared: x^5 = (x^2)^2 * x needs 3 multiplications in all.
  EXPECT_EQ(count(all, "*"), 3) << all;
}

TEST(Cse, NegativeAndHalfPowers) {
  symbol x("x"), y("y");
  tfem::gen::cse_program prog(plain());
  const int a = prog.add_output(x / GiNaC::pow(y, 3));
  const int b = prog.add_output(1 / GiNaC::sqrt(x));
  const int c = prog.add_output(GiNaC::pow(x, GiNaC::numeric(3, 2)));
  const std::string t = prog.temporaries("");
  EXPECT_EQ(prog.output_code(a).find("pow"), std::string::npos);
  EXPECT_NE(prog.output_code(a).find("/"), std::string::npos);
  EXPECT_NE((t + prog.output_code(b)).find("std::sqrt(x)"), std::string::npos);
  EXPECT_EQ((t + prog.output_code(c)).find("pow"), std::string::npos);
  EXPECT_EQ(count(t + prog.output_code(b) + prog.output_code(c), "std::sqrt"), 1);
}

TEST(Cse, MultiplesShareTheirBody) {
  symbol x("x"), y("y");
  tfem::gen::cse_program prog(plain());
  const int a = prog.add_output(GiNaC::cos(x) * y);
  const int b = prog.add_output(-2 * GiNaC::cos(x) * y);
  const std::string all = prog.temporaries("") + prog.output_code(a) + ";" + prog.output_code(b);
  EXPECT_EQ(count(all, "std::cos"), 1) << all;
}

TEST(Cse, LiteralsAreLossless) {
  EXPECT_EQ(tfem::gen::cxx_literal(GiNaC::numeric(2)), "2.0");
  EXPECT_EQ(tfem::gen::cxx_literal(GiNaC::numeric(1, 3)), "(1.0 / 3)");
  EXPECT_EQ(tfem::gen::cxx_literal(GiNaC::numeric(0.1)), "0.1");
  // A value with 17 significant digits round-trips.
  const double v = 0.21132486540518711;
  EXPECT_EQ(std::strtod(tfem::gen::cxx_literal(GiNaC::numeric(v)).c_str(), nullptr), v);
  // Rationals beyond 2^53 are printed as their correctly rounded double.
  const GiNaC::numeric big = GiNaC::numeric("123456789012345678901/7");
  const std::string s = tfem::gen::cxx_literal(big);
  EXPECT_EQ(s.find('/'), std::string::npos) << s;
  EXPECT_EQ(std::strtod(s.c_str(), nullptr), 123456789012345678901.0 / 7);
}

TEST(Cse, SignsAndSubtraction) {
  symbol x("x"), y("y");
  tfem::gen::cse_program prog(plain());
  const int a = prog.add_output(x - 3 * y);
  prog.temporaries("");
  // GiNaC orders the terms of a sum by its own canonical order.
  const std::string c = prog.output_code(a);
  EXPECT_TRUE(c == "x - 3.0 * y" || c == "-3.0 * y + x") << c;
}

TEST(ExpressionDag, CoefficientsStayExact) {
  symbol x("x");
  tfem::gen::expression_dag dag([](const symbol& s) { return s.get_name(); });
  const tfem::gen::dag_node& n = dag.node(dag.add_root(x / 3));
  EXPECT_EQ(n.op, tfem::gen::dag_op::scale);
  EXPECT_TRUE(n.value == GiNaC::numeric(1, 3));
  EXPECT_FALSE(n.negative);
}

TEST(ExpressionDag, UseCountsAndRepeatedSquaring) {
  symbol x("x"), y("y");
  tfem::gen::expression_dag dag([](const symbol& s) { return s.get_name(); });
  const int a = dag.add_root(GiNaC::sin(x) * y);
  const int b = dag.add_root(GiNaC::sin(x) + GiNaC::pow(y, 4));
  const std::vector<int> uses = dag.use_counts();
  int sin_x = -1, y2 = -1;
  for (int c : dag.children(a))
    if (dag.node(c).op == tfem::gen::dag_op::call) sin_x = c;
  for (int c : dag.children(b))
    if (dag.node(c).op == tfem::gen::dag_op::square) y2 = dag.node(c).args[0];
  ASSERT_GE(sin_x, 0);
  ASSERT_GE(y2, 0);
  EXPECT_EQ(uses[sin_x], 2);  // one node for both roots
  // y^4 = (y^2)^2: y^2 is used twice by its square, y twice by y^2 and once by sin(x) y.
  EXPECT_EQ(dag.node(y2).op, tfem::gen::dag_op::square);
  EXPECT_EQ(uses[y2], 2);
  EXPECT_EQ(uses[dag.node(y2).args[0]], 3);
}

// The printed programs, compiled: the code of each expression, evaluated by the system
// compiler's doubles, is its value (GiNaC's evalf in 50 digits at the same points).

// Everything GiNaC's evalf is compared with: the outputs of one program.
struct cse_case {
  std::string name;
  std::vector<symbol> vars;
  std::vector<std::pair<double, double>> box;  // the interval of each variable's points
  std::vector<ex> outputs;
};

std::vector<ex> with_gradient(const ex& H, const std::vector<symbol>& vars) {
  std::vector<ex> out{H};
  for (const symbol& v : vars) out.push_back(H.diff(v));
  return out;
}

std::vector<cse_case> cse_cases() {
  std::vector<cse_case> cases;
  {  // pendulum: H = p^2/(2 m l^2) - m g l cos q, with g = 981/100
    symbol q("q"), p("p");
    const ex H = p * p / (2 * GiNaC::numeric(3, 2) * 4) - GiNaC::numeric(981, 100) * 3 / 2 * 2 * GiNaC::cos(q);
    cases.push_back({"pendulum", {q, p}, {{-3, 3}, {-2, 2}}, with_gradient(H, {q, p})});
  }
  {  // Kepler: negative half powers -1/2, -3/2, -5/2 (the Hessian) of one r^2
    symbol x("x"), y("y"), px("px"), py("py");
    const ex H = (px * px + py * py) / 2 - 1 / GiNaC::sqrt(x * x + y * y);
    std::vector<ex> out = with_gradient(H, {x, y, px, py});
    out.push_back(H.diff(x, 2));
    out.push_back(H.diff(x).diff(y));
    cases.push_back({"kepler", {x, y, px, py}, {{0.3, 2}, {-2, -0.3}, {-1, 1}, {-1, 1}}, out});
  }
  {  // Henon-Heiles: a polynomial with rational coefficients
    symbol x("x"), y("y"), px("px"), py("py");
    const ex H = (px * px + py * py + x * x + y * y) / 2 + x * x * y - GiNaC::pow(y, 3) / 3;
    cases.push_back({"henon_heiles", {x, y, px, py}, {{-1, 1}, {-1, 1}, {-1, 1}, {-1, 1}},
                     with_gradient(H, {x, y, px, py})});
  }
  {  // double pendulum: the inverse mass matrix's sin^2 and cos of q1 - q2, shared throughout
    symbol q1("q1"), q2("q2"), p1("p1"), p2("p2");
    const ex m1 = 1, m2 = 2, l1 = 1, l2 = GiNaC::numeric(3, 2), g = GiNaC::numeric(981, 100);
    const ex c = GiNaC::cos(q1 - q2), s = GiNaC::sin(q1 - q2);
    const ex H = (m2 * l2 * l2 * p1 * p1 + (m1 + m2) * l1 * l1 * p2 * p2 - 2 * m2 * l1 * l2 * p1 * p2 * c) /
                     (2 * m2 * l1 * l1 * l2 * l2 * (m1 + m2 * s * s)) -
                 (m1 + m2) * g * l1 * GiNaC::cos(q1) - m2 * g * l2 * GiNaC::cos(q2);
    cases.push_back({"double_pendulum", {q1, q2, p1, p2}, {{-2, 2}, {-2, 2}, {-1, 1}, {-1, 1}},
                     with_gradient(H, {q1, q2, p1, p2})});
  }
  {  // rationals, exp, sin, half and real powers, a symbolic exponent
    symbol x("x"), y("y");
    cases.push_back({"mixed",
                     {x, y},
                     {{0.5, 2}, {0.5, 2}},
                     {(x * x + 1) / (y * y + 2) + x / (3 * GiNaC::pow(y, 3)) - GiNaC::numeric(7, 5) * x * y,
                      GiNaC::exp(-x * x) * GiNaC::sin(x * y) + GiNaC::sqrt(x * x + y * y + 1) * GiNaC::cos(y),
                      GiNaC::pow(x, GiNaC::numeric(5, 2)) - GiNaC::pow(x * y, GiNaC::numeric(-7, 2)),
                      GiNaC::pow(x, GiNaC::numeric(1, 3)) + GiNaC::pow(x, y) + GiNaC::Pi * GiNaC::pow(y, 7),
                      -(x - y) * GiNaC::pow(y - x, 3) + GiNaC::log(x) * GiNaC::atan(y) / GiNaC::tanh(x)}});
  }
  return cases;
}

// The double x as an exact rational, so that evalf works in its own digits from it.
GiNaC::numeric exact(double x) {
  int e = 0;
  const double m = std::frexp(x, &e);
  const long mant = static_cast<long>(std::ldexp(m, 53));
  return GiNaC::numeric(mant) * GiNaC::numeric(2).power(e - 53);
}

// Runs a shell command; true on exit status 0.
bool run(const std::string& command) { return std::system(command.c_str()) == 0; }

std::string hexfloat(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

TEST(CseCompiled, ProgramsEvaluateTheirExpressions) {
  // The build's compiler, or $TFEM_TEST_CXX (to try another, or none).
  const char* env = std::getenv("TFEM_TEST_CXX");
  const std::string cxx = env && *env ? env : TFEM_TEST_CXX;
  if (!run("'" + cxx + "' --version > /dev/null 2>&1")) GTEST_SKIP() << "no C++ compiler (" << cxx << ")";
  char dir_template[] = "/tmp/tfem_test_cse_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::filesystem::path dir = dir_template;
  struct remove_on_exit {  // on every exit, failed assertions included
    std::filesystem::path dir;
    ~remove_on_exit() { std::filesystem::remove_all(dir); }
  } cleanup{dir};

  // Points: fixed seed, so that a failure reproduces.
  std::mt19937_64 rng(20261217);
  const int points = 20;
  const std::vector<cse_case> cases = cse_cases();
  std::vector<std::vector<std::vector<double>>> at(cases.size());  // case, point, variable
  std::ostringstream src;
  src << "#include <cmath>\n#include <cstdio>\n\n";
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const cse_case& k = cases[c];
    std::map<std::string, std::string> slot;
    for (std::size_t i = 0; i < k.vars.size(); ++i) slot[k.vars[i].get_name()] = "v[" + std::to_string(i) + "]";
    tfem::gen::cse_program prog([&](const symbol& s) { return slot.at(s.get_name()); });
    std::vector<int> handles;
    for (const ex& e : k.outputs) handles.push_back(prog.add_output(e));
    src << "static void " << k.name << "(const double* v, double* out) {\n" << prog.temporaries("  ");
    for (std::size_t o = 0; o < handles.size(); ++o) src << "  out[" << o << "] = " << prog.output_code(handles[o]) << ";\n";
    src << "}\n\n";
    for (int p = 0; p < points; ++p) {
      std::vector<double> v;
      for (const auto& [lo, hi] : k.box) v.push_back(std::uniform_real_distribution<double>(lo, hi)(rng));
      at[c].push_back(v);
    }
  }
  src << "int main() {\n  double out[16];\n";
  for (std::size_t c = 0; c < cases.size(); ++c)
    for (const auto& v : at[c]) {
      src << "  { const double v[] = {";
      for (double x : v) src << hexfloat(x) << ", ";
      src << "}; " << cases[c].name << "(v, out); for (int i = 0; i < " << cases[c].outputs.size()
          << "; ++i) std::printf(\"%a\\n\", out[i]); }\n";
    }
  src << "  return 0;\n}\n";
  std::ofstream(dir / "program.cpp") << src.str();

  // -std=c++17 (not gnu++17) keeps GCC from contracting a * b + c into an FMA.
  const std::string q = "'" + dir.string() + "/";
  ASSERT_TRUE(run("'" + cxx + "' -std=c++17 -O1 -o " + q + "program' " + q + "program.cpp' > " + q +
                  "compile.log' 2>&1"))
      << "the printed program does not compile:\n"
      << std::string(std::istreambuf_iterator<char>(std::ifstream(dir / "compile.log").rdbuf()), {});
  ASSERT_TRUE(run(q + "program' > " + q + "values.txt'"));
  std::ifstream values(dir / "values.txt");

  struct digits_guard {
    long saved = GiNaC::Digits;
    ~digits_guard() { GiNaC::Digits = saved; }
  } guard;
  GiNaC::Digits = 50;
  for (std::size_t c = 0; c < cases.size(); ++c)
    for (const auto& v : at[c]) {
      GiNaC::exmap point;
      for (std::size_t i = 0; i < v.size(); ++i) point[cases[c].vars[i]] = exact(v[i]);
      for (std::size_t o = 0; o < cases[c].outputs.size(); ++o) {
        std::string line;
        ASSERT_TRUE(std::getline(values, line)) << "the program printed too few values";
        const double got = std::strtod(line.c_str(), nullptr);
        const ex e = cases[c].outputs[o];
        const double want = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(point))).to_double();
        // Each double operation rounds with relative error <= 2^-53 = 1.1e-16, and the
        // error of a sum is bounded by that times the sum of its terms' magnitudes,
        // which is where these gradients cancel: so the scale is the largest of |value|
        // and the magnitudes of the top-level terms. Expressions of at most ~100
        // operations on any path stay below 1e-14 of that scale (measured here: at most
        // 7e-16, in Kepler's Hessian); 1e-13 leaves a factor 10 over the bound, while a
        // wrong sign, term, power or coefficient is off by far more (a relative change
        // of 1e-12 in every value fails 469 of the 500 comparisons).
        double scale = std::fabs(want);
        const ex top = GiNaC::expand(e);
        if (GiNaC::is_a<GiNaC::add>(top)) {
          double terms = 0;
          for (std::size_t i = 0; i < top.nops(); ++i)
            terms += std::fabs(GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(top.op(i).subs(point))).to_double());
          scale = std::max(scale, terms);
        }
        EXPECT_TRUE(std::isfinite(got)) << cases[c].name << " output " << o;
        EXPECT_LE(std::fabs(got - want), 1e-13 * scale)
            << cases[c].name << " output " << o << " at point " << &v - at[c].data() << ": " << got << " vs " << want;
      }
    }
  std::string extra;
  EXPECT_FALSE(std::getline(values, extra)) << "the program printed too many values";
}

}  // namespace
