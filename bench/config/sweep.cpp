#include "bench/config/sweep.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "bench/config/yaml_input.h"

#include "bench/config/config_loader.h"
#include "bench/config/sweep_expression.h"

namespace mmrl::bench {
namespace {

Location At(const YAML::Node& n, const std::string& file) {
  const YAML::Mark m = n.Mark();
  return m.line < 0 ? Location{file, 0, 0} : Location{file, m.line + 1, m.column + 1};
}

std::string KeyText(const std::vector<std::string>& keys) {
  if (keys.size() == 1) return keys[0];
  std::string s = "zip(";
  for (std::size_t i = 0; i < keys.size(); ++i) s += (i ? "," : "") + keys[i];
  return s + ")";
}

[[noreturn]] void Fail(const Location& where, const std::string& key, const std::string& what) {
  throw ConfigError(fmt::format("{}{}: {}", where.Prefix(), key, what));
}

// Reads a sweep file's nodes: every scalar through Scalar() so that quoting mistakes are caught.
class FileReader {
 public:
  FileReader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  // The text of a scalar node; refuses a quote that the file never closes (yaml-cpp accepts one
  // at the end of the file).
  std::string Scalar(const YAML::Node& n, const std::string& key) const {
    const YAML::Mark m = n.Mark();
    if (m.pos >= 0 && static_cast<std::size_t>(m.pos) < text_.size()) {
      const char q = text_[static_cast<std::size_t>(m.pos)];
      if (q == '"' || q == '\'') {
        bool closed = false;
        for (std::size_t i = static_cast<std::size_t>(m.pos) + 1; i < text_.size() && !closed; ++i) {
          if (q == '"' && text_[i] == '\\') {
            ++i;  // an escaped character
          } else if (q == '\'' && text_[i] == q && i + 1 < text_.size() && text_[i + 1] == q) {
            ++i;  // '' inside single quotes
          } else if (text_[i] == q) {
            closed = true;
          }
        }
        if (!closed) Fail(bench::At(n, file_), key, "unterminated quote");
      }
    }
    return n.Scalar();
  }

  // A value node as override text: a scalar, or a sequence of scalars as "[a, b]".
  std::string ValueText(const YAML::Node& n, const std::string& key) const {
    if (n.IsScalar()) return Quoted(Scalar(n, key));
    if (n.IsSequence()) {
      std::string s = "[";
      bool first = true;
      for (const auto& item : n) {
        s += (first ? "" : ", ") + ValueText(item, key);
        first = false;
      }
      return s + "]";
    }
    Fail(bench::At(n, file_), key,
         n.IsNull() ? "expected a value, got nothing" : "expected a value or a list, got a map");
  }

  Location At(const YAML::Node& n) const { return bench::At(n, file_); }
  const std::string& File() const { return file_; }

 private:
  // Scalars that would not read back as the same text are double-quoted.
  static std::string Quoted(const std::string& s) {
    const bool plain = !s.empty() && s.find_first_of(",[]{}()#:'\"&*!|>%@`") == std::string::npos && s.front() != ' ' &&
                       s.back() != ' ' && s != "-" && s != "?" &&
                       !(s.size() > 1 && (s[0] == '-' || s[0] == '?') && s[1] == ' ');
    if (plain) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  }

