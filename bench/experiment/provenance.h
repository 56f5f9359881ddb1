// What identifies a run: the revision the binary was built from, the canonical settings and their
// hash, the base seed and the thread count actually used.
#pragma once

#include <cstdint>
#include <string>

namespace mmrl::bench {

/// `git describe --always --dirty` of the source tree when this binary was built, or "unknown".
const char* BuildRevision();
/// The release version of mmrl (CMakeLists.txt `project(VERSION)`), "0.1.0".
const char* Version();

/// FNV-1a of a text (the config hash).
std::uint64_t HashText(const std::string& text);

}  // namespace mmrl::bench
