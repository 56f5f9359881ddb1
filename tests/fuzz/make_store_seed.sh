#!/usr/bin/env bash
# The store reader's seed: a small valid store, written by the tool itself (a binary file is not
# committed). Usage: make_store_seed.sh MMRL SOURCE_DIR OUT_FOLDER
set -euo pipefail
mmrl=$1 src=$2 out=$3
rm -rf "$out" "$out.run" && mkdir -p "$out"
"$mmrl" run "$src/configs/smoke.yaml" learn.seeds=1 explore.episodes=100 eval.trials=3 \
  "eval.agents=[multi-module,one-module]" --db "$out/seed.db" -o "$out.run" >/dev/null 2>&1
sqlite3 "$out/seed.db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
rm -f "$out/seed.db-wal" "$out/seed.db-shm"
