// The checksums of every table of a run other than trials (those have trial_sums): table
// row_sums (schema version 6) holds, per (run, table, point, learning seed) scope, the rows'
// count and the sum mod 2^64 of a hash of each row's every column (by name, all but the run's id,
// which a merge renumbers). Each write recomputes the sums of the scopes it touched, in its own
// transaction; a read verifies them, so a row edited, added, deleted or swapped from another
// learning seed behind the store's back is refused naming the table and the scope. Internal to
// bench/store.
#pragma once

#include <cstdint>
#include <string>

#include "bench/store/sqlite_db.h"

namespace mmrl::bench::sums {

/// CREATE TABLE IF NOT EXISTS row_sums.
extern const char* const kCreateSql;

/// Recomputes the sums of `table`'s rows of run `run` in one scope: (point, learn_seed) for a
/// table keyed by both, point alone (learn_seed -1) for one keyed by point, the whole run
/// (-1, -1) otherwise. A table this store lacks is skipped.
void Resum(sql::Database& db, std::int64_t run, const std::string& table, int point = -1, int learn_seed = -1);

/// Adds to its scope's sums the rows of `table` that `agent` has in (point, learn_seed), rows
/// just inserted where the agent had none (its latencies): the same sums Resum would compute, in
/// time proportional to the agent's rows rather than the scope's.
void AddAgentRows(sql::Database& db, std::int64_t run, const std::string& table, int point, int learn_seed,
                  const std::string& agent);

/// Recomputes every scope of every summed table of run `run` (every run when -1): the upgrade to
/// version 6 and a merge, inside the caller's transaction.
void ResumAll(sql::Database& db, std::int64_t run);

/// Checks every summed table of run `run` against row_sums (blobs too when `blobs`); StoreError
/// naming the store, the table and the scope at fault. A no-op on a store without row_sums.
void Verify(sql::Database& db, std::int64_t run, bool blobs);

/// Checks one scope of one table (a model read back before it is used).
void VerifyScope(sql::Database& db, std::int64_t run, const std::string& table, int point, int learn_seed);

}  // namespace mmrl::bench::sums
