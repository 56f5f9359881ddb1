#!/usr/bin/env bash
# The planner benchmark in one command: build, generate the benchmark MDPs once (build/mdp/),
# measure the machine's limits, solve every method x form x size, and write the table and plot.
#   ./scripts/planner_bench.sh [OUT]      (default out/planner; the reference is reports/reference/planner)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
out=${1:-out/planner}
rev=$(git describe --always --dirty --abbrev=12 2>/dev/null || echo unknown)
exec /usr/bin/python3 reports/planner_report.py --mmrl build/release/mmrl \
  --limits build/release/bench/micro/mmrl_machine_limits --mdp-root build/mdp --out "$out" --revision "$rev" \
  ${MMRL_PLANNER_SIZES:+--sizes "$MMRL_PLANNER_SIZES"}
