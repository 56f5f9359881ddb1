#!/usr/bin/env bash
# The real mpirun: a sweep stores the same rows from one process (no MPI), -np 1, 2, 3 and
# 8 --oversubscribe; a rank killed with SIGKILL mid-sweep ends the job, without a hang, with
# rank 0's message; the same command again, on another number of ranks, resumes and ends with the
# rows of an uninterrupted run. Usage: mpi_test.sh MMRL SOURCE_DIR WORK_DIR
set -euo pipefail
mmrl=$1 src=$2 work=$3
rows="$src/tests/app/mpi/store_rows.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# Adaptive budgets (a gated unit waits for its baseline's trials, run on any rank) and the shuffled
# control (it replays multi-module's module runs: rerun where multi-module ran elsewhere).
small=("$src/configs/smoke.yaml" gate.lambda=5,40 learn.seeds=3 eval.trials=30 --traces 1
       "eval.agents=[multi-module,one-module,likelihood-gate,shuffled-gate]" eval.adaptive.enabled=true eval.adaptive.block=10)

"$mmrl" sweep "${small[@]}" --threads 2 --db one.db -o one >/dev/null 2>&1
"$rows" one.db >one.rows
[ "$(sqlite3 one.db 'SELECT count(*) FROM stops')" -gt 0 ] || fail "no adaptive unit in the test sweep"
for n in 1 2 3 8; do
  timeout 300 mpirun -np $n "$mmrl" sweep "${small[@]}" --threads 1 --db np$n.db -o np$n >np$n.out 2>np$n.err ||
    { cat np$n.err >&2; fail "mpirun -np $n failed"; }
  "$rows" np$n.db | cmp -s - one.rows || fail "-np $n stored other rows than one process"
  # One rank has no one to share with: it runs as a plain process, and says nothing of ranks.
  [ $n = 1 ] || grep -q "on $n MPI ranks" np$n.out || fail "-np $n: the sweep does not say it ran on $n ranks"
  [ "$(sqlite3 np$n.db "SELECT ranks || 'x' || threads_per_rank FROM runs")" = "${n}x1" ] || fail "-np $n: ranks not recorded"
done
cmp -s one/sweep.csv np3/sweep.csv || fail "the report of -np 3 differs"

# The MPI batch script of docs/scaling.md, as Slurm would start it (2 tasks x 1 cpu), through mpirun here.
SLURM_NTASKS=2 SLURM_CPUS_PER_TASK=1 SLURM_JOB_ID=test MMRL="$mmrl" OUT=sbatch timeout 300 \
  "$src/docs/examples/mpi_sweep.sbatch" "${small[@]}" --no-figures >sbatch.out 2>sbatch.err ||
  { cat sbatch.err >&2; fail "the batch script failed"; }
"$rows" sbatch/results.db | cmp -s - one.rows || fail "the batch script's sweep stored other rows than one process"
# Rank 0's counted writes and requests (run_info), and the scaling model's count for the same run:
# writes are the units' rows and traces (a system a second rank learns again adds its unit row);
# requests depend on how many units rank 0's own worker took (its calls are not messages), which
# swings at few ranks and under load: checked at 8, within a factor of 1.6.
for n in 3 8; do
  got=$(sqlite3 np$n.db "SELECT value FROM run_info WHERE key = 'mpi_writes'")
  [ -n "$got" ] && [ "$got" -gt 0 ] || fail "-np $n: rank 0 recorded no writes"
  line=$("$mmrl" scaling np$n.db --ranks 1,$n | grep "^The run itself") || fail "-np $n: scaling does not set the counts beside the model's"
  python3 - "$line" "$n" <<'PY' || fail "-np $n: the model's counts are off: $line"
import re, sys
m = re.search(r"counted on rank 0: (\d+) requests, (\d+) writes, (\d+) commits \(the model at (\d+) ranks: (\d+), (\d+), (\d+)\)", sys.argv[1])
assert m, sys.argv[1]
req, wr, com, r, mreq, mwr, mcom = map(int, m.groups())
assert r == int(sys.argv[2])
assert abs(wr - mwr) <= 0.1 * wr, ("writes", wr, mwr)
# Requests swing with how many units rank 0's own worker takes (its calls are not messages):
# within a factor of 1.6 either way (a walk over ranks x units would be ten times off).
assert r < 8 or mreq / 1.6 <= req <= 1.6 * mreq, ("requests", req, mreq)
PY
done

# `mmrl run` on ranks: the same trials and figure as one process, ranks recorded.
run=("$src/configs/smoke.yaml" learn.seeds=2 eval.trials=30)
"$mmrl" run "${run[@]}" --threads 2 -o run1 >/dev/null 2>&1
timeout 300 mpirun -np 3 "$mmrl" run "${run[@]}" --threads 1 -o run3 >run3.out 2>run3.err || { cat run3.err >&2; fail "mpirun run failed"; }
cmp -s run1/trials.csv run3/trials.csv || fail "mpirun -np 3 mmrl run: trials.csv differs from one process's"
cmp -s run1/figure_trace.csv run3/figure_trace.csv || fail "mpirun -np 3 mmrl run: the figure's trace differs"
grep -q '"ranks": 3' run3/summary.json || fail "summary.json does not record 3 ranks"
grep -q '"ranks": 1' run1/summary.json || fail "summary.json does not record 1 rank"

