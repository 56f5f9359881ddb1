// Files replaced whole or not at all: the text goes to a uniquely named temporary file in the same
// folder, is flushed to disk (fsync), and is renamed over the target, then the folder is synced.
// A crash leaves either the old file or the new one, never half of either, and two writers never
// share a temporary name.
#pragma once

#include <string>

namespace mmrl::reports {

/// Writes `text` to `path` atomically; std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace mmrl::reports
