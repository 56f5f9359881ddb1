#include "reports/output_folder.h"

#include <unistd.h>
#include <climits>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <system_error>

#include <fmt/format.h>

#include "reports/atomic_file.h"

namespace mmrl::reports {

namespace fs = std::filesystem;

namespace {

// The first `n` bytes of a file ("" when it cannot be read).
std::string Head(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string out(n, '\0');
  in.read(out.data(), static_cast<std::streamsize>(n));
  out.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return out;
}

bool Holds(const std::string& text, std::initializer_list<const char*> parts) {
  for (const char* p : parts) {
    if (text.find(p) == std::string::npos) return false;
  }
  return true;
}

// An mmrl results store (or a shard's): an SQLite file whose meta table names mmrl's format, in
// the file or, for a store killed before its first checkpoint, in its write-ahead log.
bool IsMmrlStore(const fs::path& p) {
  if (Head(p, 16) != std::string("SQLite format 3\0", 16)) return false;
  constexpr std::size_t kLook = 1 << 20;
  return Head(p, kLook).find("mmrl-results") != std::string::npos ||
         Head(p.string() + "-wal", kLook).find("mmrl-results") != std::string::npos;
}

// A store whose creation was cut off before its first commit: an SQLite file of one page (its
// empty schema; any table takes a page of its own) with nothing committed in its log.
bool CreationInterrupted(const fs::path& p) {
  const std::string head = Head(p, 18);
  if (head.size() < 18 || head.compare(0, 16, std::string("SQLite format 3\0", 16)) != 0) return false;
  const unsigned raw = (static_cast<unsigned char>(head[16]) << 8) | static_cast<unsigned char>(head[17]);
  const std::uintmax_t page = raw == 1 ? 65536 : raw;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(p, ec);
  if (ec || size != page) return false;
  const fs::path wal = p.string() + "-wal";
  const std::uintmax_t logged = fs::exists(wal, ec) ? fs::file_size(wal, ec) : 0;
  return logged <= 32;  // at most the log's header: no frame
}

// A folder an older mmrl wrote before the marker existed: proved by what its files hold (mmrl's
// own keys, headers and store format), never by their names alone, which a user's files can share.
bool WrittenByOlderMmrl(const fs::path& p) {
  constexpr std::size_t kLook = 1 << 16;
  if (Head(p / "report.md", kLook).rfind("# ", 0) == 0 &&
      Holds(Head(p / "summary.json", kLook), {"\"config_hash\": ", "\"revision\": ", "\"trials_per_agent\": "}))
    return true;
  if (Head(p / "sweep.md", kLook).rfind("# ", 0) == 0 &&
      Holds(Head(p / "sweep.json", kLook), {"\"base_config\": ", "\"revision\": ", "\"axes\": "}))
    return true;
  if (Head(p / "trials.csv", kLook).rfind("point,learn_seed,agent,trial,", 0) == 0 &&
      Head(p / "stops.csv", kLook).rfind("point,learn_seed,agent,", 0) == 0)
    return true;
  if (Head(p / "scaling.md", kLook).rfind("# Scaling model: run '", 0) == 0 &&
      Head(p / "scaling.csv", kLook).rfind("ranks,predicted_wall_s,", 0) == 0)
    return true;
  // A sweep killed before its first report: its store (or a shard's); or, killed while creating
  // its store, a folder holding nothing but that store's first page and its side files.
  std::error_code ec;
  bool only_stores = true, interrupted = false;
  for (const auto& e : fs::directory_iterator(p, ec)) {
    const std::string name = e.path().filename().string();
    const bool store_name = name == "results.db" ||
                            (name.rfind("shard-", 0) == 0 && name.size() > 9 && name.substr(name.size() - 3) == ".db");
    if (store_name && IsMmrlStore(e.path())) return true;
    if (store_name && CreationInterrupted(e.path())) {
      interrupted = true;
      continue;
    }
    const bool side_file =
        (name.size() > 4 && (name.substr(name.size() - 4) == "-wal" || name.substr(name.size() - 4) == "-shm")) ||
        (name.size() > 8 && name.substr(name.size() - 8) == "-journal");
    only_stores = only_stores && side_file;
  }
  return interrupted && only_stores;
}

}  // namespace

// The longest name mmrl writes inside an output folder, with a temporary file's suffix.
constexpr std::size_t kLongestOutputName = 64;

void CheckOutputFolder(const std::string& option, const std::string& dir, bool force) {
  if (dir.empty()) throw OutputFolderError(option + ": expected a folder, got an empty path");
  std::error_code ec;
  const fs::path p = fs::absolute(dir, ec).lexically_normal();
  // A name the file system cannot create is refused now, not when the results are written.
  const std::string shown = dir.size() > 80 ? dir.substr(0, 80) + "..." : dir;
  for (const auto& part : p) {
    if (part.native().size() > NAME_MAX) {
      throw OutputFolderError(fmt::format("{} {}: a name of {} bytes in the path; the file system takes at most {}",
                                          option, shown, part.native().size(), NAME_MAX));
    }
  }
  if (p.native().size() + kLongestOutputName >= PATH_MAX) {
    throw OutputFolderError(
        fmt::format("{} {}: a path of {} bytes; with the files written into it, it must stay under {}", option, shown,
                    p.native().size(), PATH_MAX - kLongestOutputName));
  }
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
