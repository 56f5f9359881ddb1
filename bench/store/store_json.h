// The JSON text of the store's list columns (overrides, confusion, cross log-loss, gates), so that
// `json.loads` in pandas or SQLite's json_each read them. Doubles are written with 17 significant
// digits and read with strtod, so they come back bit for bit; JSON has no NaN or infinities, so
// those are the strings "NaN", "Infinity" and "-Infinity" (as Python's json writes them unquoted).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mmrl::bench::json {

std::string Strings(const std::vector<std::string>& v);
std::string Ints(const std::vector<int>& v);
std::string Doubles(const std::vector<double>& v);
std::string Matrix(const std::vector<std::vector<long>>& m);
std::string Matrix(const std::vector<std::vector<double>>& m);

/// Readers of what the writers above wrote; StoreError on malformed text.
std::vector<std::string> ParseStrings(std::string_view text);
std::vector<int> ParseInts(std::string_view text);
std::vector<double> ParseDoubles(std::string_view text);
std::vector<std::vector<long>> ParseLongMatrix(std::string_view text);
std::vector<std::vector<double>> ParseDoubleMatrix(std::string_view text);

}  // namespace mmrl::bench::json
