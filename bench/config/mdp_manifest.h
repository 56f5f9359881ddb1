// meta.json of a benchmark MDP folder (gen_mdp.py, mmrl export-mdp): the files of one model and
// their sizes, so a reader can tell a folder whose files belong together from a mixture.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mmrl::bench {

struct MdpManifest {
  std::string generator;                                      ///< "gen_mdp.py", "mmrl export-mdp" (or "")
  bool lists_files = false;                                   ///< false for a meta.json without "files"
  std::vector<std::string> pb, po, joint;                     ///< "files": {"Pb": [...], "Po": [...], "P": [...]}
  std::vector<std::pair<std::string, std::uintmax_t>> bytes;  ///< "mtx_bytes": file -> size
};

/// Reads `path` (JSON); nullopt when it does not exist. Throws ConfigError naming file and line
/// when it is not valid JSON or a listed entry has the wrong type.
std::optional<MdpManifest> ReadMdpManifest(const std::string& path);

}  // namespace mmrl::bench
