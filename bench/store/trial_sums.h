// The checksum of a unit's trial rows (table trial_sums, schema version 4): a row count and the
// sum, mod 2^64, of a hash of each row's every field. Order-free, so blocks of trials add to it
// in the transactions that write them; any row edited, added or deleted behind the store's back
// changes it. Internal to bench/store.
#pragma once

#include <cstdint>
#include <string>

#include "bench/store/sqlite_db.h"
#include "common/records.h"

namespace mmrl::bench {

/// One row's hash: FNV-1a over its index and its declared fields in order (whole numbers as
/// 64-bit integers, text with its terminating zero, doubles by their bits, every NaN as one),
/// finalised with SplitMix64's mixer. A field added to TrialRecord enters the hash: the upgrade
/// that adds its column must then recompute the sums of the rows already stored.
std::uint64_t TrialRowHash(int index, const records::TrialRecord& r);
/// 16 hex digits.
std::string SumHex(std::uint64_t v);
/// The value of 16 hex digits; StoreError naming `what` for any other text (an edited store).
std::uint64_t ParseHex(const std::string& text, const std::string& what);
/// Computes and writes the sums of every unit of every run from the rows stored (the upgrade to
/// version 4, inside the caller's transaction).
void WriteAllTrialSums(sql::Database& db);
/// The same for the units of run `run` that have no sum yet (rows merged from a store written
/// before version 4).
void WriteMissingTrialSums(sql::Database& db, std::int64_t run);

}  // namespace mmrl::bench
