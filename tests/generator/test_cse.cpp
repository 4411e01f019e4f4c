// The common-subexpression pass and the C++ printer: shared subexpressions are
// computed once, integer powers become products, numbers print losslessly.
#include <gtest/gtest.h>

#include <regex>

#include <tfem/gen/cse.hpp>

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

}  // namespace
