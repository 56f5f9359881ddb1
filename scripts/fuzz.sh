#!/usr/bin/env bash
# libFuzzer on the six parsers (tests/fuzz), each for a bounded time:
#   ./scripts/fuzz.sh [SECONDS_PER_TARGET [SEED]]    default 60 s, a fresh random seed
# (CI passes a fixed seed, so each run starts from the same mutation sequence; how far it gets in
# SECONDS depends on the machine's speed, and build/fuzz/corpus grows between local runs)
# Builds the targets with clang (preset fuzz: every library instrumented, ASan on) into
# build/fuzz, seeds each from tests/fuzz/corpus (the config target also from configs/, the store
# target from a small store the tool writes), and prints executions per second and coverage per
# target. A crash's input is written to tests/fuzz/crashes/<target>/ (commit it with the fix:
# the test suite replays that folder) and fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
seed=${2:-0}  # libFuzzer's -seed: 0 draws one
case "$secs$seed" in *[!0-9]*) echo "usage: $0 [SECONDS_PER_TARGET [SEED]] (whole numbers)" >&2; exit 2 ;; esac
./scripts/setup.sh
# libFuzzer and the ASan runtime are in clang 14's runtime package (a Recommends of clang, so
# named here); GCC has no -fsanitize=fuzzer.
missing=()
for p in clang libclang-rt-14-dev; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  $( [ "$(id -u)" = 0 ] || echo sudo ) apt-get install -y --no-install-recommends "${missing[@]}"
fi
./scripts/build.sh mmrl >/dev/null  # writes the store target's seed
[ -f build/fuzz/CMakeCache.txt ] || cmake --preset fuzz >/dev/null
targets=(config sweep_expression mdp_reader store_reader transition_stream record_wire)
cmake --build --preset fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
tests/fuzz/make_store_seed.sh build/release/mmrl "$PWD" build/fuzz/store_seed
cmake --build --preset fuzz -j"$(nproc)" --target make_wire_seed
build/fuzz/tests/fuzz/make_wire_seed build/fuzz/wire_seed
status=0
printf '%-18s %10s %12s %8s %8s\n' target seconds exec/s cov ft
for t in "${targets[@]}"; do
  work=build/fuzz/corpus/$t && mkdir -p "$work" "tests/fuzz/crashes/$t"
  seeds=("tests/fuzz/corpus/$t")
  [ "$t" = config ] && seeds+=(configs)
  [ "$t" = store_reader ] && seeds=(build/fuzz/store_seed)
  [ "$t" = record_wire ] && seeds=(build/fuzz/wire_seed)
  log=build/fuzz/$t.log
  rc=0
  "build/fuzz/tests/fuzz/fuzz_$t" -max_total_time="$secs" -seed="$seed" -print_final_stats=1 -rss_limit_mb=4096 -timeout=20 \
    -artifact_prefix="tests/fuzz/crashes/$t/" "$work" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  printf '%-18s %10s %12s %8s %8s\n' "$t" "$secs" "${execs:-?}" "${cov:-?}" "${ft:-?}"
  if [ $rc != 0 ]; then
    echo "fuzz_$t failed (exit $rc): see $log; the input is in tests/fuzz/crashes/$t/" >&2
    status=1
  fi
done
exit $status
