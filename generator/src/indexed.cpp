#include <tfem/gen/indexed.hpp>

#include <cctype>
#include <set>
#include <stdexcept>

namespace tfem::gen {

namespace {

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The index position just after the ')' that closes the '(' at `open`.
std::size_t closing(const std::string& s, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < s.size(); ++i) {
    if (s[i] == '(') ++depth;
    else if (s[i] == ')' && --depth == 0) return i;
  }
  throw std::invalid_argument("unbalanced parentheses after 'sum('");
}

// "i in body" or "i < j in body": the dummy names and the range.
struct sum_spec {
  std::vector<std::string> dummies;
  std::string range;
};

sum_spec parse_spec(const std::string& text, const index_ranges& ranges) {
  const auto in = text.find(" in ");
  if (in == std::string::npos)
    throw std::invalid_argument("sum(" + text + ", ...): expected 'i in INDEX' or 'i < j in INDEX'");
  sum_spec s;
  s.range = trim(text.substr(in + 4));
  if (!ranges.count(s.range))
    throw std::invalid_argument("sum: '" + s.range + "' is not an index of [indices]");
  const std::string vars = trim(text.substr(0, in));
  const auto lt = vars.find('<');
  s.dummies.push_back(trim(vars.substr(0, lt)));
  if (lt != std::string::npos) s.dummies.push_back(trim(vars.substr(lt + 1)));
  for (const auto& d : s.dummies)
    if (d.empty() || !std::isalpha(static_cast<unsigned char>(d[0])))
      throw std::invalid_argument("sum(" + text + ", ...): '" + d + "' is not a name for the summation index");
  return s;
}

}  // namespace

std::string expand_indexed(const std::string& text, const index_ranges& ranges, const std::map<std::string, int>& values) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    // sum( at a word boundary
    if (text.compare(i, 4, "sum(") == 0 && (i == 0 || !ident_char(text[i - 1]))) {
      const std::size_t open = i + 3, close = closing(text, open);
      const std::string inside = text.substr(open + 1, close - open - 1);
      int depth = 0;
      std::size_t comma = std::string::npos;
      for (std::size_t c = 0; c < inside.size() && comma == std::string::npos; ++c) {
        if (inside[c] == '(') ++depth;
        else if (inside[c] == ')') --depth;
        else if (inside[c] == ',' && depth == 0) comma = c;
      }
      if (comma == std::string::npos) throw std::invalid_argument("sum(...): expected sum(i in INDEX, EXPRESSION)");
      const sum_spec spec = parse_spec(trim(inside.substr(0, comma)), ranges);
      const std::string body = inside.substr(comma + 1);
      const int n = ranges.at(spec.range);
      std::vector<std::string> terms;
      std::map<std::string, int> inner = values;
      for (int a = 0; a < n; ++a) {
        inner[spec.dummies[0]] = a;
        if (spec.dummies.size() == 1) {
          terms.push_back(expand_indexed(body, ranges, inner));
        } else {
          for (int b = a + 1; b < n; ++b) {
            inner[spec.dummies[1]] = b;
            terms.push_back(expand_indexed(body, ranges, inner));
          }
        }
      }
      std::string sum;
      for (const auto& t : terms) sum += (sum.empty() ? "" : " + ") + std::string("(") + trim(t) + ")";
      out += "(" + (sum.empty() ? std::string("0") : sum) + ")";
      i = close + 1;
      continue;
    }
    if (text[i] == '{') {
      const auto end = text.find('}', i);
      if (end == std::string::npos) throw std::invalid_argument("'{' without '}'");
      const std::string name = text.substr(i + 1, end - i - 1);
      const auto v = values.find(name);
      if (v == values.end())
        throw std::invalid_argument("{" + name + "}: not a summation index here" +
                                    std::string(ranges.count(name) ? " (an array that mentions it is repeated for each value; an expression needs sum(i in " + name + ", ...))" : ""));
      out += std::to_string(v->second);
      i = end + 1;
      continue;
    }
    out += text[i++];
  }
  return out;
}

std::string array_index(const std::vector<std::string>& entries, const index_ranges& ranges) {
  std::set<std::string> found;
  for (const auto& e : entries)
    for (const auto& [name, count] : ranges)
      if (e.find("{" + name + "}") != std::string::npos) found.insert(name);
  if (found.size() > 1)
    throw std::invalid_argument("the entries mention several indices ({" + *found.begin() + "}, {" + *found.rbegin() +
                                "}); an array is repeated over one index");
  return found.empty() ? "" : *found.begin();
}

}  // namespace tfem::gen
