#include "bench/config/mdp_manifest.h"

#include <filesystem>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "bench/config/config_error.h"
#include "bench/config/config_loader.h"
#include "bench/config/yaml_input.h"

namespace mmrl::bench {

std::optional<MdpManifest> ReadMdpManifest(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  auto fail = [&](const YAML::Mark& mark, const std::string& what) {
    return ConfigError(fmt::format("{}:{}: {}", path, mark.line + 1, what));
  };
  const YAML::Node meta = LoadYaml(ReadConfigFile(path), path);  // JSON is YAML
  MdpManifest m;
  if (!meta.IsMap()) throw fail(meta.Mark(), "expected a JSON object");
  if (meta["generator"] && meta["generator"].IsScalar()) m.generator = meta["generator"].Scalar();
  const YAML::Node files = meta["files"], bytes = meta["mtx_bytes"];
  if (!files) return m;
  if (!files.IsMap()) throw fail(files.Mark(), "files: expected an object of file lists");
  m.lists_files = true;
  try {
    for (auto [kind, out] : {std::pair{"Pb", &m.pb}, std::pair{"Po", &m.po}, std::pair{"P", &m.joint}}) {
      const YAML::Node list = files[kind];
      if (!list) continue;
      if (!list.IsSequence()) throw fail(list.Mark(), fmt::format("files.{}: expected a list of file names", kind));
      for (const auto& f : list) out->push_back(f.as<std::string>());
    }
    if (bytes) {
      if (!bytes.IsMap()) throw fail(bytes.Mark(), "mtx_bytes: expected an object of file sizes");
      for (const auto& kv : bytes) m.bytes.emplace_back(kv.first.as<std::string>(), kv.second.as<std::uintmax_t>());
    }
  } catch (const YAML::Exception& e) {
    throw fail(e.mark, "expected file names and whole byte counts: " + e.msg);
  }
  return m;
}

}  // namespace mmrl::bench
