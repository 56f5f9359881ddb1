#include "bench/config/sweep_expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "bench/config/sweep.h"

namespace mmrl::bench {
namespace {

using Error = std::invalid_argument;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

bool IsKey(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos) return false;
  return std::all_of(k.begin(), k.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
  });
}

// "name(args)" when the parenthesis after an identifier closes at the very end.
struct Call {
  std::string name, args;
};

std::optional<Call> AsCall(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
  if (i == 0 || i >= text.size() || text[i] != '(' || text.back() != ')') return std::nullopt;
  if (std::isdigit(static_cast<unsigned char>(text[0]))) return std::nullopt;
  int depth = 0;
  for (std::size_t j = i; j < text.size(); ++j) {
    if (text[j] == '(') ++depth;
    if (text[j] == ')' && --depth == 0 && j + 1 != text.size()) return std::nullopt;
  }
  return Call{text.substr(0, i), text.substr(i + 1, text.size() - i - 2)};
}

bool IsTuple(const std::string& text) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') return false;
  int depth = 0;
  for (std::size_t j = 0; j < text.size(); ++j) {
    if (text[j] == '(') ++depth;
    if (text[j] == ')' && --depth == 0 && j + 1 != text.size()) return false;
  }
  return true;
}

const char* const kFunctions = "choice, range, logrange, sample (over range, interval, loginterval)";

// A number argument: integer literal (sign, digits) or a finite float.
struct Number {
  double value = 0.0;
  bool integer = false;
  long long whole = 0;
};

Number ParseNumber(const std::string& fn, const std::string& text) {
  Number n;
  const char* b = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);
  const char* e = text.data() + text.size();
  auto [p, ec] = std::from_chars(b, e, n.whole);
  if (ec == std::errc() && p == e && !text.empty()) {
    n.integer = true;
    n.value = static_cast<double>(n.whole);
    return n;
  }
  auto [q, ec2] = std::from_chars(b, e, n.value);
  if (text.empty() || ec2 != std::errc() || q != e || !std::isfinite(n.value)) {
    throw Error(fmt::format("{}: expected a number, got '{}'", fn, text));
  }
  return n;
}

std::vector<std::string> Args(const Call& c) {
  std::vector<std::string> args = SplitTopLevel(c.args);
  if (args.size() == 1 && args[0].empty()) args.clear();
  for (const auto& a : args) {
    if (a.empty()) throw Error(fmt::format("{}: empty argument in '{}({})'", c.name, c.name, c.args));
  }
  return args;
}

std::vector<std::string> Range(const Call& c) {
  const auto args = Args(c);
  if (args.size() != 2 && args.size() != 3) {
    throw Error(fmt::format("range expects (start, stop[, step]), got {} argument{}", args.size(),
                            args.size() == 1 ? "" : "s"));
  }
  const Number start = ParseNumber("range", args[0]), stop = ParseNumber("range", args[1]);
  const Number step = args.size() == 3 ? ParseNumber("range", args[2]) : Number{1.0, true, 1};
  if (step.value == 0.0) throw Error("range step must not be 0");
  std::vector<std::string> out;
  const auto too_many = [&] {
    return Error(fmt::format("range({}) has more than {} values", c.args, kMaxSweepPoints));
  };
  if (start.integer && stop.integer && step.integer) {
    const long double span = static_cast<long double>(stop.whole) - start.whole;
    const long double count = std::ceil(span / step.whole);
    if (count > static_cast<long double>(kMaxSweepPoints)) throw too_many();
    for (long long i = 0; i < static_cast<long long>(count); ++i) {
      // modular arithmetic: exact whenever the value itself fits, even when i * step does not
      const auto v = static_cast<unsigned long long>(start.whole) +
                     static_cast<unsigned long long>(i) * static_cast<unsigned long long>(step.whole);
      out.push_back(std::to_string(static_cast<long long>(v)));
    }
  } else {
    // value i = start + i*step, kept while it lies before stop by more than 1e-9 steps
    const auto before_stop = [&](double i) {
      return (stop.value - (start.value + i * step.value)) / step.value > 1e-9;
    };
    const double estimate = std::ceil((stop.value - start.value) / step.value);
    if (estimate > static_cast<double>(kMaxSweepPoints)) throw too_many();
    double n = std::max(0.0, estimate);
    while (n > 0 && !before_stop(n - 1)) --n;
    while (before_stop(n)) ++n;
    for (double i = 0; i < n; ++i) out.push_back(NumberText(start.value + i * step.value));
  }
  if (out.empty()) throw Error(fmt::format("range({}) is empty", c.args));
  return out;
}

long long Count(const std::string& fn, const std::string& what, const std::string& text) {
  const Number n = ParseNumber(fn, text);
  if (!n.integer || n.whole < 1) throw Error(fmt::format("{} {} must be an integer >= 1, got '{}'", fn, what, text));
  if (n.whole > static_cast<long long>(kMaxSweepPoints)) {
    throw Error(fmt::format("{} {} must be at most {}, got {}", fn, what, kMaxSweepPoints, text));
  }
  return n.whole;
}

