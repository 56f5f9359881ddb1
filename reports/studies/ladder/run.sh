#!/usr/bin/env bash
# The information ladder study: `mmrl ladder` for every design of designs.txt into OUT/<name>/
# (ladder.md, .csv, .json, .png), then OUT/table.md, every design's rungs side by side.
# Usage: run.sh OUT [extra mmrl ladder arguments, e.g. --fit-episodes 20000]. A design whose
# ladder.json exists is not run again (delete its folder to rerun).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
# shellcheck source=../for_each_cell.sh
source "$here/../for_each_cell.sh"
out="$1"
shift 1
extra=("$@")
mkdir -p "$out"
run_design() {  # name config overrides...
  local name=$1 config=$2
  shift 2
  "$root/build/release/mmrl" ladder "$root/$config" "$@" --out "$out/$name" "${extra[@]}" >/dev/null
}
for_each_cell "$here/designs.txt" "$out/{name}/ladder.json" run_design
/usr/bin/python3 "$here/table.py" "$here/designs.txt" "$out" >"$out/table.md"
