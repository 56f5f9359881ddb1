#include "bench/store/trial_sums.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>
#include <type_traits>

#include "bench/store/store_tables.h"

namespace mmrl::bench {

std::uint64_t TrialRowHash(int index, const records::TrialRecord& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  auto mix_int = [&mix](std::int64_t v) { mix(&v, sizeof v); };
  mix_int(index);
  records::ForEachField<records::TrialRecord>([&](const char*, auto member, const records::Col&) {
    using T = std::remove_cvref_t<decltype(r.*member)>;
    if constexpr (std::is_floating_point_v<T>) {
      double v = r.*member;
      if (std::isnan(v)) v = std::numeric_limits<double>::quiet_NaN();
      mix(&v, sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      mix((r.*member).data(), (r.*member).size() + 1);
    } else {
      static_assert(std::is_integral_v<T>, "a trial field the checksum does not know");
      mix_int(static_cast<std::int64_t>(r.*member));
    }
  });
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
  const auto& trials = tables::Trials();
  auto s = db.Prepare("SELECT run, point, learn_seed, agent, trial_index, " + trials.SelectList(db) + " FROM trials" +
                      (only_run >= 0 ? " WHERE run = ?1" : ""));
  if (only_run >= 0) s.BindInt(1, only_run);
  while (s.Step()) {
    records::TrialRecord r;
    trials.Read(s, 5, r);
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
