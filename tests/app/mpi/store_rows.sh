#!/usr/bin/env bash
# Prints every stored row of a results store in a canonical order, leaving out what may differ
# between two runs of the same sweep: timings, thread and rank counts, start/end times, the config's path,
# run ids, and the provenance tables (run_info, units) with the row checksums over them (row_sums). Two stores of the same sweep (one process,
# any number of MPI ranks, merged shards) print the same text.
set -euo pipefail
db=$1
skip_columns=" run id started ended config_path threads ranks threads_per_rank seconds explore_seconds plan_seconds eval_seconds total_seconds "
tables=$(sqlite3 "$db" "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT IN ('meta', 'run_info', 'units', 'row_sums') ORDER BY name")
for t in $tables; do
  cols=""
  for c in $(sqlite3 "$db" "SELECT name FROM pragma_table_info('$t')"); do
    case "$skip_columns" in *" $c "*) continue ;; esac
    if [ "$t" = models ] && [ "$c" = blob ]; then c="hex(blob)"; fi
    cols="${cols:+$cols, }$c"
  done
  echo "== $t"
  sqlite3 "$db" "SELECT $cols FROM $t ORDER BY $cols"
done
