// Reading model files: the shipped models parse; bad ones give one-line
// errors that name the file, the key and the reason.
#include <gtest/gtest.h>

#include <sstream>

#include <tfem/gen/derive.hpp>
#include <tfem/gen/model.hpp>
#include <tfem/gen/pipeline.hpp>

namespace {

const std::string good = R"(
name = "osc"
hamiltonian = "p^2/(2*m) + k*q^2/2"
[parameters]
m = 2.0
k = 3
[coordinates]
q = ["q"]
p = ["p"]
[initial]
q = ["1"]
p = ["0"]
)";

// Expects derive(read(text)) to fail with a message containing every fragment.
void expect_error(const std::string& text, std::vector<std::string> fragments) {
  try {
    tfem::gen::derive(tfem::gen::read_model_string(text, "bad.toml"));
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const tfem::gen::input_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.toml: ", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
    for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(Model, ShippedModelsParse) {
  for (const char* f : {"pendulum.toml", "double_pendulum.toml"}) {
    const auto m = tfem::gen::read_model_file(std::string(TFEM_SOURCE_DIR) + "/models/" + f);
    EXPECT_NO_THROW(tfem::gen::derive(m)) << f;
  }
  const auto dp = tfem::gen::derive(tfem::gen::read_model_file(std::string(TFEM_SOURCE_DIR) + "/models/double_pendulum.toml"));
  EXPECT_TRUE(dp.natural());
  EXPECT_EQ(dp.n, 2u);
}

TEST(Model, GoodModelDerives) {
  const auto d = tfem::gen::derive(tfem::gen::read_model_string(good, "good.toml"));
  ASSERT_EQ(d.grad.size(), 2u);
  EXPECT_TRUE(d.hess[0][1].is_zero());
  EXPECT_FALSE(d.hess[1][1].is_zero());
}

// H = 1/2 p' K p + V(q) with K constant is recognised as the natural system with M = K^-1
// (exactly, as a GiNaC expression), which --form eliminated needs; H with a p-q coupling, a
// q-dependent K, a term linear in p or an indefinite K is not.
TEST(Model, ConstantKineticEnergyIsRecognisedAsANaturalSystem) {
  const auto d = tfem::gen::derive(tfem::gen::read_model_string(good, "good.toml"));
  ASSERT_TRUE(d.constant_mass_from_hamiltonian);
  auto text_of = [](const GiNaC::ex& e) {
    std::ostringstream out;
    out << e;
    return out.str();
  };
  EXPECT_EQ(text_of(d.M[0][0]), "m");  // M = (1/m)^-1
  // V = H(q, 0) = k q^2 / 2 (GiNaC's order of the factors varies).
  const std::string V = text_of(d.V);
  EXPECT_EQ(V.find('p'), std::string::npos) << V;
  EXPECT_TRUE(V.find("q^2") != std::string::npos && V.find('k') != std::string::npos && V.find("1/2") != std::string::npos)
      << V;
  const auto two = tfem::gen::derive(tfem::gen::read_model_file(std::string(TFEM_SOURCE_DIR) + "/models/kepler.toml"));
  ASSERT_TRUE(two.constant_mass_from_hamiltonian);
  EXPECT_EQ(text_of(two.M[0][0]) + " " + text_of(two.M[0][1]) + " " + text_of(two.M[1][1]), "1 0 1");
  // A full K with n = 2: H = (p1^2 + p1 p2 + p2^2)/2, K = [[1, 1/2], [1/2, 1]], M = K^-1.
  const auto full = tfem::gen::derive(tfem::gen::read_model_string(
      R"(
name = "coupled"
hamiltonian = "(p1^2 + p1*p2 + p2^2)/2 + q1^2 + q2^2"
[coordinates]
q = ["q1", "q2"]
p = ["p1", "p2"]
[initial]
q = ["1", "0"]
p = ["0", "0"]
)",
      "coupled.toml"));
  ASSERT_TRUE(full.constant_mass_from_hamiltonian);
  EXPECT_EQ(text_of(full.M[0][0]), "4/3");
  EXPECT_EQ(text_of(full.M[0][1]), "-2/3");
  EXPECT_EQ(text_of(full.M[1][1]), "4/3");
  for (const char* h : {"p^2/(2*m) + q*p + k*q^2/2", "p^2*(1 + q^2)/(2*m) + k*q^2/2", "p^2/(2*m) + p + k*q^2/2",
                        "-p^2/(2*m) + k*q^2/2", "p^4/(2*m) + k*q^2/2"}) {
    std::string text = good;
    text.replace(text.find("p^2/(2*m) + k*q^2/2"), std::string("p^2/(2*m) + k*q^2/2").size(), h);
    EXPECT_FALSE(tfem::gen::derive(tfem::gen::read_model_string(text, "other.toml")).constant_mass_from_hamiltonian)
        << h;
  }
}

TEST(Model, BadInputNamesFileKeyAndReason) {
  expect_error("name = \"x\"\n[coordinates\n", {"TOML syntax error"});
  expect_error(replace(good, "k*q^2/2", "k*q^2/2 + w*q"), {"hamiltonian", "unknown name 'w'"});
  expect_error(replace(good, "p = [\"p\"]\n[initial]", "p = [\"p\", \"r\"]\n[initial]"), {"[coordinates] p", "has 2 names but q has 1"});
  expect_error(replace(good, "m = 2.0", "m = \"heavy\""), {"[parameters] m", "expected a number"});
  expect_error(replace(good, "name = \"osc\"", "name = \"Osc\""), {"name", "must match"});
  expect_error(replace(good, "hamiltonian = \"p^2/(2*m) + k*q^2/2\"", "hamiltonian = \"k*q^2/2\""), {"hamiltonian", "momentum"});
  expect_error(replace(good, "hamiltonian = \"p^2/(2*m) + k*q^2/2\"", ""), {"hamiltonian", "missing"});
  expect_error(replace(good, "q = [\"1\"]", "q = [\"q\"]"), {"[initial] q[0]", "may not appear here"});
  expect_error(replace(good, "k*q^2/2", "k*zeta(q)"), {"hamiltonian"});
  expect_error(replace(good, "k*q^2/2", "k*q^^2"), {"hamiltonian", "cannot parse"});
  expect_error(replace(good, "[initial]", "[initial]\nr = 1"), {"[initial] r", "unknown key"});
  expect_error(replace(good, "q = [\"q\"]", "q = [\"sin\"]"), {"[coordinates] q[0]", "reserved"});
  expect_error(replace(good, "p = [\"0\"]", "p = []"), {"[initial] p", "expected 1"});
  expect_error(replace(good, "k = 3", "k = 3\nm2 = inf"), {"[parameters] m2", "finite"});
}

// Numbers stand for expressions: q = [1, 0] reads as q = ["1", "0"], 0.1 as "0.1".
TEST(Model, NumbersAreAcceptedWhereExpressionsAre) {
  const auto m = tfem::gen::read_model_string(replace(replace(good, "q = [\"1\"]", "q = [1.25]"), "p = [\"0\"]", "p = [0.1]"),
                                         "numbers.toml");
  EXPECT_EQ(m.initial_q, std::vector<std::string>{"1.25"});
  EXPECT_EQ(m.initial_p, std::vector<std::string>{"0.1"});
  const auto i = tfem::gen::read_model_string(replace(good, "q = [\"1\"]", "q = [-3]"), "integer.toml");
  EXPECT_EQ(i.initial_q, std::vector<std::string>{"-3"});
  EXPECT_NO_THROW(tfem::gen::derive(m));
  // Names stay strings.
  expect_error(replace(good, "q = [\"q\"]", "q = [1]"), {"[coordinates] q[0]", "expected a string, got an integer"});
}

// GiNaC's parser reports every error at "line 0, column 0"; the message gives the column of
// a ** and says to write ^ instead.
TEST(Model, PowerWrittenAsDoubleStarGetsAHint) {
  expect_error(replace(good, "k*q^2/2", "k*q**2/2"),
               {"hamiltonian", "cannot parse", "'**' at column 16", "write powers with ^"});
  try {
    tfem::gen::derive(tfem::gen::read_model_string(replace(good, "k*q^2/2", "k*q^^2"), "bad.toml"));
    ADD_FAILURE();
  } catch (const tfem::gen::input_error& e) {
    EXPECT_EQ(std::string(e.what()).find("line 0, column 0"), std::string::npos) << e.what();
  }
}

// mass_diagonal = [...] is the diagonal mass matrix written by its diagonal.
TEST(Model, MassDiagonalIsTheDiagonalMassMatrix) {
  const std::string natural = R"(
name = "two"
[parameters]
m1 = 2.0
m2 = 3.0
[coordinates]
q = ["x", "y"]
p = ["px", "py"]
[natural]
MASS
potential = "x^2 + y^2"
[initial]
q = [1, 0]
p = [0, 1]
)";
  const auto by_diagonal =
      tfem::gen::read_model_string(replace(natural, "MASS", "mass_diagonal = [\"m1\", \"m2\"]"), "d.toml");
  const auto by_matrix = tfem::gen::read_model_string(
      replace(natural, "MASS", "mass_matrix = [[\"m1\", \"0\"], [\"0\", \"m2\"]]"), "m.toml");
  EXPECT_EQ(by_diagonal.mass_matrix, by_matrix.mass_matrix);
  expect_error(replace(natural, "MASS", "mass_diagonal = [\"m1\"]"), {"[natural] mass_diagonal", "expected 2 entries"});
  expect_error(replace(natural, "MASS", "mass_diagonal = [\"m1\", \"m2\"]\nmass_matrix = [[\"1\", \"0\"], [\"0\", \"1\"]]"),
               {"[natural] mass_diagonal", "not both"});
  // Refused before any code is generated: M = diag(m1, -1) is not positive definite.
  expect_error(replace(natural, "MASS", "mass_diagonal = [\"m1\", \"-1\"]"),
               {"[natural] mass_matrix", "not positive definite (it is constant)", "order 2 is -2"});
}

