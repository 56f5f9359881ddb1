// Ranks prove to rank 0 that they run its job before any unit (app/cluster.h).
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/cluster.h"
#include "bench/store/result_store.h"

namespace mmrl::app {

namespace {

constexpr int kMaxNamedKeys = 6;

// One rank's message: "E<error>" when reading its job failed, else "I<threads>\n<identity>".
std::string Message(const std::string& error, const std::string& identity, int threads) {
  return error.empty() ? fmt::format("I{}\n{}", threads, identity) : "E" + error;
}

// What differs between rank 0's identity and another's, key by key: "key: a -> b; ...".
std::string Differences(const std::string& ours, const std::string& theirs) {
  std::istringstream lines(bench::DiffConfigDumps(ours, theirs));
  std::string out;
  int named = 0, more = 0;
  for (std::string line; std::getline(lines, line);) {
    if (named < kMaxNamedKeys) {
      out += (out.empty() ? "" : "; ") + line;
      ++named;
    } else {
      ++more;
    }
  }
  if (more > 0) out += fmt::format("; and {} more", more);
  return out;
}

}  // namespace

std::string RankIdentity(const bench::RunIdentity& id, const std::string& db) {
  std::string sweep = id.sweep_text;
  for (char& c : sweep) c = c == '\n' ? ' ' : c;  // one line: the diff compares lines
  return fmt::format("(run): {}\n(store): {}\n(revision): {}\n(sweep): {}\n{}", id.name, db, id.revision, sweep,
                     id.config_dump);
}

RankAgreement CompareRanks(Cluster& cluster, const std::string& error, const std::string& identity, int threads) {
  const std::vector<std::string> all = cluster.Gather(Message(error, identity, threads));
  RankAgreement agreement;
  if (cluster.Rank() != 0) return agreement;
  agreement.verdict = error;  // rank 0's own error comes first: every rank likely met it
  for (std::size_t r = 0; r < all.size(); ++r) {
    const std::string& m = all[r];
    if (m.empty() || m[0] == 'E') {
      agreement.threads.push_back(0);
      if (agreement.verdict.empty())
        agreement.verdict = fmt::format("rank {}: {}", r, m.empty() ? "no answer" : m.substr(1));
      continue;
    }
    const std::size_t eol = m.find('\n');
    agreement.threads.push_back(std::stoi(m.substr(1, eol - 1)));
    if (!agreement.verdict.empty() || r == 0) continue;
    const std::string theirs = m.substr(eol + 1);
    if (theirs != identity) {
      agreement.verdict = fmt::format(
          "rank {} was given another job than rank 0 (every rank must run the same sweep, config files, revision "
          "and store; nothing was run): {}",
          r, Differences(identity, theirs));
    }
  }
  return agreement;
}

}  // namespace mmrl::app
