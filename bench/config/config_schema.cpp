#include "bench/config/config_schema.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/config/yaml_input.h"

namespace mmrl::bench {
namespace {

std::string Scalar(const YAML::Node& n) {
  if (!n.IsScalar()) throw std::invalid_argument("not a single value");
  return n.Scalar();
}

double ParseDouble(const std::string& s) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) throw std::invalid_argument("'" + s + "'");
  return v;
}

long long ParseInt(const std::string& s) {
  long long v = 0;
  const char* begin = s.data() + (s.size() > 1 && s[0] == '+' ? 1 : 0);
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) throw std::invalid_argument("'" + s + "'");
  return v;
}

Location LocationOf(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

}  // namespace

std::string Location::Prefix() const {
  if (line <= 0) return file.empty() ? std::string() : file + ": ";
  return fmt::format("{}:{}:{}: ", file, line, column);
}

void ConfigSchema::AddEntry(const std::string& key, std::string type, const Spec& spec,
                            std::function<void(const YAML::Node&)> set, std::function<std::string()> show) {
  if (entries_.count(key)) throw std::logic_error("ConfigSchema: key '" + key + "' declared twice");
  std::string initial = show();
  entries_[key] = Entry{std::move(type), spec, std::move(set), std::move(show), std::move(initial)};
}

namespace {
std::string Show(double v) { return fmt::format("{}", v); }
std::string Show(const std::string& v) { return v; }
template <typename T>
std::string ShowList(const std::vector<T>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Show(v[i]);
  return out + "]";
}
}  // namespace

std::string ConfigSchema::Dump() const {
  std::string out;
  for (const auto& [key, entry] : entries_) out += key + ": " + entry.show() + "\n";
  return out;
}

void ConfigSchema::Add(const std::string& key, double* t, const Spec& spec) {
  AddEntry(
      key, "a number", spec, [t](const YAML::Node& n) { *t = ParseDouble(Scalar(n)); }, [t] { return Show(*t); });
}
void ConfigSchema::Add(const std::string& key, int* t, const Spec& spec) {
  AddEntry(
      key, "an integer", spec,
      [t](const YAML::Node& n) {
        const long long v = ParseInt(Scalar(n));
        if (v < INT32_MIN || v > INT32_MAX) throw std::invalid_argument("'" + n.Scalar() + "' (out of range)");
        *t = static_cast<int>(v);
      },
      [t] { return std::to_string(*t); });
}
void ConfigSchema::Add(const std::string& key, std::uint64_t* t, const Spec& spec) {
  AddEntry(
      key, "an integer >= 0", spec,
      [t](const YAML::Node& n) {
        const std::string s = Scalar(n);
        std::uint64_t v = 0;
        auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || ptr != s.data() + s.size()) throw std::invalid_argument("'" + s + "'");
        *t = v;
      },
      [t] { return std::to_string(*t); });
}
void ConfigSchema::Add(const std::string& key, bool* t, const Spec& spec) {
  AddEntry(
      key, "true or false", spec,
      [t](const YAML::Node& n) {
        const std::string s = Scalar(n);
        if (s == "true")
          *t = true;
        else if (s == "false")
          *t = false;
        else
          throw std::invalid_argument("'" + s + "'");
      },
      [t] { return std::string(*t ? "true" : "false"); });
}
void ConfigSchema::Add(const std::string& key, std::string* t, const Spec& spec) {
  AddEntry(
      key, "a name", spec, [t](const YAML::Node& n) { *t = Scalar(n); }, [t] { return *t; });
}
void ConfigSchema::Add(const std::string& key, std::vector<double>* t, const Spec& spec) {
  AddEntry(
      key, "a list of numbers", spec,
      [t](const YAML::Node& n) {
        if (!n.IsSequence()) throw std::invalid_argument("not a list");
        std::vector<double> out;
        for (const auto& item : n) out.push_back(ParseDouble(Scalar(item)));
        *t = std::move(out);
      },
      [t] { return ShowList(*t); });
}
void ConfigSchema::Add(const std::string& key, std::vector<std::string>* t, const Spec& spec) {
  AddEntry(
      key, "a list of names", spec,
      [t](const YAML::Node& n) {
        if (!n.IsSequence()) throw std::invalid_argument("not a list");
        std::vector<std::string> out;
        for (const auto& item : n) out.push_back(Scalar(item));
        *t = std::move(out);
      },
      [t] { return ShowList(*t); });
}

std::string ConfigSchema::RetiredHint(const std::string& key) const {
  std::string instead;
  for (const RetiredSetting& r : retired_) {
    const std::string line = r.line;
    if (line.substr(0, line.find(": ")) != key) continue;
    instead += fmt::format("{}`{}` is now `{}`", instead.empty() ? "" : ", ", line, r.replacement);
  }
  return instead.empty() ? "" : "a setting mmrl no longer has: " + instead + " (CHANGELOG.md)";
}