std::vector<std::string> LogRange(const Call& c) {
  const auto args = Args(c);
  if (args.size() != 3) throw Error(fmt::format("logrange expects (start, stop, num), got {} arguments", args.size()));
  const double start = ParseNumber("logrange", args[0]).value, stop = ParseNumber("logrange", args[1]).value;
  if (!(start > 0) || !(stop > 0)) {
    throw Error(fmt::format("logrange ends must be > 0, got {} and {}", args[0], args[1]));
  }
  const long long num = Count("logrange", "num", args[2]);
  std::vector<std::string> out;
  const double ls = std::log(start), le = std::log(stop);
  for (long long i = 0; i < num; ++i) {
    const double v = i == 0         ? start
                     : i == num - 1 ? stop
                                    : std::exp(ls + (le - ls) * static_cast<double>(i) / static_cast<double>(num - 1));
    out.push_back(NumberText(v));
  }
  return out;
}

double Uniform(std::uint64_t seed, std::uint64_t k) {
  return static_cast<double>(SampleDraw(seed, k) >> 11) * 0x1.0p-53;
}

std::vector<std::string> Sample(const Call& c) {
  const auto args = Args(c);
  std::optional<long long> n;
  std::optional<std::uint64_t> seed;
  std::optional<Call> domain;
  for (const auto& a : args) {
    const auto eq = a.find('=');
    const bool named = eq != std::string::npos && !AsCall(a);
    const std::string name = named ? Trim(a.substr(0, eq)) : "", value = named ? Trim(a.substr(eq + 1)) : "";
    if (!named) {
      if (domain) throw Error("sample takes one domain: range(...), interval(lo,hi) or loginterval(lo,hi)");
      domain = AsCall(a);
      if (!domain || (domain->name != "range" && domain->name != "interval" && domain->name != "loginterval")) {
        throw Error(fmt::format("sample: expected range(...), interval(lo,hi) or loginterval(lo,hi), got '{}'", a));
      }
    } else if (name == "n") {
      if (n) throw Error("sample: n given twice");
      n = Count("sample", "n", value);
    } else if (name == "seed") {
      if (seed) throw Error("sample: seed given twice");
      std::uint64_t s = 0;
      auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), s);
      if (value.empty() || ec != std::errc() || p != value.data() + value.size()) {
        throw Error(fmt::format("sample seed must be an integer >= 0, got '{}'", value));
      }
      seed = s;
    } else {
      throw Error(fmt::format("sample: unknown argument '{}' (expected n=N, seed=S)", name));
    }
  }
  if (!domain) throw Error("sample needs a domain: range(...), interval(lo,hi) or loginterval(lo,hi)");
  if (!n || !seed) throw Error("sample needs n=N and seed=S (the sample is drawn from the seed)");
  std::vector<std::string> out;
  if (domain->name == "range") {
    std::vector<std::string> all = Range(*domain);
    const std::size_t m = all.size();
    if (static_cast<std::size_t>(*n) > m) {
      throw Error(fmt::format("sample n={} exceeds the {} values of range({})", *n, m, domain->args));
    }
    std::vector<std::size_t> index(m);
    for (std::size_t i = 0; i < m; ++i) index[i] = i;
    for (std::size_t k = 0; k < static_cast<std::size_t>(*n); ++k) {
      const std::uint64_t pick = ((SampleDraw(*seed, k) >> 32) * static_cast<std::uint64_t>(m - k)) >> 32;
      std::swap(index[k], index[k + pick]);
    }
    index.resize(static_cast<std::size_t>(*n));
    std::sort(index.begin(), index.end());
    for (std::size_t i : index) out.push_back(all[i]);
    return out;
  }
  const auto dargs = Args(*domain);
  if (dargs.size() != 2) throw Error(fmt::format("{} expects (lo, hi), got {} arguments", domain->name, dargs.size()));
  const double lo = ParseNumber(domain->name, dargs[0]).value, hi = ParseNumber(domain->name, dargs[1]).value;
  if (!(lo < hi)) throw Error(fmt::format("{} needs lo < hi, got {} and {}", domain->name, dargs[0], dargs[1]));
  const bool log = domain->name == "loginterval";
  if (log && !(lo > 0)) throw Error(fmt::format("loginterval needs lo > 0, got {}", dargs[0]));
  std::vector<double> v;
  for (long long k = 0; k < *n; ++k) {
    const double u = Uniform(*seed, static_cast<std::uint64_t>(k));
    v.push_back(log ? std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u) : lo + (hi - lo) * u);
  }
  std::sort(v.begin(), v.end());
  for (double x : v) out.push_back(NumberText(x));
  return out;
}