// [indices]: arrays repeated over an index, sums over values and pairs, parameter arrays.
// The expanded model derives to the same potential as the one written out by hand.
TEST(Model, IndexedFamiliesExpandToTheWrittenOutModel) {
  const std::string indexed = R"toml(
name = "chain"
[indices]
body = 3
[parameters]
k = 2.0
m = [1.0, 2.0, 3.0]
[coordinates]
q = ["x{body}", "y{body}"]
p = ["px{body}", "py{body}"]
[natural]
mass_diagonal = ["m{body}", "m{body}"]
potential = "k*sum(i in body, x{i}^2) - sum(i < j in body, m{i}*m{j}/sqrt((x{i} - x{j})^2 + (y{i} - y{j})^2))"
[initial]
q = [0, 1, 1, 0, 2, 1]
p = ["0", "m{body}"]
)toml";
  const std::string explicit_model = R"toml(
name = "chain"
[parameters]
k = 2.0
m0 = 1.0
m1 = 2.0
m2 = 3.0
[coordinates]
q = ["x0", "y0", "x1", "y1", "x2", "y2"]
p = ["px0", "py0", "px1", "py1", "px2", "py2"]
[natural]
mass_diagonal = ["m0", "m0", "m1", "m1", "m2", "m2"]
potential = "k*(x0^2 + x1^2 + x2^2) - m0*m1/sqrt((x0 - x1)^2 + (y0 - y1)^2) - m0*m2/sqrt((x0 - x2)^2 + (y0 - y2)^2) - m1*m2/sqrt((x1 - x2)^2 + (y1 - y2)^2)"
[initial]
q = [0, 1, 1, 0, 2, 1]
p = ["0", "m0", "0", "m1", "0", "m2"]
)toml";
  const auto a = tfem::gen::read_model_string(indexed, "indexed.toml");
  const auto b = tfem::gen::read_model_string(explicit_model, "explicit.toml");
  EXPECT_EQ(a.q_names, b.q_names);
  EXPECT_EQ(a.p_names, b.p_names);
  EXPECT_EQ(a.mass_matrix, b.mass_matrix);
  EXPECT_EQ(a.initial_p, b.initial_p);
  ASSERT_EQ(a.parameters.size(), 4u);
  EXPECT_EQ(a.parameters[1].name, "m0");
  EXPECT_EQ(a.parameters[3].value, 3.0);
  // The same stepper, to the byte (each derive has its own GiNaC symbols, so the
  // expressions themselves cannot be compared).
  const auto q = tfem::gen::parse_quadrature("gauss:2");
  EXPECT_EQ(tfem::gen::generate(a, 2, q, "chain.toml").header, tfem::gen::generate(b, 2, q, "chain.toml").header);
  // Errors name the key.
  expect_error(replace(indexed, "sum(i in body, x{i}^2)", "sum(i in bodies, x{i}^2)"),
               {"[natural] potential", "'bodies' is not an index of [indices]"});
  expect_error(replace(indexed, "sum(i in body, x{i}^2)", "x{i}^2"), {"[natural] potential", "{i}: not a summation index"});
  expect_error(replace(indexed, "body = 3", "body = 0"), {"[indices] body", "between 1 and 100000"});
}

