// Binds dotted keys ("opponent.speed") to fields of plain config structs and fills them from a
// YAML document, strictly: unknown keys, wrong types and malformed scalars are ConfigErrors
// naming file, line (1-based), column and key. Scalars are parsed by us, not by yaml-cpp, so
// "010" is not octal, "yes" is not a bool and "3.5" is not an int. The keys come from the
// settings structs' own field lists (common/params.h), through BuildSchema().
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "common/params.h"

namespace YAML {
class Node;
}

namespace mmrl::bench {

/// Where a key was written: file, 1-based line and column (line 0 = not in the file).
struct Location {
  std::string file;
  int line = 0;
  int column = 0;
  /// "file:line:col: " or "file: " when unknown.
  std::string Prefix() const;
};

/// One documented key: what `mmrl keys` prints.
struct KeyDoc {
  std::string key, type, unit, range, doc, default_value;
};

/// A table of settable keys.
class ConfigSchema {
 public:
  void Add(const std::string& key, double* target, const Spec& spec);
  void Add(const std::string& key, int* target, const Spec& spec);
  void Add(const std::string& key, std::uint64_t* target, const Spec& spec);
  void Add(const std::string& key, bool* target, const Spec& spec);
  void Add(const std::string& key, std::string* target, const Spec& spec);
  void Add(const std::string& key, std::vector<double>* target, const Spec& spec);
  void Add(const std::string& key, std::vector<std::string>* target, const Spec& spec);

  /// Applies every key of `root` (a map of maps); `file` names the source in errors.
  void Apply(const YAML::Node& root, const std::string& file);
  /// Applies one "dotted.key=value" override (value in YAML syntax, e.g. "[1, 2]").
  void ApplyOverride(const std::string& assignment);
  /// Sets `key` from `value` (YAML syntax), recording `where` as its source (a sweep file's
  /// expression, a command-line argument): ConfigError "<where>key: expected ..." otherwise.
  void SetText(const std::string& key, const std::string& value, const Location& where);
  /// True when `key` is a settable key.
  bool Has(const std::string& key) const { return entries_.count(key) > 0; }
  /// Where `key` was last set (empty file when never set).
  Location Where(const std::string& key) const;
  /// Where `key` got its value, for people: "configs/x.yaml:12:5", "command line" or "default".
  std::string Source(const std::string& key) const;
  /// Every key with its type, unit, range, meaning and default (the value when the schema was built).
  std::vector<KeyDoc> Docs() const;
  /// Every setting as "key: value" lines, sorted by key (the canonical form the config hash covers).
  std::string Dump() const;
  /// The current value of `key` in canonical text (std::out_of_range for unknown keys).
  std::string Value(const std::string& key) const { return entries_.at(key).show(); }
  /// Every known key, sorted.
  std::vector<std::string> Keys() const;
  /// Refuses the keys of `retired`, settings mmrl no longer has, naming what replaced them.
  void Retire(std::span<const RetiredSetting> retired) { retired_ = retired; }
  /// For a retired `key`: "a setting mmrl no longer has: `k: v` is now `k2: v2`, ... (CHANGELOG.md)";
  /// "" for any other key.
  std::string RetiredHint(const std::string& key) const;

 private:
  struct Entry {
    std::string type;  // "a number", "a list of names", ...
    Spec spec;
    std::function<void(const YAML::Node&)> set;  // throws std::invalid_argument on bad scalars
    std::function<std::string()> show;           // the current value, canonical text
    std::string default_value;                   // show() when the entry was added
  };
  void AddEntry(const std::string& key, std::string type, const Spec& spec, std::function<void(const YAML::Node&)> set,
                std::function<std::string()> show);
  void Walk(const YAML::Node& node, const std::string& prefix, const std::string& file);
  bool IsSection(const std::string& key) const;
  void SetOne(const std::string& key, const YAML::Node& value, const Location& where);

  std::map<std::string, Entry> entries_;
  std::map<std::string, Location> where_;
  std::map<std::string, Location> in_file_;  ///< keys the file being applied set, and where (duplicates are refused)
  std::span<const RetiredSetting> retired_;  ///< settings mmrl once had, and what replaced them
};

/// The visitor of BuildSchema: one schema entry per field.
class SchemaBuilder : public FieldVisitor<SchemaBuilder> {
 public:
  explicit SchemaBuilder(ConfigSchema& schema) : schema_(schema) {}
  template <class T>
  void operator()(const std::string& name, T& member, const Spec& spec) {
    schema_.Add(Key(name), &member, spec);
  }

 private:
  ConfigSchema& schema_;
};

/// The schema of a settings struct with a static Fields() list, bound to `config`'s members.
template <class C>
ConfigSchema BuildSchema(C& config) {
  ConfigSchema schema;
  SchemaBuilder builder(schema);
  C::Fields(config, builder);
  if constexpr (requires { C::Retired(); }) schema.Retire(C::Retired());
  return schema;
}

}  // namespace mmrl::bench
