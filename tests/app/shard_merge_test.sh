#!/usr/bin/env bash
# Job arrays without MPI: `mmrl sweep --shard i/N` runs a share of the units into its own store
# and `mmrl merge` joins them into the rows (and the report) of the unsharded sweep. Merge refuses
# missing, repeated, foreign and unfinished shards, naming them, and leaves its inputs untouched;
# merging again changes nothing. `mmrl scaling` reads the sweep's recorded unit costs. Usage: shard_merge_test.sh MMRL SOURCE_DIR WORK_DIR
set -euo pipefail
mmrl=$1 src=$2 work=$3
rows="$src/tests/app/mpi/store_rows.sh"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
axes=("$src/configs/smoke.yaml" gate.lambda=5,40 model.prior=0.5,2 learn.seeds=2
      "eval.agents=[multi-module,one-module,fixed-stop,shuffled-gate]" --threads 2)
sweep=("${axes[@]}" eval.trials=30)
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_error() {  # expect_error TEXT command...: the command fails and its stderr holds TEXT
  local text=$1; shift
  if "$@" >out.txt 2>err.txt; then fail "expected an error ($text): $*"; fi
  grep -qF -- "$text" err.txt || { cat err.txt >&2; fail "error without '$text': $*"; }
}

"$mmrl" sweep "${sweep[@]}" -o whole >/dev/null 2>&1
for i in 0 1 2; do "$mmrl" sweep "${sweep[@]}" -o sharded --shard "$i/3" >shard$i.txt 2>&1; done
"$mmrl" sweep "${sweep[@]}" -o sharded --shard 2/3 >again.txt 2>&1  # a finished shard resumes: nothing to run
grep -q "ran 0 units" again.txt || fail "a finished shard ran units again"
md5sum sharded/shard-*-of-3.db >inputs.md5
"$mmrl" merge sharded/shard-{0,1,2}-of-3.db --db merged.db -o merged >/dev/null
"$rows" whole/results.db >whole.rows
"$rows" merged.db >merged.rows
cmp -s whole.rows merged.rows || { diff whole.rows merged.rows | head -20 >&2; fail "merged rows differ from the unsharded sweep's"; }
cmp -s whole/sweep.csv merged/sweep.csv || fail "the merged report's sweep.csv differs"
md5sum --quiet -c inputs.md5 || fail "merge changed a shard"
ls sharded | grep -q -- '-wal$\|-shm$' && fail "merge left files beside the shards"
"$mmrl" merge sharded/shard-{2,0,1}-of-3.db --db merged.db | grep -q "merged 0 of 3" || fail "a second merge merged again"
"$rows" merged.db | cmp -s - whole.rows || fail "a second merge changed the rows"

expect_error "missing shard(s) 1/3" "$mmrl" merge sharded/shard-{0,2}-of-3.db --db m1.db
expect_error "shard 0/3 given twice" "$mmrl" merge sharded/shard-{0,0,1,2}-of-3.db --db m2.db
expect_error "not a shard's store" "$mmrl" merge whole/results.db --db m3.db
cp sharded/shard-1-of-3.db other.db
sqlite3 other.db "UPDATE runs SET revision = 'abc123'"
expect_error "build revision" "$mmrl" merge sharded/shard-{0,2}-of-3.db other.db --db m4.db
cp sharded/shard-1-of-3.db unfinished.db
sqlite3 unfinished.db "UPDATE runs SET ended = NULL"
expect_error "shard 1/3 (unfinished.db) is not finished" "$mmrl" merge sharded/shard-{0,2}-of-3.db unfinished.db --db m5.db
"$mmrl" sweep "${axes[@]}" eval.trials=20 -o other --shard 1/3 >/dev/null 2>&1
expect_error "eval.trials: 30 -> 20" "$mmrl" merge sharded/shard-{0,2}-of-3.db other/shard-1-of-3.db --db m6.db
expect_error "is one of the shards" "$mmrl" merge sharded/shard-{0,1,2}-of-3.db --db sharded/shard-1-of-3.db
"$mmrl" sweep "${axes[@]}" eval.trials=30 -o two --shard 0/2 >/dev/null 2>&1
"$mmrl" sweep "${axes[@]}" eval.trials=30 -o two --shard 1/2 >/dev/null 2>&1
expect_error "holds a merge of 3 shards" "$mmrl" merge two/shard-{0,1}-of-2.db --db merged.db
md5sum --quiet -c inputs.md5 || fail "a refused merge changed a shard"
for f in m1 m2 m3 m4 m5 m6; do [ ! -e $f.db ] || fail "a refused merge wrote $f.db"; done
expect_error "is shard 0/3; asked for shard 1/3" "$mmrl" sweep "${sweep[@]}" -o sharded --shard 1/3 --db sharded/shard-0-of-3.db
expect_error "expected i/N with 0 <= i < N" "$mmrl" sweep "${sweep[@]}" --shard 3/3
expect_error "expected i/N with 0 <= i < N" "$mmrl" sweep "${sweep[@]}" --shard 1/x
# The scaling model on the stored sweep: one row per rank count, and bad counts refused.
"$mmrl" scaling whole/results.db --ranks 1,2,4 --measured 1=5.5 -o scaling >scaling.txt
[ "$(grep -c '^[124],' scaling/scaling.csv)" = 3 ] || fail "scaling.csv lacks a rank count"
grep -q "measured 5.5 s" scaling.txt || fail "the measured wall is not shown"
expect_error "expected rank counts from 1 to 2048" "$mmrl" scaling whole/results.db --ranks 0,2
expect_error "is given twice" "$mmrl" scaling whole/results.db --ranks 2,2
expect_error "3 ranks is not in --ranks" "$mmrl" scaling whole/results.db --ranks 1,2 --measured 3=5
expect_error "expected RANKS=SECONDS" "$mmrl" scaling whole/results.db --ranks 1,2 --measured 2=5s
echo "shards: merged rows and report equal the unsharded sweep's; every refusal names its cause"
