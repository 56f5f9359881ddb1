#include "common/params.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mmrl {
namespace {

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

bool InRange(double v, const Spec& s) {
  if (!std::isfinite(v)) return false;
  if (v == s.special) return true;
  const bool lo_ok = s.lo_open ? v > s.lo : v >= s.lo;
  const bool hi_ok = s.hi_open ? v < s.hi : v <= s.hi;
  return lo_ok && hi_ok;
}

[[noreturn]] void Fail(const std::string& key, const Spec& spec, const char* noun, const std::string& got) {
  throw ParameterError(key, fmt::format("expected {}, got {}", spec.Expected(noun), got));
}

}  // namespace

bool SafeFileName(const std::string& v) {
  if (v.empty() || v.front() == '.' || v.size() > kMaxFileName) return false;
  return std::all_of(v.begin(), v.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

ParameterError::ParameterError(std::string parameter, std::string problem)
    : ParameterError(std::vector<std::string>{std::move(parameter)}, std::move(problem)) {}

std::string WithoutNul(std::string text) {
  for (std::size_t at = text.find('\0'); at != std::string::npos; at = text.find('\0', at + 4)) {
    text.replace(at, 1, "\\x00");
  }
  return text;
}

ParameterError::ParameterError(std::vector<std::string> parameters, std::string problem)
    : std::invalid_argument(WithoutNul(Join(parameters) + ": " + problem)),
      parameters_(std::move(parameters)),
      problem_(std::move(problem)) {
  if (parameters_.empty()) throw std::logic_error("ParameterError without a parameter");
}

ParameterError ParameterError::Within(const std::string& prefix) const {
  std::vector<std::string> p;
  for (const auto& name : parameters_) p.push_back(prefix + "." + name);
  return ParameterError(std::move(p), problem_);
}

std::string Spec::Range(bool integer) const {
  auto num = [&](double v) { return integer ? fmt::format("{}", static_cast<long long>(v)) : fmt::format("{}", v); };
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  const std::string or_special = std::isnan(special) ? "" : fmt::format("{} ({}) or ", num(special), special_means);
  if (has_lo && has_hi)
    return or_special + fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", num(lo), num(hi), hi_open ? ")" : "]");
  if (has_lo) return or_special + fmt::format("{} {}", lo_open ? ">" : ">=", num(lo));
  if (has_hi) return or_special + fmt::format("{} {}", hi_open ? "<" : "<=", num(hi));
  return "";
}

std::string Spec::Expected(const char* kind) const {
  const std::string n = kind;
  const bool integer = n.find("integer") != std::string::npos;
  const bool list = n.find("list") != std::string::npos;
  std::string out = n;
  if (list && min_size > 0) out = fmt::format("{} (at least {})", out, min_size);
  if (list && unique) out += ", each once";
  if (list && increasing) out += ", increasing";
  const std::string range = Range(integer);
  if (!range.empty()) out += (list ? ", each " : " ") + range;
  if (allowed_names) out += fmt::format(" (known: {})", allowed_names());
  if (file_name)
    out += fmt::format(" of letters, digits, '.', '_' or '-' (not starting with '.', at most {})", kMaxFileName);
  return out;
}

void CheckValue(const std::string& key, double v, const Spec& spec) {
  if (!InRange(v, spec)) Fail(key, spec, "a number", fmt::format("{}", v));
}

void CheckValue(const std::string& key, int v, const Spec& spec) {
  if (!InRange(v, spec)) Fail(key, spec, "an integer", fmt::format("{}", v));
}

void CheckValue(const std::string& key, std::uint64_t v, const Spec& spec) {
  if (!InRange(static_cast<double>(v), spec)) Fail(key, spec, "an integer", fmt::format("{}", v));
}

void CheckValue(const std::string&, bool, const Spec&) {}

void CheckValue(const std::string& key, const std::string& v, const Spec& spec) {
  if (spec.file_name && !SafeFileName(v)) Fail(key, spec, "a name", fmt::format("'{}'", v));
  if (spec.allowed && !spec.allowed(v)) {
    throw ParameterError(key, fmt::format("unknown {} '{}', expected one of {}", spec.noun, v, spec.allowed_names()));
  }
}

void CheckValue(const std::string& key, const std::vector<double>& v, const Spec& spec) {
  if (v.size() < spec.min_size) Fail(key, spec, "a list of numbers", fmt::format("{} of them", v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!InRange(v[i], spec)) Fail(key, spec, "a list of numbers", fmt::format("{} (element {})", v[i], i + 1));
    if (spec.increasing && i > 0 && !(v[i] > v[i - 1])) {
      Fail(key, spec, "a list of numbers", fmt::format("{} after {} (element {})", v[i], v[i - 1], i + 1));
    }
    if (spec.unique && std::find(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v[i]) !=
                           v.begin() + static_cast<std::ptrdiff_t>(i)) {
      Fail(key, spec, "a list of numbers", fmt::format("{} twice", v[i]));
    }
  }
}

void CheckValue(const std::string& key, const std::vector<std::string>& v, const Spec& spec) {
  if (v.size() < spec.min_size) Fail(key, spec, "a list of names", fmt::format("{} of them", v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (spec.allowed && !spec.allowed(v[i])) {
      throw ParameterError(key,
                           fmt::format("unknown {} '{}', expected one of {}", spec.noun, v[i], spec.allowed_names()));
    }
    if (spec.file_name && !SafeFileName(v[i])) Fail(key, spec, "a list of names", fmt::format("'{}'", v[i]));
    if (spec.unique && std::find(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v[i]) !=
                           v.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw ParameterError(key, fmt::format("'{}' is listed twice", v[i]));
    }
  }
}

}  // namespace mmrl
