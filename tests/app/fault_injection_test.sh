#!/usr/bin/env bash
# Faults beyond one kill. (1) A sweep ended hard at write boundaries spread over its whole run
# (MMRL_FAULT_AT=K: just before or after the K-th commit) and resumed each time ends with exactly
# the rows of an uninterrupted sweep. (2) `mmrl run --db` killed with SIGKILL at several moments
# and rerun does too. (3) The store's disk filling up mid-sweep (a small tmpfs) ends with a clear
# error naming the file, leaves the store consistent, and the sweep resumes to the same rows once
# there is room (skipped, saying why, where a tmpfs cannot be mounted).
# Usage: fault_injection_test.sh MMRL SOURCE_DIR WORK_DIR
set -euo pipefail
mmrl=$1 src=$2 work=$3
rows="$src/tests/app/mpi/store_rows.sh"
umount "$work/small" 2>/dev/null || true  # left mounted by a run that was killed
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
sweep=("$src/configs/smoke.yaml" gate.lambda=5,40 learn.seeds=1 explore.episodes=150 eval.trials=10
       "eval.agents=[multi-module,one-module,shuffled-gate]" --threads 2 --no-figures)

"$mmrl" sweep "${sweep[@]}" -o whole >/dev/null 2>&1 || fail "the uninterrupted sweep failed"
"$rows" whole/results.db >whole.rows
n=$(MMRL_FAULT_AT=count "$mmrl" sweep "${sweep[@]}" -o counted 2>&1 >/dev/null |
    sed -n 's/^mmrl: \([0-9]*\) write boundaries.*/\1/p')
[ -n "$n" ] && [ "$n" -ge 20 ] || fail "expected at least 20 write boundaries, counted '$n'"
# 20 boundaries spread evenly over 1..n, both ends included.
picks=$(python3 -c "n=$n; print(' '.join(str(round(1 + i * (n - 1) / 19)) for i in range(20)))")
for k in $picks; do
  rm -rf f
  rc=0
  MMRL_FAULT_AT=$k "$mmrl" sweep "${sweep[@]}" -o f >f.out 2>&1 || rc=$?
  [ $rc = 86 ] || { cat f.out >&2; fail "boundary $k of $n: expected the injected exit (86), got $rc"; }
  if ! "$mmrl" sweep "${sweep[@]}" -o f >resume.out 2>&1; then cat resume.out >&2; fail "boundary $k of $n: the resumed sweep failed"; fi
  "$rows" f/results.db | cmp -s - whole.rows || { "$rows" f/results.db | diff - whole.rows | head >&2; fail "boundary $k of $n: rows differ after resuming"; }
  cmp -s f/sweep.csv whole/sweep.csv || fail "boundary $k of $n: the report differs after resuming"
done
echo "fault injection: $n write boundaries, resumed after $(echo $picks | wc -w) of them to the uninterrupted rows"

# mmrl run --db, SIGKILLed at several moments.
run=("$src/configs/smoke.yaml" learn.seeds=1 explore.episodes=300 eval.trials=40 --threads 2 --no-figures)
"$mmrl" run "${run[@]}" --db run_whole.db -o run_whole >/dev/null 2>&1 || fail "the uninterrupted run failed"
"$rows" run_whole.db >run_whole.rows
for delay in 0.3 0.9 1.6; do
  rm -rf run_k run_k.db*
  timeout -s KILL "$delay" "$mmrl" run "${run[@]}" --db run_k.db -o run_k >/dev/null 2>&1 || true
  "$mmrl" run "${run[@]}" --db run_k.db -o run_k >run_k.out 2>&1 || { cat run_k.out >&2; fail "run --db rerun after SIGKILL at $delay s failed"; }
  "$rows" run_k.db | cmp -s - run_whole.rows || fail "run --db killed at $delay s: the rerun's rows differ"
  [ ! -e run_k/INCOMPLETE.txt ] || fail "the rerun left INCOMPLETE.txt"
done
echo "fault injection: run --db killed at 0.3, 0.9 and 1.6 s and rerun to the uninterrupted rows"

# The disk fills up mid-sweep.
mkdir small
if ! mount -t tmpfs -o size=400k tmpfs small 2>/dev/null; then
  echo "fault injection: disk-full case skipped: cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)"
  exit 0
fi
trap 'umount "$work/small" 2>/dev/null || true' EXIT
rc=0
"$mmrl" sweep "${sweep[@]}" --db small/full.db -o full >full.out 2>&1 || rc=$?
if [ $rc = 0 ]; then
  echo "fault injection: disk-full case inconclusive: the sweep fitted in 400 kB"
else
  [ $rc = 2 ] || { cat full.out >&2; fail "disk full: expected exit code 2 with a message, got $rc"; }
  grep -q "small/full.db" full.out || { cat full.out >&2; fail "disk full: the message does not name the store"; }
  grep -q "disk holding the store is full" full.out || { cat full.out >&2; fail "disk full: the message does not say the disk is full"; }
  sqlite3 small/full.db "PRAGMA integrity_check" | grep -qx ok || fail "disk full: the store is not consistent"
  cp small/full.db* . && umount small && trap - EXIT
  "$mmrl" sweep "${sweep[@]}" --db full.db -o full >full2.out 2>&1 || { cat full2.out >&2; fail "disk full: the resumed sweep failed"; }
  "$rows" full.db | cmp -s - whole.rows || fail "disk full: rows differ after resuming with room"
  echo "fault injection: disk full mid-sweep refused naming the store; resumed with room to the same rows"
fi
