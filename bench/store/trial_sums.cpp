#include "bench/store/trial_sums.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

namespace mmrl::bench {

std::uint64_t TrialRowHash(int index, const records::TrialRecord& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  auto mix_int = [&mix](std::int64_t v) { mix(&v, sizeof v); };
  auto mix_real = [&mix](double v) {
    if (std::isnan(v)) v = std::numeric_limits<double>::quiet_NaN();
    mix(&v, sizeof v);
  };
  mix_int(index);
  mix_int(static_cast<std::int64_t>(r.seed));
  mix(r.outcome.data(), r.outcome.size() + 1);
  mix_int(r.success);
  mix_int(r.steps);
  mix_int(r.collided);
  mix_real(r.final_ball_distance);
  mix_real(r.final_opponent_distance);
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

std::string SumHex(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::uint64_t ParseHex(const std::string& text, const std::string& what) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 16);
  if (text.empty() || text.size() > 16 || ec != std::errc() || end != text.data() + text.size()) {
    throw StoreError(what + ": '" + text.substr(0, 40) +
                     "' is not 16 hex digits (the store was changed behind mmrl's back)");
  }
  return v;
}

namespace {

void WriteSums(sql::Database& db, std::int64_t only_run) {
  using Key = std::tuple<std::int64_t, std::int64_t, std::int64_t, std::string>;
  std::map<Key, std::pair<std::int64_t, std::uint64_t>> sums;
  auto s = db.Prepare(
      std::string("SELECT run, point, learn_seed, agent, trial_index, seed, outcome, success, steps, collided, "
                  "final_ball_distance, final_opponent_distance FROM trials") +
      (only_run >= 0 ? " WHERE run = ?1" : ""));
  if (only_run >= 0) s.BindInt(1, only_run);
  while (s.Step()) {
    const records::TrialRecord r{static_cast<std::uint64_t>(s.IntAt(5)),
                                 s.TextAt(6),
                                 s.IntAt(7) != 0,
                                 static_cast<int>(s.IntAt(8)),
                                 s.IntAt(9) != 0,
                                 s.RealAt(10),
                                 s.RealAt(11)};
    auto& [rows, sum] = sums[{s.IntAt(0), s.IntAt(1), s.IntAt(2), s.TextAt(3)}];
    ++rows;
    sum += TrialRowHash(static_cast<int>(s.IntAt(4)), r);
  }
  // OR IGNORE: a unit that has a sum keeps it (only rows without one are vouched for here).
  auto put = db.Prepare(
      "INSERT OR IGNORE INTO trial_sums (run, point, learn_seed, agent, trials, checksum) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  for (const auto& [key, value] : sums) {
    put.BindInt(1, std::get<0>(key))
        .BindInt(2, std::get<1>(key))
        .BindInt(3, std::get<2>(key))
        .BindText(4, std::get<3>(key));
    put.BindInt(5, value.first).BindText(6, SumHex(value.second)).Run();
  }
}

}  // namespace

void WriteAllTrialSums(sql::Database& db) { WriteSums(db, -1); }

void WriteMissingTrialSums(sql::Database& db, std::int64_t run) { WriteSums(db, run); }

}  // namespace mmrl::bench