bool ConfigSchema::IsSection(const std::string& key) const {
  const auto it = entries_.lower_bound(key + ".");
  return it != entries_.end() && it->first.rfind(key + ".", 0) == 0;
}

void ConfigSchema::SetOne(const std::string& key, const YAML::Node& value, const Location& where) {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    if (IsSection(key)) {
      throw ConfigError(
          fmt::format("{}{}: a section, expected its keys below it ({}.<key>: value, or `mmrl keys` for them), "
                      "got a single value",
                      where.Prefix(), Printable(key), Printable(key)));
    }
    if (const std::string hint = RetiredHint(key); !hint.empty()) {
      throw ConfigError(fmt::format("{}{}: {}", where.Prefix(), key, hint));
    }
    throw ConfigError(fmt::format("{}{}: unknown key (see configs/paper.yaml for the known ones, or `mmrl keys`)",
                                  where.Prefix(), Printable(key)));
  }
  try {
    it->second.set(value);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}{}: expected {}, got {}", where.Prefix(), key, it->second.type, e.what()));
  }
  where_[key] = where;
}

void ConfigSchema::Walk(const YAML::Node& node, const std::string& prefix, const std::string& file) {
  for (const auto& kv : node) {
    const std::string name = kv.first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const YAML::Node& value = kv.second;
    const bool is_section = value.IsMap() && entries_.find(key) == entries_.end();
    if (is_section) {
      Walk(value, key, file);
    } else if (value.IsNull() && entries_.find(key) == entries_.end() && IsSection(key)) {
      continue;  // `gate:` with every key below it commented out: the section's defaults
    } else {
      // Once per file: `seed:` twice, or `gate.lambda:` beside `gate: {lambda: ...}`, would keep
      // whichever YAML gave last without a word.
      const Location here = LocationOf(kv.first, file);
      if (const auto first = in_file_.find(key); first != in_file_.end()) {
        throw ConfigError(fmt::format("{}{}: set twice in this file (first at line {}); remove one of them",
                                      here.Prefix(), Printable(key), first->second.line));
      }
      in_file_[key] = here;
      SetOne(key, value, here);
    }
  }
}

void ConfigSchema::Apply(const YAML::Node& root, const std::string& file) {
  in_file_.clear();
  if (root.IsNull()) return;
  if (!root.IsMap()) {
    throw ConfigError(fmt::format("{}expected a map of settings at the top level", LocationOf(root, file).Prefix()));
  }
  Walk(root, "", file);
}

void ConfigSchema::ApplyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(fmt::format("command line: override '{}': expected key=value", assignment));
  }
  SetText(assignment.substr(0, eq), assignment.substr(eq + 1), Location{"command line", 0, 0});
}

void ConfigSchema::SetText(const std::string& key, const std::string& text, const Location& where) {
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}{}: cannot read the value: {}", where.Prefix(), key, e.msg));
  }
  SetOne(key, value, where);
}

Location ConfigSchema::Where(const std::string& key) const {
  const auto it = where_.find(key);
  return it == where_.end() ? Location{} : it->second;
}

std::string ConfigSchema::Source(const std::string& key) const {
  const auto it = where_.find(key);
  if (it == where_.end()) return "default";
  const Location& w = it->second;
  return w.line > 0 ? fmt::format("{}:{}:{}", w.file, w.line, w.column) : w.file;
}

std::vector<KeyDoc> ConfigSchema::Docs() const {
  std::vector<KeyDoc> out;
  for (const auto& [key, e] : entries_) {
    const bool integer = e.type.find("integer") != std::string::npos;
    std::string range = e.spec.Range(integer);
    if (e.spec.allowed_names) range = "one of " + e.spec.allowed_names();
    if (e.spec.min_size > 0) range += (range.empty() ? "" : ", ") + fmt::format("at least {}", e.spec.min_size);
    if (e.spec.unique) range += (range.empty() ? "" : ", ") + std::string("distinct");
    if (e.spec.increasing) range += (range.empty() ? "" : ", ") + std::string("increasing");
    if (e.spec.file_name) range += (range.empty() ? "" : ", ") + std::string("letters, digits, . _ -");
    out.push_back({key, e.type, e.spec.unit, range, e.spec.doc, e.default_value});
  }
  return out;
}

std::vector<std::string> ConfigSchema::Keys() const {
  std::vector<std::string> keys;
  for (const auto& [k, v] : entries_) keys.push_back(k);
  return keys;
}

}  // namespace mmrl::bench
