#!/usr/bin/env bash
# The field's positive control (field_control.md): the identifiability ceiling and the ladder of
# the declared design, into OUT/ceiling.json and OUT/ladder/.
# Usage: run.sh OUT [extra mmrl arguments, e.g. --fit-episodes 20000].
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out="$1"
shift 1
mkdir -p "$out"
design=(robot.wheel_levels=[0] camera.sectors=16 camera.ring_edges=[0.3,0.4,0.5,0.6,0.7,0.75,0.8,0.9]
  camera.heading_sectors=8 opponent.speed=0.8 opponent.at_wall=wrap)
"$root/build/release/mmrl" identifiability "$root/configs/paper.yaml" "${design[@]}" --no-learned --json "$@" \
  >"$out/ceiling.json.tmp"
mv "$out/ceiling.json.tmp" "$out/ceiling.json"
"$root/build/release/mmrl" ladder "$root/configs/paper.yaml" "${design[@]}" --out "$out/ladder" "$@" >/dev/null