// The values of one (non-zipped) item list.
std::vector<std::string> Values(const std::string& expression) {
  const std::vector<std::string> items = SplitTopLevel(expression);
  if (items.size() == 1) {
    if (const auto call = AsCall(items[0])) {
      if (call->name == "range") return Range(*call);
      if (call->name == "logrange") return LogRange(*call);
      if (call->name == "sample") return Sample(*call);
      if (call->name == "choice") return Values(call->args);
      if (call->name == "interval" || call->name == "loginterval") {
        throw Error(fmt::format("{0}(...) is a sampling domain: write sample({0}(lo,hi), n=N, seed=S)", call->name));
      }
      throw Error(fmt::format("unknown sweep function '{}' (known: {})", call->name, kFunctions));
    }
  }
  for (const auto& item : items) {
    if (item.empty()) throw Error(fmt::format("empty value in '{}'", expression));
    if (const auto call = AsCall(item)) {
      throw Error(fmt::format("'{}' inside a list of values: a list holds plain values only", item));
    }
    if (IsTuple(item)) throw Error(fmt::format("a tuple '{}' needs zipped keys: zip(k1,k2)=(a1,a2),(b1,b2)", item));
  }
  return items;
}

}  // namespace

std::vector<std::string> SplitTopLevel(const std::string& text) {
  std::vector<std::string> items;
  std::string open;  // the brackets still open, innermost last
  char quote = 0;
  std::size_t begin = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quote) {
      if (ch == '\\' && quote == '"') {
        ++i;
      } else if (ch == quote) {
        quote = 0;
      }
      continue;
    }
    if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '(' || ch == '[' || ch == '{') {
      open += ch;
    } else if (ch == ')' || ch == ']' || ch == '}') {
      const char want = ch == ')' ? '(' : ch == ']' ? '[' : '{';
      if (open.empty() || open.back() != want) throw Error(fmt::format("unbalanced '{}' in '{}'", ch, text));
      open.pop_back();
    } else if (ch == ',' && open.empty()) {
      items.push_back(Trim(text.substr(begin, i - begin)));
      begin = i + 1;
    }
  }
  if (quote) throw Error(fmt::format("unclosed quote in '{}'", text));
  if (!open.empty()) throw Error(fmt::format("unbalanced parentheses: '{}' not closed in '{}'", open.back(), text));
  items.push_back(Trim(text.substr(begin)));
  return items;
}

std::string NumberText(double v) {
  if (v == 0.0) return "0";
  const std::string rounded = fmt::format("{:.12g}", v);
  double r = 0.0;
  std::from_chars(rounded.data(), rounded.data() + rounded.size(), r);
  return fmt::format("{}", r);
}

std::vector<std::string> ParseSweepKeys(const std::string& lhs_in) {
  const std::string lhs = Trim(lhs_in);
  const auto call = AsCall(lhs);
  if (!call) {
    if (!IsKey(lhs)) throw Error(fmt::format("malformed key '{}' (expected dotted.key or zip(k1,k2,...))", lhs));
    return {lhs};
  }
  if (call->name != "zip") throw Error(fmt::format("malformed key '{}' (expected dotted.key or zip(k1,k2,...))", lhs));
  const std::vector<std::string> keys = SplitTopLevel(call->args);
  if (keys.size() < 2) throw Error(fmt::format("zip needs at least two keys, got '{}'", lhs));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!IsKey(keys[i])) throw Error(fmt::format("malformed key '{}' in '{}'", keys[i], lhs));
    if (std::find(keys.begin(), keys.begin() + static_cast<long>(i), keys[i]) != keys.begin() + static_cast<long>(i)) {
      throw Error(fmt::format("key '{}' zipped twice in '{}'", keys[i], lhs));
    }
  }
  return keys;
}

bool IsPlainValue(const std::string& expression) {
  const std::vector<std::string> items = SplitTopLevel(expression);
  return items.size() == 1 && !AsCall(items[0]) && !IsTuple(items[0]);
}

std::vector<std::vector<std::string>> ParseSweepValues(const std::vector<std::string>& keys,
                                                       const std::string& expression) {
  if (Trim(expression).empty()) throw Error("empty value");
  std::vector<std::vector<std::string>> out;
  if (keys.size() == 1) {
    for (auto& v : Values(expression)) out.push_back({std::move(v)});
    return out;
  }
  for (const auto& item : SplitTopLevel(expression)) {
    if (!IsTuple(item)) {
      throw Error(fmt::format("expected tuples of {} values, (a1,a2),(b1,b2), got '{}'", keys.size(), item));
    }
    std::vector<std::string> tuple = SplitTopLevel(item.substr(1, item.size() - 2));
    if (tuple.size() != keys.size()) {
      throw Error(fmt::format("tuple '{}' has {} value{}, expected {} (one per zipped key)", item, tuple.size(),
                              tuple.size() == 1 ? "" : "s", keys.size()));
    }
    for (const auto& v : tuple) {
      if (v.empty() || AsCall(v) || IsTuple(v)) throw Error(fmt::format("tuple '{}': expected plain values", item));
    }
    out.push_back(std::move(tuple));
  }
  return out;
}

}  // namespace mmrl::bench
