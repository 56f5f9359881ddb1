#!/usr/bin/env bash
# The self-assignment study: `mmrl run` for every cell of a cells file into OUT/<name>/ (report.md,
# summary.json, trials.csv), then the table (table.py: OUT/table.md). Usage: run.sh CELLS OUT
# [extra mmrl arguments, e.g. --threads 2]. A cell whose summary.json exists is not run again. MMRL: the
# binary (default build/release/mmrl), so a study can run from a copy while the tree rebuilds.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
# shellcheck source=../for_each_cell.sh
source "$here/../for_each_cell.sh"
cells="$1"
out="$2"
shift 2
extra=("$@")
mkdir -p "$out"
run_cell() {  # name config overrides...
  local name=$1 config=$2
  shift 2
  "${MMRL:-$root/build/release/mmrl}" run "$root/$config" "$@" "name=$name" --out "$out/$name" --no-figures "${extra[@]}" \
    >"$out/$name.log" 2>&1
}
for_each_cell "$cells" "$out/{name}/summary.json" run_cell
/usr/bin/python3 "$here/table.py" "$cells" "$out" >"$out/table.md"
