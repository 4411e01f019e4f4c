// Indexed families in model files: the text of a model written once for any number of
// bodies or masses ([indices] body = 6), expanded before anything is parsed.
//   - an array of expressions or names that mentions {body} is a block repeated for
//     body = 0..5: q = ["x{body}", "y{body}"] is ["x0", "y0", "x1", "y1", ...];
//   - sum(i in body, EXPR) and sum(i < j in body, EXPR) are the sums of EXPR with {i}
//     (and {j}) replaced by the values 0..5 (pairs i < j), in parentheses;
//   - a parameter given as an array, m = [1.0, 0.5], is m0 = 1.0, m1 = 0.5.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace tfem::gen {

using index_ranges = std::map<std::string, int>;  // name -> count (values 0..count-1)

// Expands the sums and the placeholders bound in `values` (index or dummy -> value) in
// one expression. Throws std::invalid_argument with the reason (the caller adds file and key).
std::string expand_indexed(const std::string& text, const index_ranges& ranges,
                           const std::map<std::string, int>& values = {});

// The index an array's entries mention as {name} (empty if none); throws if they mention
// more than one.
std::string array_index(const std::vector<std::string>& entries, const index_ranges& ranges);

}  // namespace tfem::gen
