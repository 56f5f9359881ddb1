// The expression grammar of sweeps (see sweep.h): the key side ("gate.lambda",
// "zip(gate.lambda,gate.window)") and the value side ("5,10", "range(5,65,10)", ...). Errors are
// std::invalid_argument with the problem alone; the caller adds where it was written.
#pragma once

#include <string>
#include <vector>

namespace mmrl::bench {

/// The keys of a key side: one dotted key, or the keys of zip(k1,k2,...) (at least two, distinct).
std::vector<std::string> ParseSweepKeys(const std::string& lhs);

/// True when `expression` is one plain value (no top-level comma, no function): a fixed override.
bool IsPlainValue(const std::string& expression);

/// The values of an axis over `keys`: values[i][k] for keys[k] (tuples when zipped).
std::vector<std::vector<std::string>> ParseSweepValues(const std::vector<std::string>& keys,
                                                       const std::string& expression);

/// The items of `text` split at top-level commas (outside (), [], {} and quotes), trimmed;
/// refuses unbalanced brackets and unclosed quotes.
std::vector<std::string> SplitTopLevel(const std::string& text);

/// A computed number as value text: 12 significant digits, shortest form ("0.3", "1e-06", "20").
std::string NumberText(double v);

}  // namespace mmrl::bench
