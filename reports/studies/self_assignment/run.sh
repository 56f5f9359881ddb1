#!/usr/bin/env bash
# The self-assignment study: `mmrl run` for every cell of a cells file into OUT/<name>/ (report.md,
# summary.json, trials.csv), then the table (table.py: OUT/table.md). Usage: run.sh CELLS OUT
# [extra mmrl arguments, e.g. --threads 2]. A cell whose summary.json exists is not run again.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
cells="$1"
out="$2"
shift 2
mkdir -p "$out"
while read -r name config overrides; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  [[ -f "$out/$name/summary.json" ]] && continue
  # shellcheck disable=SC2086  # the overrides are the fixed words of the cells file
  "$root/build/release/mmrl" run "$root/$config" $overrides "name=$name" --out "$out/$name" --no-figures "$@" > "$out/$name.log" 2>&1
  echo "$name: done" >&2
done < "$cells"
/usr/bin/python3 "$here/table.py" "$cells" "$out" > "$out/table.md"