# Ranks given different jobs (mpirun's `A : B` form, as nodes holding different copies of a config
# would be): refused before any unit, naming the rank and the keys; nothing is stored.
ab=("$src/configs/smoke.yaml" gate.lambda=5,40 learn.seeds=1)
rc=0
timeout 120 mpirun -np 1 "$mmrl" sweep "${ab[@]}" eval.trials=10 --threads 1 -o ab : -np 1 "$mmrl" sweep "${ab[@]}" \
  eval.trials=11 --threads 1 -o ab >ab.out 2>ab.err || rc=$?
[ "$rc" = 2 ] || { cat ab.err >&2; fail "ranks given different sweeps: exit $rc, expected 2"; }
grep -q "rank 1 was given another job than rank 0" ab.err && grep -q "eval.trials: 10 -> 11" ab.err ||
  { cat ab.err >&2; fail "the refusal does not name the rank and the key"; }
[ ! -e ab/results.db ] || fail "a refused job of ranks left a store"
# Ranks given different --threads run (the results do not depend on it), and each rank's is recorded
# (unbound: mpirun binds each of two ranks to one core, where 2 threads run as 1).
timeout 120 mpirun --bind-to none -np 1 "$mmrl" sweep "${ab[@]}" eval.trials=10 --threads 1 -o th : -np 1 "$mmrl" sweep "${ab[@]}" \
  eval.trials=10 --threads 2 -o th >th.out 2>th.err || { cat th.err >&2; fail "ranks with different --threads failed"; }
[ "$(sqlite3 th/results.db "SELECT value FROM run_info WHERE key = 'threads_by_rank'")" = "1,2" ] ||
  fail "each rank's threads are not recorded"

# A worker rank killed mid-sweep. Under heavy load mpirun can drop the last lines of rank 0's
# stderr as it tears the job down (rank 0 writes its message from the SIGTERM handler at once):
# the message must appear in one of two attempts; every other check holds on each.
long=("$src/configs/smoke.yaml" gate.lambda=5,10,20,40 learn.seeds=3 eval.trials=600)
for attempt in 1 2; do
  rm -rf killed killed.db killed.db-wal killed.db-shm
  # In a session of its own: mpirun ending the job signals its process group, which is not ours.
  ( rc=0; setsid --wait timeout 120 mpirun -np 3 "$mmrl" sweep "${long[@]}" --threads 1 --db killed.db -o killed >killed.out 2>killed.err || rc=$?
    echo $rc >killed.rc ) &
  job=$!
  victim=""
  for _ in $(seq 1 600); do  # wait for the first stored trials, then kill a rank that is not rank 0
    if [ -s killed.db ] && [ "$(sqlite3 killed.db 'SELECT count(*) FROM trials' 2>/dev/null || echo 0)" -gt 0 ]; then
      for pid in $(pgrep -f "^$mmrl sweep .*killed.db" || true); do
        r=$(tr '\0' '\n' </proc/$pid/environ 2>/dev/null | sed -n 's/^OMPI_COMM_WORLD_RANK=//p')
        if [ -n "$r" ] && [ "$r" != 0 ]; then victim=$pid; break; fi
      done
      [ -n "$victim" ] && break
    fi
    sleep 0.1
  done
  [ -n "$victim" ] || fail "no worker rank to kill"
  kill -9 "$victim"
  wait $job
  rc=$(cat killed.rc)
  [ "$rc" != 0 ] || fail "the job with a killed rank exited 0"
  [ "$rc" != 124 ] || fail "the job with a killed rank hung (timeout)"
  grep -q "Every unit finished so far is in the store" killed.err && break
  [ $attempt = 2 ] && { cat killed.err >&2; fail "no message from rank 0, in two attempts"; }
  echo "mpi: attempt $attempt: rank 0's message was not forwarded by mpirun; again" >&2
done
stored=$(sqlite3 killed.db 'SELECT count(*) FROM trials')
timeout 300 mpirun -np 2 "$mmrl" sweep "${long[@]}" --threads 1 --db killed.db -o killed >resumed.out 2>resumed.err ||
  { cat resumed.err >&2; fail "the resumed run failed"; }
grep -q "resuming the run" resumed.out || fail "the rerun did not resume"
"$mmrl" sweep "${long[@]}" --threads 2 --db whole.db -o whole >/dev/null 2>&1
"$rows" killed.db | cmp -s - <("$rows" whole.db) || fail "killed and resumed rows differ from an uninterrupted run's"
echo "mpi: identical rows at 1, 2, 3 and 8 ranks; ranks given different sweeps refused, different threads recorded; mmrl run on 3 ranks gives one process's trials and figure; a killed rank ended the job (rc $rc, $stored trials kept); resumed on 2 ranks to the uninterrupted rows"
