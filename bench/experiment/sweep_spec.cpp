#include "bench/experiment/sweep_spec.h"

#include <map>

#include <fmt/format.h>

#include "bench/config/config_loader.h"
#include "bench/experiment/experiment_config.h"

namespace mmrl::bench {
namespace {

// The base config read once; points copy it and apply their overrides on top.
class BaseConfig {
 public:
  BaseConfig(const std::string& text, const std::string& file) : schema_(BuildSchema(config_)) {
    ApplyConfigText(schema_, text, file, {});
  }
  BaseConfig(const BaseConfig&) = delete;
  BaseConfig& operator=(const BaseConfig&) = delete;

  const ExperimentConfig& Config() const { return config_; }
  const ConfigSchema& Schema() const { return schema_; }

 private:
  ExperimentConfig config_;
  ConfigSchema schema_;  // bound to config_'s members
};

[[noreturn]] void Fail(const Location& where, const std::string& key, const std::string& what) {
  throw ConfigError(fmt::format("{}{}: {}", where.Prefix(), key, what));
}

void CheckKey(const BaseConfig& base, const std::string& key, const Location& where) {
  if (base.Schema().Has(key)) return;
  const std::string retired = base.Schema().RetiredHint(key);
  Fail(where, key, retired.empty() ? "unknown key (`mmrl keys` lists every key)" : retired);
}

// `value` of `key` in the key's canonical text ("5.0" -> "5", "[a,b]" -> "[a, b]"), kept as
// written when the canonical text would not read back the same.
std::string Canonical(const BaseConfig& base, const std::string& key, const std::string& value, const Location& where) {
  ExperimentConfig config = base.Config();
  ConfigSchema schema = BuildSchema(config);
  schema.SetText(key, value, where);  // a value of the wrong type: ConfigError at `where`
  const std::string canonical = schema.Value(key);
  ExperimentConfig again_config = base.Config();
  ConfigSchema again = BuildSchema(again_config);
  try {
    again.SetText(key, canonical, where);
    if (again.Value(key) == canonical) return canonical;
  } catch (const ConfigError&) {
  }
  return value;
}

void Validate(const SweepSpec& spec, const BaseConfig& base) {
  std::map<std::string, Location> set_by;  // where each overridden key's value was written
  for (const auto& f : spec.fixed) set_by[f.key] = f.where;
  for (const auto& axis : spec.axes) {
    for (const auto& k : axis.keys) set_by[k] = axis.where;
  }
  for (const SweepPoint& p : Expand(spec)) {
    const std::string context = fmt::format(" (sweep point {}: {})", p.index, p.id);
    ExperimentConfig config = base.Config();
    ConfigSchema schema = BuildSchema(config);
    try {
      for (const auto& o : p.overrides) {
        const std::string key = o.substr(0, o.find('='));
        schema.SetText(key, o.substr(key.size() + 1), set_by.at(key));
      }
      config.Validate();
    } catch (const ConfigError& e) {
      throw ConfigError(e.what() + context);
    } catch (const ParameterError& e) {
      for (const auto& key : e.Parameters()) {
        if (const auto it = set_by.find(key); it != set_by.end())
          throw ConfigError(it->second.Prefix() + e.what() + context);
        const Location in_base = base.Schema().Where(key);
        if (!in_base.file.empty()) throw ConfigError(in_base.Prefix() + e.what() + context);
      }
      throw ConfigError(fmt::format("{} (default value): {}{}", spec.base_path, e.what(), context));
    }
  }
}

std::string ReadBase(const SweepSpec& spec) {
  try {
    return ReadConfigFile(spec.base_path);
  } catch (const ConfigError& e) {
    if (spec.base_where.file.empty()) throw;
    Fail(spec.base_where, "base", e.what());
  }
}

}  // namespace

SweepSpec CheckSweep(const SweepSpec& spec, const std::string& base_text) {
  const BaseConfig base(base_text, spec.base_path);
  SweepSpec out = spec;
  for (auto& f : out.fixed) {
    CheckKey(base, f.key, f.key_where);
    f.value = Canonical(base, f.key, f.value, f.where);
  }
  for (auto& axis : out.axes) {
    for (std::size_t k = 0; k < axis.keys.size(); ++k) {
      CheckKey(base, axis.keys[k], axis.key_where);
      if (axis.keys[k] == "learn.seeds") {
        Fail(axis.where, "learn.seeds", "the learning seeds are a setting of every point, not an axis: give one value");
      }
      for (auto& v : axis.values) v[k] = Canonical(base, axis.keys[k], v[k], axis.where);
    }
    CheckDistinctValues(axis);
  }
  Validate(out, base);
  return out;
}

void ValidatePoints(const SweepSpec& spec, const std::string& base_text) {
  const BaseConfig base(base_text, spec.base_path);
  for (const auto& f : spec.fixed) CheckKey(base, f.key, f.key_where);
  for (const auto& axis : spec.axes) {
    for (const auto& k : axis.keys) CheckKey(base, k, axis.key_where);
  }
  Validate(spec, base);
}

SweepSpec LoadSweep(const std::string& path, const std::vector<std::string>& cli_exprs) {
  const SweepSpec spec = ReadSweepFile(path, cli_exprs);
  return CheckSweep(spec, ReadBase(spec));
}

SweepSpec LoadSweepArgs(const std::string& base_path, const std::vector<std::string>& cli_exprs) {
  const SweepSpec spec = ParseSweepArgs(base_path, cli_exprs);
  return CheckSweep(spec, ReadBase(spec));
}

}  // namespace mmrl::bench
