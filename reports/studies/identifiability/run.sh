#!/usr/bin/env bash
# The ceiling map: `mmrl identifiability --json` for every design of a designs file (designs.txt,
# grid.txt), into OUT/<name>.json, then the table and figure (map.py: OUT/<file>.md, OUT/<file>.png).
# Usage: run.sh DESIGNS OUT [extra mmrl arguments, e.g. --fit-episodes 20000]. A design whose JSON
# exists is not run again (delete it to rerun).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
# shellcheck source=../for_each_cell.sh
source "$here/../for_each_cell.sh"
designs="$1"
out="$2"
shift 2
extra=("$@")
mkdir -p "$out"
run_design() {  # name config overrides...
  local name=$1 config=$2
  shift 2
  "$root/build/release/mmrl" identifiability "$root/$config" "$@" --json "${extra[@]}" >"$out/$name.json.tmp"
  mv "$out/$name.json.tmp" "$out/$name.json"
}
for_each_cell "$designs" "$out/{name}.json" run_design
/usr/bin/python3 "$here/map.py" "$designs" "$out"
