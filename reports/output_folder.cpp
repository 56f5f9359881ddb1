#include "reports/output_folder.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "reports/atomic_file.h"

namespace mmrl::reports {

namespace fs = std::filesystem;

namespace {

// A folder an older mmrl wrote before the marker existed: its files say so.
bool WrittenByOlderMmrl(const fs::path& p) {
  auto has = [&](const char* a, const char* b) { return fs::exists(p / a) && fs::exists(p / b); };
  if (has("report.md", "summary.json") || has("sweep.md", "sweep.json") || has("trials.csv", "stops.csv") ||
      has("scaling.md", "scaling.csv")) {
    return true;
  }
  // A sweep killed before its first report: its store (or a shard's), an SQLite file.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(p, ec)) {
    const std::string name = e.path().filename().string();
    if (name != "results.db" &&
        !(name.rfind("shard-", 0) == 0 && name.size() > 3 && name.substr(name.size() - 3) == ".db"))
      continue;
    std::ifstream in(e.path(), std::ios::binary);
    char header[16] = {};
    if (in.read(header, sizeof header) && std::string(header, 16) == std::string("SQLite format 3\0", 16)) return true;
  }
  return false;
}

}  // namespace

void CheckOutputFolder(const std::string& option, const std::string& dir, bool force) {
  if (dir.empty()) throw OutputFolderError(option + ": expected a folder, got an empty path");
  std::error_code ec;
  const fs::path p = fs::absolute(dir, ec).lexically_normal();
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw OutputFolderError(fmt::format("{} {}: exists and is not a folder", option, dir));
    if (access(p.c_str(), W_OK | X_OK) != 0)
      throw OutputFolderError(fmt::format("{} {}: a folder this user cannot write", option, dir));
    if (force || fs::exists(p / kOutputMarker) || fs::is_empty(p, ec) || WrittenByOlderMmrl(p)) return;
    throw OutputFolderError(
        fmt::format("{} {}: an existing folder that is not an mmrl output folder (it has files and no {} marker); "
                    "refusing to write "
                    "into it: give a new folder (it is created), or add --force to write there anyway",
                    option, dir, kOutputMarker));
  }
  // Absent: it is created, so its nearest existing ancestor must be a folder this user can write.
  fs::path up = p.parent_path();
  while (!up.empty() && !fs::exists(up, ec) && up != up.parent_path()) up = up.parent_path();
  if (!fs::is_directory(up, ec))
    throw OutputFolderError(fmt::format("{} {}: {} is not a folder", option, dir, up.string()));
  if (access(up.c_str(), W_OK | X_OK) != 0) {
    throw OutputFolderError(
        fmt::format("{} {}: cannot be created ({} is not writable by this user)", option, dir, up.string()));
  }
}

void MarkOutputFolder(const std::string& dir) {
  fs::create_directories(dir);
  const fs::path marker = fs::path(dir) / kOutputMarker;
  if (!fs::exists(marker))
    WriteFileAtomically(marker.string(), "This folder was written by mmrl; mmrl may write into it again.\n");
}

OutputFolder::OutputFolder(const std::string& dir, const std::string& what) : dir_(dir) {
  MarkOutputFolder(dir);
  const fs::path d(dir);
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  WriteFileAtomically(
      (d / kIncompleteMark).string(),
      fmt::format("mmrl started writing {} here at {} (process {}) and has not finished.\n"
                  "If this file is still here, the command was interrupted: the files in this folder may "
                  "mix an older output with a newer one. Run the command again.\n",
                  what, stamp, getpid()));
}

void OutputFolder::Done() {
  std::error_code ec;
  fs::remove(fs::path(dir_) / kIncompleteMark, ec);
}

}  // namespace mmrl::reports
