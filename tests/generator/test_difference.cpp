// The difference rules (tfem/gen/difference.hpp): for every shipped model the rewritten
// H(z + dz) - H(z) (natural form: V and the entries of M) is the difference itself, checked
// in 60-digit arithmetic at random points; a function without a rule leaves the quadrature
// guard in the header; only the rules (26) and (47) get the kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <tfem/gen/derive.hpp>
#include <tfem/gen/difference.hpp>
#include <tfem/gen/model.hpp>
#include <tfem/gen/pipeline.hpp>
#include <tfem/gen/quadrature.hpp>

namespace {

using GiNaC::ex;

// |rewritten - (e(z + dz) - e(z))| relative to |dz| (the difference's own scale, since
// e(z + dz) - e(z) = O(|dz|)) at `trials` random points, evaluated with 60 digits: the
// rules are identities, so what is left is the 60-digit rounding.
double worst_defect(const tfem::gen::derived_model& d, const ex& e, const ex& rewritten, int trials) {
  std::vector<GiNaC::symbol> z = d.q;
  z.insert(z.end(), d.p.begin(), d.p.end());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0.3, 1.7), step(-0.05, 0.05);
  GiNaC::Digits = 60;
  double worst = 0;
  for (int t = 0; t < trials; ++t) {
    GiNaC::exmap at1, at2, all;
    double size = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      // Rational values: exact inputs, so the defect is the rules' and not the inputs' rounding.
      const GiNaC::numeric zi(static_cast<long>(value(rng) * 1e6), 1000000L),
          di(static_cast<long>(step(rng) * 1e9), 1000000000L);
      at1[z[i]] = zi;
      at2[z[i]] = zi + di;
      all[z[i]] = zi;
      all[d.dz[i]] = di;
      size = std::max(size, std::fabs(di.to_double()));
    }
    for (const auto& s : d.params) {
      const GiNaC::numeric v(static_cast<long>(value(rng) * 1e6), 1000000L);
      at1[s] = v;
      at2[s] = v;
      all[s] = v;
    }
    const ex direct = (e.subs(at2) - e.subs(at1)).evalf();
    const ex rules = rewritten.subs(all).evalf();
    const double defect = GiNaC::ex_to<GiNaC::numeric>(GiNaC::abs(direct - rules).evalf()).to_double();
    worst = std::max(worst, defect / size);
  }
  GiNaC::Digits = 17;
  return worst;
}

TEST(Difference, ShippedModelsHaveTheirDifferences) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(TFEM_SOURCE_DIR) + "/models")) {
    if (entry.path().extension() != ".toml") continue;
    const auto d = tfem::gen::derive(tfem::gen::read_model_file(entry.path().string()));
    ASSERT_TRUE(d.has_difference()) << entry.path() << ": " << d.difference_missing;
    double worst = 0;
    if (!d.natural()) {
      worst = worst_defect(d, d.H, d.H_difference, 20);
    } else {
      worst = worst_defect(d, d.V, d.V_difference, 20);
      for (std::size_t r = 0; r < d.n; ++r)
        for (std::size_t c = 0; c < d.n; ++c) worst = std::max(worst, worst_defect(d, d.M[r][c], d.M_difference[r][c], 5));
    }
    std::printf("  %s: worst |rules - direct| / |dz| = %.2g\n", entry.path().filename().c_str(), worst);
    // 60 digits: 1e-50 leaves room for the growth of the rounding through a few hundred operations.
    EXPECT_LT(worst, 1e-50) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

const std::string with_log = R"toml(
name = "logarithmic"
hamiltonian = "p^2/2 + log(1 + q^2)"
[coordinates]
q = ["q"]
p = ["p"]
[initial]
q = ["1"]
p = ["0"]
)toml";

