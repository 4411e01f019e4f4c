#include <tfem/gen/model.hpp>

#include <tfem/gen/indexed.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <toml.hpp>

namespace tfem::gen {
namespace {

const char* type_name(const toml::value& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return "a boolean";
    case toml::value_t::integer: return "an integer";
    case toml::value_t::floating: return "a float";
    case toml::value_t::string: return "a string";
    case toml::value_t::array: return "an array";
    case toml::value_t::table: return "a table";
    default: return "a date or time";
  }
}

// Names become C++ identifiers in generated code and GiNaC symbols, so they are
// restricted; the reserved ones would clash with the emitter's own locals,
// temporaries (t_0, t_1, ...) or with the function names of the expression syntax.
std::string shortest_decimal(double x) {
  char buf[40];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

// Reserved: what the expression syntax gives a meaning (pi, I, the functions), the CSE
// temporaries t_0, t_1, ... and names ending in '_' (the generator's own, and its renaming
// of model names that clash with C++ or with the emitter's identifiers, cxx_names.hpp:
// R, K, h, g, int, ... are ordinary names).
bool is_reserved(const std::string& s) {
  static const std::set<std::string> reserved = {
      "pi", "Pi", "I", "Euler", "Catalan", "sin", "cos", "tan", "exp", "log", "sqrt", "sinh",
      "cosh", "tanh", "asin", "acos", "atan", "abs"};
  static const std::regex temp_name("t_[0-9]+");
  return reserved.count(s) > 0 || std::regex_match(s, temp_name) || s.back() == '_';
}

class reader {
 public:
  explicit reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw input_error(file_, key, reason);
  }

  const toml::value* find(const toml::value& table, const std::string& key) const {
    const auto& t = table.as_table();
    auto it = t.find(key);
    return it == t.end() ? nullptr : &it->second;
  }

  void only_keys(const toml::value& table, const std::string& where,
                 const std::set<std::string>& allowed) const {
    for (const auto& kv : table.as_table()) {
      if (!allowed.count(kv.first)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(where.empty() ? kv.first : where + " " + kv.first,
             "unknown key (allowed here: " + list + ")");
      }
    }
  }

  // An expression: a string, or a plain number (q = [1, 0]), which becomes the shortest
  // decimal text that reads back as the same double: 0.1 is read as if written "0.1", not
  // as the 17 digits of the binary double nearest to it.
  std::string string_at(const toml::value& v, const std::string& key) const {
    return expanded(raw_string_at(v, key), key, {});
  }

  // The sums and placeholders of [indices] expanded (indexed.hpp), errors at `key`.
  std::string expanded(const std::string& text, const std::string& key, const std::map<std::string, int>& values) const {
    if (text.find_first_of("{s") == std::string::npos) return text;
    try {
      return expand_indexed(text, indices_, values);
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
  }

  std::string raw_string_at(const toml::value& v, const std::string& key) const {
    if (v.is_integer()) return std::to_string(v.as_integer());
    if (v.is_floating()) {
      const double x = v.as_floating();
      if (!std::isfinite(x)) fail(key, "expected a finite number");
      return shortest_decimal(x);
    }
    if (!v.is_string()) fail(key, std::string("expected a string or a number, got ") + type_name(v));
    std::string s = v.as_string().str;
    if (s.find_first_not_of(" \t\r\n") == std::string::npos) fail(key, "empty expression");
    return s;
  }

  // A string that is not an expression (name, title): empty is not "an empty expression".
  std::string text_at(const toml::value& v, const std::string& key) const {
    if (!v.is_string()) fail(key, std::string("expected a string, got ") + type_name(v));
    return v.as_string().str;
  }

  double number_at(const toml::value& v, const std::string& key) const {
    double x;
    if (v.is_integer()) x = static_cast<double>(v.as_integer());
    else if (v.is_floating()) x = v.as_floating();
    else fail(key, std::string("expected a number, got ") + type_name(v));
    if (!std::isfinite(x)) fail(key, "expected a finite number");
    return x;
  }

  std::vector<std::string> string_array(const toml::value& v, const std::string& key) const {
    if (!v.is_array()) fail(key, std::string("expected an array of expressions, got ") + type_name(v));
    std::vector<std::string> raw;
    std::size_t i = 0;
    for (const auto& e : v.as_array()) raw.push_back(raw_string_at(e, key + "[" + std::to_string(i++) + "]"));
    return repeated(raw, key);
  }

  // Names ([coordinates]): strings only.
  std::vector<std::string> name_array(const toml::value& v, const std::string& key) const {
    if (!v.is_array()) fail(key, std::string("expected an array of strings, got ") + type_name(v));
    std::vector<std::string> raw;
    std::size_t i = 0;
    for (const auto& e : v.as_array()) {
      const std::string k = key + "[" + std::to_string(i++) + "]";
      if (!e.is_string()) fail(k, std::string("expected a string, got ") + type_name(e));
      raw.push_back(raw_string_at(e, k));
    }
    return repeated(raw, key);
  }

  // An array whose entries mention an index {b} is a block repeated for b = 0, 1, ...
  std::vector<std::string> repeated(const std::vector<std::string>& raw, const std::string& key) const {
    std::string index;
    try {
      index = array_index(raw, indices_);
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
    std::vector<std::string> out;
    const int count = index.empty() ? 1 : indices_.at(index);
    for (int b = 0; b < count; ++b)
      for (std::size_t i = 0; i < raw.size(); ++i) {
        std::map<std::string, int> values;
        if (!index.empty()) values[index] = b;
        out.push_back(expanded(raw[i], key + "[" + std::to_string(i) + "]", values));
      }
    return out;
  }

  void check_identifier(const std::string& s, const std::string& key) const {
    static const std::regex ident("[A-Za-z][A-Za-z0-9_]*");
    if (!std::regex_match(s, ident))
      fail(key, "'" + s + "' is not a valid name (letters, digits and _, starting with a letter)");
    if (is_reserved(s))
      fail(key, "'" + s + "' is a reserved name (" +
                    (s.back() == '_' ? std::string("names ending in '_' are the generator's")
                     : s.rfind("t_", 0) == 0 ? std::string("t_<digits> are the generator's temporaries")
                                             : std::string("it has a meaning in expressions")) +
                    ")");
  }

  // One [events] entry: a bare expression, or a table with expression, direction, terminal.
  template <class Claim>
  event_definition event_at(const std::string& name, const toml::value& v, Claim& claim) const {
    const std::string key = "[events] " + name;
    claim(name, key);
    if (name == "H" || name == "t") fail(key, "'" + name + "' is a column of trajectory.csv already");
    event_definition e;
    e.name = name;
    if (!v.is_table()) {
      e.text = string_at(v, key);
      return e;
    }
    only_keys(v, key, {"expression", "direction", "terminal"});
    const auto* expr = find(v, "expression");
    if (!expr) fail(key + " expression", "missing (the event function g(q, p), an expression)");
    e.text = string_at(*expr, key + " expression");
    if (const auto* dir = find(v, "direction")) {
      const std::string d = text_at(*dir, key + " direction");
      if (d == "rising") e.direction = event_direction::rising;
      else if (d == "falling") e.direction = event_direction::falling;
      else if (d == "both") e.direction = event_direction::both;
      else
        fail(key + " direction", "'" + d + "' is not a direction: rising (g from < 0 to >= 0), falling or both");
    }
    if (const auto* term = find(v, "terminal")) {
      if (!term->is_boolean()) fail(key + " terminal", std::string("expected true or false, got ") + type_name(*term));
      e.terminal = term->as_boolean();
    }
    return e;
  }

  model read(const toml::value& root) const {
    model m;
    m.file = file_;
    only_keys(root, "", {"name", "title", "hamiltonian", "indices", "parameters", "coordinates", "natural",
                         "invariants", "events", "step_control", "initial", "scene"});
    // TOML puts every key after a [table] header into that table: a top-level key written
    // below one lands there (and `hamiltonian` was then reported missing).
    for (const auto& [table, value] : root.as_table()) {
      if (!value.is_table() || table == "invariants" || table == "events") continue;  // named by the user
      for (const char* top : {"name", "title", "hamiltonian"})
        if (value.as_table().count(top))
          fail("[" + table + "] " + top, std::string("'") + top +
                                             "' is a top-level key: TOML puts every key below a [table] header into "
                                             "that table, so write it above [" + table + "] (before the first table)");
    }

    const toml::value* name = find(root, "name");
    if (!name) fail("name", "missing (the model's name, [a-z][a-z0-9_]*)");
    m.name = text_at(*name, "name");  // bad_input/bad_model_name_empty: was "empty expression"
    static const std::regex name_re("[a-z][a-z0-9_]*");
    if (!std::regex_match(m.name, name_re))
      fail("name", "'" + m.name + "' must match [a-z][a-z0-9_]*");
    if (const auto* t = find(root, "title")) m.title = text_at(*t, "title");  // free text: may be empty

    std::set<std::string> taken;
    auto claim = [&](const std::string& s, const std::string& key) {
      check_identifier(s, key);
      if (!taken.insert(s).second) fail(key, "'" + s + "' is declared twice");
    };

    // [indices] first: the other tables may be written in terms of them (indexed.hpp).
    indices_.clear();
    if (const auto* ind = find(root, "indices")) {
      if (!ind->is_table()) fail("[indices]", "expected a table");
      for (const auto& kv : ind->as_table()) {
        const std::string key = "[indices] " + kv.first;
        claim(kv.first, key);
        if (!kv.second.is_integer()) fail(key, std::string("expected an integer count, got ") + type_name(kv.second));
        const auto count = kv.second.as_integer();
        if (count < 1 || count > 100000) fail(key, "the count must be between 1 and 100000");
        indices_[kv.first] = static_cast<int>(count);
      }
    }

    if (const auto* params = find(root, "parameters")) {
      if (!params->is_table()) fail("parameters", "expected a table");
      // toml11 keeps tables unordered; sort by name so that generated code is reproducible.
      std::map<std::string, const toml::value*> sorted;
      for (const auto& kv : params->as_table()) sorted[kv.first] = &kv.second;
      for (const auto& kv : sorted) {
        const std::string key = "[parameters] " + kv.first;
        if (kv.second->is_array()) {  // m = [a, b, ...] is m0 = a, m1 = b, ...
          std::size_t i = 0;
          for (const auto& e : kv.second->as_array()) {
            const std::string name = kv.first + std::to_string(i), k = key + "[" + std::to_string(i++) + "]";
            claim(name, k);
            m.parameters.push_back({name, number_at(e, k)});
          }
          if (i == 0) fail(key, "an empty array");
          continue;
        }
        claim(kv.first, key);
        m.parameters.push_back({kv.first, number_at(*kv.second, key)});
      }
    }

    const toml::value* coords = find(root, "coordinates");
    if (!coords) fail("[coordinates]", "missing (q = [...], p = [...])");
    if (!coords->is_table()) fail("[coordinates]", "expected a table");
    only_keys(*coords, "[coordinates]", {"q", "p"});
    const auto* q = find(*coords, "q");
    const auto* p = find(*coords, "p");
    if (!q) fail("[coordinates] q", "missing");
    if (!p) fail("[coordinates] p", "missing (H needs the conjugate momenta)");
    m.q_names = name_array(*q, "[coordinates] q");
    m.p_names = name_array(*p, "[coordinates] p");
    if (m.q_names.empty()) fail("[coordinates] q", "needs at least one coordinate");
    if (m.p_names.size() != m.q_names.size())
      fail("[coordinates] p", "has " + std::to_string(m.p_names.size()) + " names but q has " +
                                  std::to_string(m.q_names.size()));
    for (std::size_t i = 0; i < m.q_names.size(); ++i)
      claim(m.q_names[i], "[coordinates] q[" + std::to_string(i) + "]");
    for (std::size_t i = 0; i < m.p_names.size(); ++i)
      claim(m.p_names[i], "[coordinates] p[" + std::to_string(i) + "]");
    const std::size_t n = m.q_names.size();

    const auto* ham = find(root, "hamiltonian");
    const auto* nat = find(root, "natural");
    if (ham && nat) fail("hamiltonian", "give either `hamiltonian` or [natural], not both");
    if (!ham && !nat) fail("hamiltonian", "missing: give `hamiltonian = \"...\"` or a [natural] table");
    if (ham) {
      if (ham->is_table()) fail("hamiltonian", "expected a string; note that a top-level key must come before any [table]");
      m.form = dynamics_form::hamiltonian;
      m.hamiltonian = string_at(*ham, "hamiltonian");
    } else {
      if (!nat->is_table()) fail("[natural]", "expected a table");
      only_keys(*nat, "[natural]", {"mass_matrix", "mass_diagonal", "potential"});
      m.form = dynamics_form::natural;
      const auto* mm = find(*nat, "mass_matrix");
      const auto* md = find(*nat, "mass_diagonal");
      const auto* pot = find(*nat, "potential");
      if (mm && md) fail("[natural] mass_diagonal", "give either mass_matrix or mass_diagonal, not both");
      if (!mm && !md) fail("[natural] mass_matrix", "missing (or give its diagonal as mass_diagonal)");
      if (!pot) fail("[natural] potential", "missing");
      m.potential = string_at(*pot, "[natural] potential");
      if (md) {
        // A diagonal M by its diagonal: n entries instead of n^2.
        const auto diagonal = string_array(*md, "[natural] mass_diagonal");
        if (diagonal.size() != n)
          fail("[natural] mass_diagonal", "expected " + std::to_string(n) + " entries (one per coordinate), got " +
                                              std::to_string(diagonal.size()));
        for (std::size_t i = 0; i < n; ++i) {
          std::vector<std::string> row(n, "0");
          row[i] = diagonal[i];
          m.mass_matrix.push_back(row);
        }
      } else {
        if (!mm->is_array() || mm->as_array().size() != n)
          fail("[natural] mass_matrix", "expected " + std::to_string(n) + " rows (one per coordinate)");
        std::size_t r = 0;
        for (const auto& row : mm->as_array()) {
          const std::string key = "[natural] mass_matrix[" + std::to_string(r++) + "]";
          auto entries = string_array(row, key);
          if (entries.size() != n)
            fail(key, "expected " + std::to_string(n) + " entries, got " + std::to_string(entries.size()));
          m.mass_matrix.push_back(entries);
        }
      }
    }

    if (const auto* inv = find(root, "invariants")) {
      if (!inv->is_table()) fail("[invariants]", "expected a table");
      std::map<std::string, const toml::value*> sorted;
      for (const auto& kv : inv->as_table()) sorted[kv.first] = &kv.second;
      for (const auto& kv : sorted) {
        const std::string key = "[invariants] " + kv.first;
        claim(kv.first, key);
        if (kv.first == "H" || kv.first == "t") fail(key, "'" + kv.first + "' is a column of trajectory.csv already");
        m.invariants.push_back({kv.first, string_at(*kv.second, key)});
      }
    }

    if (const auto* ev = find(root, "events")) {
      if (!ev->is_table()) fail("[events]", "expected a table");
      std::map<std::string, const toml::value*> sorted;
      for (const auto& kv : ev->as_table()) sorted[kv.first] = &kv.second;
      for (const auto& kv : sorted) m.events.push_back(event_at(kv.first, *kv.second, claim));
    }

    if (const auto* sc = find(root, "step_control")) {
      if (!sc->is_table()) fail("[step_control]", "expected a table");
      only_keys(*sc, "[step_control]", {"time_scale"});
      if (const auto* ts = find(*sc, "time_scale")) m.time_scale = string_at(*ts, "[step_control] time_scale");
    }

    const auto* init = find(root, "initial");
    if (!init) fail("[initial]", "missing (q = [...], p = [...])");
    if (!init->is_table()) fail("[initial]", "expected a table");
    only_keys(*init, "[initial]", {"q", "p"});
    const auto* iq = find(*init, "q");
    const auto* ip = find(*init, "p");
    if (!iq) fail("[initial] q", "missing");
    if (!ip) fail("[initial] p", "missing");
    m.initial_q = string_array(*iq, "[initial] q");
    m.initial_p = string_array(*ip, "[initial] p");
    if (m.initial_q.size() != n)
      fail("[initial] q", "has " + std::to_string(m.initial_q.size()) + " values, expected " + std::to_string(n));
    if (m.initial_p.size() != n)
      fail("[initial] p", "has " + std::to_string(m.initial_p.size()) + " values, expected " + std::to_string(n));

    if (const auto* sc = find(root, "scene")) {
      if (!sc->is_table()) fail("[scene]", "expected a table");
      only_keys(*sc, "[scene]", {"k", "quadrature", "h", "T"});
      if (const auto* k = find(*sc, "k")) {
        if (!k->is_integer()) fail("[scene] k", std::string("expected an integer, got ") + type_name(*k));
        // k < 1 was reported by the caller as a bad default quadrature ('gauss:0'), and toml11
        // saturates an integer beyond 64 bits to INT64_MAX silently (bad_input/scene_k_*).
        const std::int64_t kv = k->as_integer();
        if (kv < 1) fail("[scene] k", "the polynomial degree must be >= 1 (got " + std::to_string(kv) + ")");
        if (kv > (1 << 20)) fail("[scene] k", "the polynomial degree is far too large (got " + std::to_string(kv) + ")");
        m.defaults.k = static_cast<int>(kv);
      }
      if (const auto* qd = find(*sc, "quadrature")) m.defaults.quadrature = text_at(*qd, "[scene] quadrature");  // a rule's name, not an expression
      // Checked here too, so that `tfem gen` rejects them and `tfem run` names the file and
      // key instead of --h/--T (bad_input/scene_h_*, scene_T_negative).
      if (const auto* h = find(*sc, "h")) {
        m.defaults.h = number_at(*h, "[scene] h");
        if (!(*m.defaults.h > 0)) fail("[scene] h", "the time step must be a positive finite number");
      }
      if (const auto* T = find(*sc, "T")) {
        m.defaults.T = number_at(*T, "[scene] T");
        if (!(*m.defaults.T >= 0)) fail("[scene] T", "the end time must be a finite number >= 0");
      }
    }
    return m;
  }

 private:
  std::string file_;
  mutable index_ranges indices_;  // [indices], read first by read()
};

std::string first_line(const std::string& s) {
  std::istringstream in(s);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    out += (out.empty() ? "" : " ") + line.substr(line.find_first_not_of(" \t"));
    if (out.size() > 160) break;
  }
  return out;
}

// toml11 parses arrays and inline tables recursively: 10^4 nested '[' overflow the stack
// (bad_input/deep_nesting_toml_array). A model needs depth 2 (mass_matrix); reject
// anything deeper than max_toml_nesting before toml11 sees it. Strings and comments are
// skipped so that brackets inside them do not count.
constexpr int max_toml_nesting = 64;

void check_toml_nesting(const std::string& s, const std::string& file) {
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '#') {
      while (i + 1 < s.size() && s[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const std::string close(s.compare(i, 3, std::string(3, c)) == 0 ? 3 : 1, c);
      std::size_t j = i + close.size();
      while (j < s.size() && s.compare(j, close.size(), close) != 0) {
        if (close.size() == 1 && s[j] == '\n') break;  // unterminated: toml11 reports it
        if (c == '"' && s[j] == '\\') ++j;            // an escape in a basic string
        ++j;
      }
      i = std::min(j + close.size(), s.size()) - 1;
    } else if (c == '[' || c == '{') {
      if (++depth > max_toml_nesting) {
        const auto line = std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(i), '\n') + 1;
        throw input_error(file, "", "TOML syntax error: arrays or tables nested more than " +
                                        std::to_string(max_toml_nesting) + " deep (line " + std::to_string(line) + ")");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// toml11 3.7 reads out of bounds when a literal string holds invalid UTF-8 (it resets a
// location to an iterator of another buffer; found by fuzz/fuzz_model.cpp, ASan
// heap-buffer-overflow, bad_input/fuzz_invalid_utf8_literal_string). TOML is UTF-8, so
// check that first (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
void check_utf8(const std::string& s, const std::string& file) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = p[i];
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len != 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (p[i + k] & 0xC0) == 0x80;
    if (ok && len > 1) {
      unsigned cp = c & (0x7F >> len);
      for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (p[i + k] & 0x3F);
      ok = cp >= (len == 2 ? 0x80u : len == 3 ? 0x800u : 0x10000u) && cp <= 0x10FFFF && (cp < 0xD800 || cp > 0xDFFF);
    }
    if (!ok) {
      const auto line = std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(i), '\n') + 1;
      throw input_error(file, "", "TOML syntax error: not valid UTF-8 (byte " + std::to_string(i + 1) + ", line " +
                                      std::to_string(line) + ")");
    }
    i += len;
  }
}

}  // namespace

model read_model_string(const std::string& text, const std::string& file) {
  check_utf8(text, file);
  check_toml_nesting(text, file);
  toml::value root;
  try {
    std::istringstream in(text);
    root = toml::parse(in, file);
  } catch (const std::exception& e) {
    // toml11 reports a multi-line, annotated excerpt; keep it to one line.
    throw input_error(file, "", "TOML syntax error: " + first_line(e.what()));
  }
  return reader(file).read(root);
}

model read_model_file(const std::string& path) {
  // A directory opens as an empty stream and was reported as "name: missing".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw input_error(path, "", "is a directory, not a model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, "", "cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw input_error(path, "", "cannot read the file");
  return read_model_string(ss.str(), path);
}

}  // namespace tfem::gen
