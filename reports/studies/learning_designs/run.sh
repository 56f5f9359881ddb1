#!/usr/bin/env bash
# Issue 29 part 5's learning designs (learning_designs.md): `mmrl run` for every cell of cells.txt
# into OUT/<name>/ (the run's report, summary.json, trials.csv), then OUT/table.md, the mechanism
# criterion per cell. Usage: run.sh OUT [extra mmrl run arguments]. A cell whose summary.json
# exists is not run again (delete its folder to rerun).
here="$(cd "$(dirname "$0")" && pwd)"
exec "$here/../run_cells.sh" run "$here/cells.txt" summary.json "$here/table.py" "$@"
