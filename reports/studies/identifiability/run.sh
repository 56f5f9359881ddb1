#!/usr/bin/env bash
# The ceiling map: `mmrl identifiability --json` for every design of a designs file (designs.txt,
# grid.txt), into OUT/<name>.json, then the table and figure (map.py: OUT/<file>.md, OUT/<file>.png).
# Usage: run.sh DESIGNS OUT [extra mmrl arguments, e.g. --fit-episodes 20000]. A design whose JSON
# exists is not run again (delete it to rerun).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
designs="$1"
out="$2"
shift 2
mkdir -p "$out"
while read -r name config overrides; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  [[ -f "$out/$name.json" ]] && continue
  # shellcheck disable=SC2086  # the overrides are the fixed words of the designs file
  "$root/build/release/mmrl" identifiability "$root/$config" $overrides --json "$@" > "$out/$name.json.tmp"
  mv "$out/$name.json.tmp" "$out/$name.json"
  echo "$name: done" >&2
done < "$designs"
/usr/bin/python3 "$here/map.py" "$designs" "$out"