TEST(Difference, EveryRuleOfTheHeader) {
  // One expression with each function and power that has a rule.
  GiNaC::symbol x("x"), y("y"), dx("d_x_"), dy("d_y_");
  const ex e = GiNaC::sin(x) * GiNaC::cos(y) + GiNaC::exp(x * y) + GiNaC::sinh(x) - GiNaC::cosh(y) + GiNaC::tan(x) +
               GiNaC::tanh(y) + GiNaC::pow(x, 3) / y + GiNaC::sqrt(x * x + y) + GiNaC::pow(x + y, GiNaC::numeric(-3, 2));
  const auto r = tfem::gen::difference(e, {x, y}, {dx, dy});
  ASSERT_TRUE(r.value) << r.missing;
  GiNaC::Digits = 60;
  const GiNaC::numeric x0(3, 7), y0(5, 9), hx(1, 1000000), hy(-3, 10000000);
  const ex direct = (e.subs(GiNaC::lst{x == x0 + hx, y == y0 + hy}) - e.subs(GiNaC::lst{x == x0, y == y0})).evalf();
  const ex rules = r.value->subs(GiNaC::lst{x == x0, y == y0, dx == hx, dy == hy}).evalf();
  const double defect = GiNaC::ex_to<GiNaC::numeric>(GiNaC::abs(direct - rules).evalf()).to_double();
  GiNaC::Digits = 17;
  EXPECT_LT(defect, 1e-55);
  // log has no rule (it would need log1p): named, and nothing else is claimed.
  const auto l = tfem::gen::difference(GiNaC::log(x) + x, {x}, {dx});
  EXPECT_FALSE(l.value);
  EXPECT_NE(l.missing.find("log"), std::string::npos) << l.missing;
}

TEST(Difference, OnlyRules26And47GetTheKernelAndAMissingRuleKeepsTheGuard) {
  const auto m = tfem::gen::read_model_file(std::string(TFEM_SOURCE_DIR) + "/models/pendulum.toml");
  for (const char* q : {"discrete-gradient", "exact"}) {
    const auto g = tfem::gen::generate(m, 1, tfem::gen::parse_quadrature(q), "pendulum.toml");
    EXPECT_NE(g.header.find("hamiltonian_difference"), std::string::npos) << q;
    EXPECT_EQ(g.header.find("guard_nodes"), std::string::npos) << q;
  }
  for (const char* q : {"gauss:2", "midpoint"}) {
    const auto g = tfem::gen::generate(m, 1, tfem::gen::parse_quadrature(q), "pendulum.toml");
    EXPECT_EQ(g.header.find("hamiltonian_difference"), std::string::npos) << q;
  }
  // discrete-gradient with k > 1 gets the kernel too (the runtime's end-value refinement),
  // equip and plain Gauss do not.
  const auto dg2 = tfem::gen::generate(m, 2, tfem::gen::parse_quadrature("discrete-gradient"), "pendulum.toml");
  EXPECT_NE(dg2.header.find("hamiltonian_difference"), std::string::npos);
  EXPECT_NE(dg2.header.find("extended_refinement = true"), std::string::npos);
  for (const char* q : {"equip", "gauss:2"}) {
    const auto g = tfem::gen::generate(m, 2, tfem::gen::parse_quadrature(q), "pendulum.toml");
    EXPECT_EQ(g.header.find("hamiltonian_difference"), std::string::npos) << q;
    EXPECT_EQ(g.header.find("extended_refinement"), std::string::npos) << q;
  }
  const auto log_model = tfem::gen::read_model_string(with_log, "logarithmic.toml");
  const auto d = tfem::gen::derive(log_model);
  EXPECT_FALSE(d.has_difference());
  const auto g = tfem::gen::generate(log_model, 1, tfem::gen::parse_quadrature("discrete-gradient"), "logarithmic.toml");
  EXPECT_EQ(g.header.find("hamiltonian_difference"), std::string::npos);
  EXPECT_NE(g.header.find("guard_nodes"), std::string::npos);
}

}  // namespace
