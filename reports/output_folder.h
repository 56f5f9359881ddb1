// One rule for every folder mmrl writes into (run and sweep reports, export CSV, scaling figures):
// a folder is written only when it is new, empty, or recognisably an mmrl output folder (it holds
// the marker file .mmrl-output), never an arbitrary existing folder unless the user forces it, and
// this is checked before any work starts. While its files are written the folder holds
// INCOMPLETE.txt, removed after the last one: a command killed midway leaves the mark, so a folder
// mixing an older report's files with a newer one's says so.
#pragma once

#include <stdexcept>
#include <string>

namespace mmrl::reports {

/// An output location that must not be written; the message names the option and the path.
class OutputFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kOutputMarker = ".mmrl-output";
inline constexpr const char* kIncompleteMark = "INCOMPLETE.txt";

/// Throws OutputFolderError (naming `option`, e.g. "--out") unless `dir` may be written: absent
/// (and its nearest existing parent a writable folder), an empty folder, or a folder with the
/// marker; with `force`, any writable folder. Creates nothing.
void CheckOutputFolder(const std::string& option, const std::string& dir, bool force = false);

/// Creates `dir` (when absent) with the marker: for a command that puts its store there first.
void MarkOutputFolder(const std::string& dir);

/// The folder being written: created with its marker and INCOMPLETE.txt (naming `what` is being
/// written) on construction; Done() removes INCOMPLETE.txt. Destroyed without Done() (an exception
/// on the way), the mark stays.
class OutputFolder {
 public:
  OutputFolder(const std::string& dir, const std::string& what);
  void Done();

 private:
  std::string dir_;
};

}  // namespace mmrl::reports
