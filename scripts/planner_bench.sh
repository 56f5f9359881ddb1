#!/usr/bin/env bash
# The planner benchmark in one command: build, generate the benchmark MDPs and export a learned
# module once (build/mdp/), measure the machine's limits, solve every method x form x size, and
# write the table and plot.
#   ./scripts/planner_bench.sh [OUT] [--aitoolbox DIR]
# OUT defaults to out/planner (the reference is reports/reference/planner). --aitoolbox DIR adds
# AI-Toolbox's value iteration as a measured peer: DIR is a copy of its source (a folder with
# include/ and src/, or a git repository, which is exported into build/aitoolbox-src); it is built
# into build/release with our flags and never enters this repository.
set -euo pipefail
out=out/planner
aitoolbox=""
while [ $# -gt 0 ]; do
  case "$1" in
    --aitoolbox)
      [ $# -ge 2 ] || { echo "planner_bench.sh: --aitoolbox needs a folder" >&2; exit 2; }
      [ -d "$2" ] || { echo "planner_bench.sh: --aitoolbox '$2': no such folder" >&2; exit 2; }
      aitoolbox=$(cd "$2" && pwd); shift 2 ;;  # absolute, before the cd below
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "planner_bench.sh: unknown option '$1' (expected [OUT] [--aitoolbox DIR])" >&2; exit 2 ;;
    *) out=$(realpath -m -- "$1"); shift ;;
  esac
done
cd "$(dirname "$0")/.."
./scripts/build.sh
peer=()
if [ -n "$aitoolbox" ]; then
  src=$aitoolbox
  if [ ! -d "$aitoolbox/include/AIToolbox" ]; then  # a git repository (bare or not): export its tree
    git -C "$aitoolbox" rev-parse --git-dir >/dev/null 2>&1 ||
      { echo "planner_bench.sh: --aitoolbox '$aitoolbox': neither AI-Toolbox's source (include/AIToolbox) nor a git repository" >&2; exit 2; }
    src=build/aitoolbox-src
    rm -rf "$src" && mkdir -p "$src"
    git -C "$aitoolbox" archive HEAD include src | tar -x -C "$src"
  fi
  cmake build/release -DMMRL_AITOOLBOX_DIR="$(cd "$src" && pwd)" >/dev/null
  cmake --build build/release --target mmrl_aitoolbox_vi -j"$(nproc)"
  peer=(--aitoolbox build/release/bench/mmrl_aitoolbox_vi)
fi
rev=$(git describe --always --dirty --abbrev=12 2>/dev/null || echo unknown)
exec /usr/bin/python3 reports/planner_report.py --mmrl build/release/mmrl \
  --limits build/release/bench/micro/mmrl_machine_limits --mdp-root build/mdp --out "$out" --revision "$rev" \
  ${MMRL_PLANNER_SIZES:+--sizes "$MMRL_PLANNER_SIZES"} "${peer[@]}"
