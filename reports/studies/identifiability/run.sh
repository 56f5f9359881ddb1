#!/usr/bin/env bash
# The ceiling map: `mmrl identifiability --json` for every design of designs.txt, into OUT/<name>.json,
# then the table and figures (map.py). Usage: run.sh [OUT] [extra mmrl arguments, e.g. --fit-episodes 20000]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out="${1:-$root/out/identifiability}"
shift || true
mkdir -p "$out"
while read -r name config overrides; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  # shellcheck disable=SC2086  # the overrides are the fixed words of designs.txt
  "$root/build/release/mmrl" identifiability "$root/$config" $overrides --json "$@" > "$out/$name.json.tmp"
  mv "$out/$name.json.tmp" "$out/$name.json"
  echo "$name: done" >&2
done < "$here/designs.txt"
/usr/bin/python3 "$here/map.py" "$here/designs.txt" "$out"
