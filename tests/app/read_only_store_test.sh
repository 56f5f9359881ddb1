#!/usr/bin/env bash
# The store turns read-only. (1) Mid-sweep: after N writes to the store every further write fails
# with EROFS, as on a file system remounted read-only (erofs_shim.cpp, loaded with LD_PRELOAD: a
# tmpfs cannot be remounted read-only while a writer holds the store open). The sweep ends with
# exit code 2 and a message naming the store and the cause, the store stays consistent, and the
# same command resumes once the store is writable to the rows of an uninterrupted sweep. (2) A
# store on a file system mounted read-only (a tmpfs, remounted ro; skipped, saying why, where one
# cannot be mounted): the sweep is refused before any work and the store's bytes are unchanged.
# Usage: read_only_store_test.sh MMRL SOURCE_DIR WORK_DIR SHIM
set -euo pipefail
mmrl=$1 src=$2 work=$3 shim=$4
rows="$src/tests/app/mpi/store_rows.sh"
umount "$work/small" 2>/dev/null || true  # left mounted by a run that was killed
rm -rf "$work" && mkdir -p "$work" && cd "$work" && work=$(pwd -P)  # the shim sees resolved paths
fail() { echo "FAIL: $*" >&2; exit 1; }
sweep=("$src/configs/smoke.yaml" gate.lambda=5,40 learn.seeds=1 explore.episodes=150 eval.trials=10
       "eval.agents=[multi-module,one-module]" --threads 2 --no-figures)

"$mmrl" sweep "${sweep[@]}" -o whole >/dev/null 2>&1 || fail "the uninterrupted sweep failed"
"$rows" whole/results.db >whole.rows
total=$(sqlite3 whole/results.db "SELECT COUNT(*) FROM trials")

# (1) Read-only mid-sweep. The sweep's writes to its store are counted, then the fault is put
# after 10% of them and after 50%, 55%, ... until one lands between trial rows (most writes set
# the store up, the rows come late, and the last are the checkpoint at close, whose failure
# SQLite leaves in the WAL: nothing is lost and the sweep succeeds, which is checked too).
n=$(MMRL_TEST_EROFS_MATCH="$work/counted/results.db" MMRL_TEST_EROFS_AFTER=count LD_PRELOAD="$shim" \
    "$mmrl" sweep "${sweep[@]}" -o counted 2>&1 >/dev/null | sed -n 's/^erofs_shim: \([0-9]*\) writes$/\1/p')
[ -n "$n" ] && [ "$n" -ge 50 ] || fail "expected at least 50 writes to the store, counted '$n'"
mid=""
for pct in 10 50 55 60 65 70 75 80 85 90 95; do
  after=$((n * pct / 100))
  rm -rf ro
  rc=0
  MMRL_TEST_EROFS_MATCH="$work/ro/results.db" MMRL_TEST_EROFS_AFTER=$after LD_PRELOAD="$shim" \
    "$mmrl" sweep "${sweep[@]}" -o ro >ro.out 2>&1 || rc=$?
  stored=$(sqlite3 ro/results.db "SELECT COUNT(*) FROM trials" 2>/dev/null || echo 0)
  sqlite3 ro/results.db "PRAGMA integrity_check" | grep -qx ok || fail "read-only after $after writes: the store is not consistent"
  if [ $rc = 0 ]; then
    [ "$stored" = "$total" ] || fail "read-only after $after writes: the sweep succeeded with $stored of $total rows"
  else
    [ $rc = 2 ] || { cat ro.out >&2; fail "read-only after $after writes: expected exit code 2 with a message, got $rc"; }
    grep "file system holding the store is read-only" ro.out | grep -qF "$work/ro/results.db" ||
      { cat ro.out >&2; fail "read-only after $after writes: no message naming the store and saying its file system is read-only"; }
    [ "$stored" -lt "$total" ] || fail "read-only after $after writes: refused, yet all $total rows are stored"
  fi
  "$mmrl" sweep "${sweep[@]}" -o ro >resume.out 2>&1 || { cat resume.out >&2; fail "read-only after $after writes: the resumed sweep failed"; }
  "$rows" ro/results.db | cmp -s - whole.rows || fail "read-only after $after writes: rows differ after resuming"
  echo "read-only store: after $after of $n writes: exit $rc with $stored of $total rows stored; resumed to the same rows"
  if [ "$pct" != 10 ] && [ "$stored" -gt 0 ] && [ "$stored" -lt "$total" ]; then mid=$after; break; fi
done
[ -n "$mid" ] || fail "no fault point landed between trial rows"

# (2) A store on a read-only mount.
mkdir small
if ! mount -t tmpfs -o size=8m tmpfs small 2>/dev/null; then
  echo "read-only store: the read-only mount case skipped: cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN)"
  exit 0
fi
trap 'umount "$work/small" 2>/dev/null || true' EXIT
MMRL_FAULT_AT=40 "$mmrl" sweep "${sweep[@]}" --db small/part.db -o part >/dev/null 2>&1 || true
[ -f small/part.db ] || fail "the partial sweep left no store"
"$mmrl" sweep "${sweep[@]}" --db small/whole.db -o whole_small >/dev/null 2>&1 || fail "the sweep into the tmpfs failed"
sum_before=$(cd small && sha256sum part.db* | sha256sum)
mount -o remount,ro small || fail "cannot remount the tmpfs read-only"
rc=0
start=$SECONDS
"$mmrl" sweep "${sweep[@]}" --db small/part.db -o part >part.out 2>&1 || rc=$?
[ $rc = 2 ] || { cat part.out >&2; fail "read-only mount: expected exit code 2 with a message, got $rc"; }
grep "file system holding the store is read-only" part.out | grep -qF "$work/small/part.db" ||
  { cat part.out >&2; fail "read-only mount: no message naming the store and saying its file system is read-only"; }
if grep -q "explor" part.out; then cat part.out >&2; fail "read-only mount: work started before the refusal"; fi
[ "$(cd small && sha256sum part.db* | sha256sum)" = "$sum_before" ] || fail "read-only mount: the store's files changed"
# A finished store there is reported and exported as it lies; a new store there says read-only.
whole_before=$(cd small && sha256sum whole.db* | sha256sum)
"$mmrl" report small/whole.db -o ro_report --no-figures >ro_report.out 2>&1 || { cat ro_report.out >&2; fail "read-only mount: a finished store could not be reported"; }
"$mmrl" export small/whole.db --csv ro_csv >ro_csv.out 2>&1 || { cat ro_csv.out >&2; fail "read-only mount: a finished store could not be exported"; }
cmp -s ro_csv/trials.csv <("$mmrl" export whole/results.db --csv whole_csv >/dev/null 2>&1 && cat whole_csv/trials.csv) ||
  fail "read-only mount: the exported trials differ from the same sweep's"
[ "$(cd small && sha256sum whole.db* | sha256sum)" = "$whole_before" ] || fail "read-only mount: reading changed the store"
rc=0
"$mmrl" sweep "${sweep[@]}" --db small/new.db -o new_ro >new.out 2>&1 || rc=$?
[ $rc = 2 ] && grep -q "is mounted read-only" new.out || { cat new.out >&2; fail "read-only mount: a new store there does not say read-only"; }
echo "read-only store: a store on a read-only mount refused in $((SECONDS - start)) s, before any work, its bytes unchanged; a finished one reported and exported"
