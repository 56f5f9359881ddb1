#!/usr/bin/env bash
# The information ladder study: `mmrl ladder` for every design of designs.txt into OUT/<name>/
# (ladder.md, .csv, .json, .png), then OUT/table.md, every design's rungs side by side.
# Usage: run.sh OUT [extra mmrl ladder arguments, e.g. --fit-episodes 20000]. A design whose
# ladder.json exists is not run again (delete its folder to rerun).
here="$(cd "$(dirname "$0")" && pwd)"
exec "$here/../run_cells.sh" ladder "$here/designs.txt" ladder.json "$here/table.py" "$@"