  const std::string& text_;
  std::string file_;
};

// An entry before it is sorted into axes and fixed overrides.
struct Entry {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;
  std::string expression;
  bool fixed = false;
  Location key_where, where;
};

std::vector<std::string> Keys(const std::string& lhs, const Location& key_where) {
  try {
    return ParseSweepKeys(lhs);
  } catch (const std::invalid_argument& ex) {
    Fail(key_where, lhs, ex.what());
  }
}

// Parses "lhs" = "expression" into an entry; grammar errors are placed at `where`.
Entry MakeEntry(const std::string& lhs, const std::string& expression, const Location& key_where,
                const Location& where) {
  Entry e;
  e.key_where = key_where;
  e.where = where;
  e.expression = expression;
  e.keys = Keys(lhs, key_where);
  try {
    e.fixed = e.keys.size() == 1 && IsPlainValue(expression);
    e.values = ParseSweepValues(e.keys, expression);
  } catch (const std::invalid_argument& ex) {
    Fail(where, KeyText(e.keys), ex.what());
  }
  return e;
}

// A sweep: entry of the file, whose value is an expression or a YAML list of values (tuples).
Entry FileSweepEntry(const FileReader& r, const YAML::Node& key, const YAML::Node& value) {
  const std::string lhs = r.Scalar(key, key.Scalar());
  if (value.IsScalar()) return MakeEntry(lhs, r.Scalar(value, lhs), r.At(key), r.At(value));
  if (!value.IsSequence() || value.size() == 0) {
    Fail(value.IsNull() ? r.At(key) : r.At(value), lhs,
         "expected an expression (5,10 or range(5,65,10)) or a list of values");
  }
  Entry e;
  e.keys = Keys(lhs, r.At(key));
  e.key_where = r.At(key);
  e.where = r.At(value);
  e.expression = "[";
  for (const auto& item : value) {
    if (e.keys.size() > 1 && item.IsSequence()) {
      if (item.size() != e.keys.size()) {
        Fail(r.At(item), lhs,
             fmt::format("tuple of {} values, expected {} (one per zipped key)", item.size(), e.keys.size()));
      }
      std::vector<std::string> tuple;
      for (const auto& v : item) tuple.push_back(r.ValueText(v, lhs));
      e.values.push_back(std::move(tuple));
    } else if (e.keys.size() > 1) {
      const Entry one = MakeEntry(lhs, r.Scalar(item, lhs), r.At(key), r.At(item));
      if (one.values.size() != 1) Fail(r.At(item), lhs, "expected one tuple per list item");
      e.values.push_back(one.values[0]);
    } else {
      e.values.push_back({r.ValueText(item, lhs)});
    }
    e.expression += (e.expression.size() > 1 ? ", " : "") + r.ValueText(item, lhs);
  }
  e.expression += "]";
  return e;
}

// A fixed: entry of the file: one value (a scalar, or a list as the value itself).
Entry FileFixedEntry(const FileReader& r, const YAML::Node& key, const YAML::Node& value) {
  const std::string lhs = r.Scalar(key, key.Scalar());
  if (value.IsNull()) Fail(r.At(key), lhs, "expected a value, got nothing");
  const std::string text = value.IsScalar() ? r.Scalar(value, lhs) : r.ValueText(value, lhs);
  Entry e = MakeEntry(lhs, text, r.At(key), r.At(value));
  if (!e.fixed) Fail(r.At(value), KeyText(e.keys), "expected one value, got a sweep expression (put it under sweep:)");
  return e;
}

// Sorts entries into the spec, refusing a key given twice.
void AddEntries(SweepSpec& spec, const std::vector<Entry>& entries) {
  std::map<std::string, Location> seen;
  for (const auto& e : entries) {
    for (const auto& k : e.keys) {
      const auto [it, fresh] = seen.emplace(k, e.key_where);
      if (!fresh) {
        const Location& first = it->second;
        Fail(e.key_where, k,
             first.line > 0 ? fmt::format("given twice (first at line {})", first.line) : std::string("given twice"));
      }
    }
    if (e.fixed) {
      spec.fixed.push_back({e.keys[0], e.values[0][0], e.key_where, e.where});
    } else {
      spec.axes.push_back({e.keys, e.values, e.expression, e.key_where, e.where});
    }
  }
}

// Applies command-line expressions: each replaces the entries of the same keys.
void ApplyArgs(SweepSpec& spec, const std::vector<std::string>& args) {
  std::vector<Entry> entries;
  for (const auto& arg : args) {
    const Location where{"command line: " + arg, 0, 0};
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError(where.Prefix() + "expected key=expression");
    entries.push_back(MakeEntry(arg.substr(0, eq), arg.substr(eq + 1), where, where));
  }
  SweepSpec cli;
  AddEntries(cli, entries);  // a key twice on the command line
  for (const auto& e : entries) {
    const std::set<std::string> keys(e.keys.begin(), e.keys.end());
    std::size_t insert_at = spec.axes.size();
    for (std::size_t i = spec.axes.size(); i-- > 0;) {
      const auto& axis = spec.axes[i];
      const auto inside =
          std::count_if(axis.keys.begin(), axis.keys.end(), [&](const auto& k) { return keys.count(k); });
      if (inside == 0) continue;
      if (inside != static_cast<long>(axis.keys.size())) {
        Fail(e.where, KeyText(e.keys),
             fmt::format("the sweep file zips it as {} ({}): override the whole zip", KeyText(axis.keys),
                         axis.where.Prefix().substr(0, axis.where.Prefix().size() - 2)));
      }
      spec.axes.erase(spec.axes.begin() + static_cast<long>(i));
      insert_at = i;
    }
    std::erase_if(spec.fixed, [&](const SweepFixed& f) { return keys.count(f.key) > 0; });
    if (e.fixed) {
      spec.fixed.push_back({e.keys[0], e.values[0][0], e.key_where, e.where});
    } else {  // in the place of the first entry it replaces, else last
      spec.axes.insert(spec.axes.begin() + static_cast<long>(insert_at),
                       SweepAxis{e.keys, e.values, e.expression, e.key_where, e.where});
    }
  }
}

void CheckSpec(const SweepSpec& spec, const std::string& file) {
  for (const auto& axis : spec.axes) CheckDistinctValues(axis);
  if (spec.Size() > kMaxSweepPoints) {
    throw ConfigError(fmt::format("{}: the sweep has more than {} points", file, kMaxSweepPoints));
  }
}

}  // namespace

std::size_t SweepSpec::Size() const {
  std::size_t n = 1;
  for (const auto& axis : axes) {
    if (axis.values.empty()) return 0;
    if (n > (kMaxSweepPoints + 1) / axis.values.size() + 1) return kMaxSweepPoints + 1;  // saturate
    n = std::min(n * axis.values.size(), kMaxSweepPoints + 1);
  }
  return n;
}

std::uint64_t SampleDraw(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t x = seed + k * 0x9E3779B97F4A7C15ULL;  // core::SplitMix64, copied: bench/config includes common only
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

void CheckDistinctValues(const SweepAxis& axis) {
  std::set<std::vector<std::string>> seen;
  for (const auto& v : axis.values) {
    if (!seen.insert(v).second) {
      std::string text = v.size() == 1 ? v[0] : "(";
      for (std::size_t i = 0; v.size() > 1 && i < v.size(); ++i) text += (i ? "," : "") + v[i];
      if (v.size() > 1) text += ")";
      Fail(axis.where, KeyText(axis.keys),
           fmt::format("value '{}' appears twice (two points would be the same)", text));
    }
  }
}

SweepSpec ParseSweep(const std::string& yaml_text, const std::string& file, const std::vector<std::string>& cli_exprs) {
  const YAML::Node root = LoadYaml(yaml_text, file);
  const FileReader r(yaml_text, file);
  if (root.IsNull()) throw ConfigError(file + ": empty sweep file: expected base:, sweep: and optionally fixed:");
  if (!root.IsMap()) Fail(r.At(root), "sweep file", "expected a map with base:, sweep: and optionally fixed:");
  SweepSpec spec;
  std::map<std::string, YAML::Node> sections;
  std::map<std::string, Location> section_where;  // of the section's key (a Null value has no place of its own)
  for (const auto& kv : root) {
    const std::string name = r.Scalar(kv.first, kv.first.Scalar());
    if (name != "base" && name != "sweep" && name != "fixed") {
      Fail(r.At(kv.first), name, "unknown key (a sweep file has base, sweep and fixed)");
    }
    if (sections.count(name)) Fail(r.At(kv.first), name, "given twice");
    sections[name] = kv.second;
    section_where[name] = r.At(kv.first);
  }
  if (!sections.count("base"))
    throw ConfigError(file + ": base: missing: name the base config (relative to this file)");
  const YAML::Node base = sections["base"];
  if (!base.IsScalar() || base.Scalar().empty()) {
    Fail(base.IsNull() ? section_where["base"] : r.At(base), "base", "expected the path of a config file");
  }
  namespace fs = std::filesystem;
  const fs::path base_path(r.Scalar(base, "base"));
  spec.base_path = base_path.is_absolute() ? base_path.string() : (fs::path(file).parent_path() / base_path).string();
  spec.base_where = r.At(base);
  if (!sections.count("sweep")) throw ConfigError(file + ": sweep: missing: the axes to vary (sweep: {} for none)");
  std::vector<Entry> entries;
  for (const char* name : {"sweep", "fixed"}) {
    if (!sections.count(name)) continue;
    const YAML::Node section = sections[name];
    if (!section.IsMap()) {
      Fail(section.IsNull() ? section_where[name] : r.At(section), name,
           fmt::format("expected a map of key: {} ({{}} for none)",
                       name == std::string("sweep") ? "expression" : "value"));
    }
    for (const auto& kv : section) {
      entries.push_back(name == std::string("sweep") ? FileSweepEntry(r, kv.first, kv.second)
                                                     : FileFixedEntry(r, kv.first, kv.second));
    }
  }
  AddEntries(spec, entries);
  ApplyArgs(spec, cli_exprs);
  CheckSpec(spec, file);
  return spec;
}

SweepSpec ReadSweepFile(const std::string& path, const std::vector<std::string>& cli_exprs) {
  return ParseSweep(ReadConfigFile(path), path, cli_exprs);
}

bool IsSweepFile(const std::string& path) {
  try {
    const YAML::Node root = LoadYaml(ReadConfigFile(path), path);
    return root.IsMap() && root["base"].IsDefined();
  } catch (const ConfigError&) {
    return false;  // not YAML at all, or refused: the config loader will say why
  }
}

SweepSpec ParseSweepArgs(const std::string& base_path, const std::vector<std::string>& cli_exprs) {
  SweepSpec spec;
  spec.base_path = base_path;
  ApplyArgs(spec, cli_exprs);
  CheckSpec(spec, "command line");
  return spec;
}

std::string PointId(const SweepSpec& spec, const std::vector<std::size_t>& value_index) {
  if (spec.axes.empty()) return "base";
  std::string id;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const auto& axis = spec.axes[a];
    for (std::size_t k = 0; k < axis.keys.size(); ++k) {
      id += (id.empty() ? "" : ",") + axis.keys[k] + "=" + axis.values.at(value_index.at(a))[k];
    }
  }
  return id;
}

std::vector<SweepPoint> Expand(const SweepSpec& spec) {
  const std::size_t n = spec.Size();
  if (n > kMaxSweepPoints) throw ConfigError(fmt::format("the sweep has more than {} points", kMaxSweepPoints));
  std::vector<SweepPoint> points;
  points.reserve(n);
  std::vector<std::size_t> digit(spec.axes.size(), 0);  // mixed radix, the last axis fastest
  for (std::size_t i = 0; i < n; ++i) {
    SweepPoint p;
    p.index = static_cast<int>(i);
    p.id = PointId(spec, digit);
    for (const auto& f : spec.fixed) p.overrides.push_back(f.key + "=" + f.value);
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const auto& axis = spec.axes[a];
      for (std::size_t k = 0; k < axis.keys.size(); ++k)
        p.overrides.push_back(axis.keys[k] + "=" + axis.values[digit[a]][k]);
    }
    points.push_back(std::move(p));
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      if (++digit[a] < spec.axes[a].values.size()) break;
      digit[a] = 0;
    }
  }
  return points;
}

}  // namespace mmrl::bench
