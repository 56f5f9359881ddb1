#!/usr/bin/env bash
# Issue 29 part 5's learning designs (learning_designs.md): `mmrl run` for every cell of cells.txt
# into OUT/<name>/ (the run's report, summary.json, trials.csv), then OUT/table.md, the mechanism
# criterion per cell. Usage: run.sh OUT [extra mmrl run arguments]. A cell whose summary.json
# exists is not run again (delete its folder to rerun).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
# shellcheck source=../for_each_cell.sh
source "$here/../for_each_cell.sh"
out="$1"
shift 1
extra=("$@")
mkdir -p "$out"
run_cell() {  # name config overrides...
  local name=$1 config=$2
  shift 2
  "$root/build/release/mmrl" run "$root/$config" "$@" --out "$out/$name" "${extra[@]}" >/dev/null
}
for_each_cell "$here/cells.txt" "$out/{name}/summary.json" run_cell
/usr/bin/python3 "$here/table.py" "$here/cells.txt" "$out" >"$out/table.md"