TEST(Model, IndexedArrayErrorsNameTheKey) {
  const std::string base = R"toml(
name = "two"
[indices]
a = 2
b = 2
[coordinates]
q = ["x{a}"]
p = ["p{a}"]
[natural]
mass_diagonal = ["1", "1"]
potential = "sum(i in a, x{i}^2)"
[initial]
q = [0, 1]
p = [0, 0]
)toml";
  EXPECT_NO_THROW(tfem::gen::derive(tfem::gen::read_model_string(base, "ok.toml")));
  expect_error(replace(base, "q = [\"x{a}\"]", "q = [\"x{a}\", \"y{b}\"]"),
               {"[coordinates] q", "several indices"});
  expect_error(replace(base, "sum(i in a, x{i}^2)", "sum(i in a x{i}^2)"), {"[natural] potential", "expected sum("});
  expect_error(replace(base, "sum(i in a, x{i}^2)", "sum(i in a, x{i^2)"), {"[natural] potential"});
}

TEST(Model, MissingFileIsAnError) {
  EXPECT_THROW(tfem::gen::read_model_file("/nonexistent/model.toml"), tfem::gen::input_error);
}

}  // namespace

// [events]: a bare expression (both directions, not terminal) or a table with expression,
// direction and terminal; sorted by name like [invariants].
TEST(Model, EventsReadBareAndTableForms) {
  const auto m = tfem::gen::read_model_string(
      replace(good, "[initial]",
              "[events]\nzero = \"q\"\nstop = { expression = \"p - 1/2\", direction = \"falling\", terminal = true }\n"
              "up = { expression = \"q*p\", direction = \"rising\" }\n[initial]"),
      "events.toml");
  ASSERT_EQ(m.events.size(), 3u);
  EXPECT_EQ(m.events[0].name, "stop");
  EXPECT_EQ(m.events[0].text, "p - 1/2");
  EXPECT_EQ(m.events[0].direction, tfem::gen::event_direction::falling);
  EXPECT_TRUE(m.events[0].terminal);
  EXPECT_EQ(m.events[1].name, "up");
  EXPECT_EQ(m.events[1].direction, tfem::gen::event_direction::rising);
  EXPECT_FALSE(m.events[1].terminal);
  EXPECT_EQ(m.events[2].name, "zero");
  EXPECT_EQ(m.events[2].direction, tfem::gen::event_direction::both);
  const auto d = tfem::gen::derive(m);
  ASSERT_EQ(d.events.size(), 3u);
  EXPECT_EQ(GiNaC::ex_to<GiNaC::numeric>(d.events[2].subs(GiNaC::lst{d.q[0] == 3})).to_double(), 3.0);

  // The header declares what the runtime needs, in the same order.
  const std::string h =
      tfem::gen::generate(d.source, 1, tfem::gen::parse_quadrature("gauss:1"), "events.toml",
                          tfem::gen::form_request::automatic, tfem::gen::emitted_iteration::automatic)
          .header;
  for (const char* line : {"static constexpr int n_events = 3;",
                           "event_names{\"stop\", \"up\", \"zero\"};", "event_directions{-1, +1, 0};",
                           "event_terminal{true, false, false};", "static void events("})
    EXPECT_NE(h.find(line), std::string::npos) << line;
  // Without [events] the header has none of it (the runtime detects their absence).
  const std::string plain =
      tfem::gen::generate(tfem::gen::read_model_string(good, "good.toml"), 1, tfem::gen::parse_quadrature("gauss:1"),
                          "good.toml", tfem::gen::form_request::automatic, tfem::gen::emitted_iteration::automatic)
          .header;
  EXPECT_EQ(plain.find("n_events"), std::string::npos);
}

TEST(Model, EventErrorsNameTheKey) {
  auto with = [&](const std::string& events) { return replace(good, "[initial]", "[events]\n" + events + "\n[initial]"); };
  expect_error(with("zero = \"q + w\""), {"[events] zero", "unknown name 'w'"});
  expect_error(with("zero = { direction = \"rising\" }"), {"[events] zero expression", "missing"});
  expect_error(with("zero = { expression = \"q\", direction = \"up\" }"),
               {"[events] zero direction", "'up' is not a direction", "rising"});
  expect_error(with("zero = { expression = \"q\", terminal = 1 }"), {"[events] zero terminal", "true or false"});
  expect_error(with("zero = { expression = \"q\", when = 1 }"), {"[events] zero when", "unknown key"});
  expect_error(with("m = \"q\""), {"[events] m", "declared twice"});
  expect_error(with("H = \"q\""), {"[events] H", "column"});
  expect_error(with("zero = \"\""), {"[events] zero"});
  expect_error("events = 3\n" + good, {"[events]", "expected a table"});
}
