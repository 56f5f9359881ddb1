#!/usr/bin/env bash
# The driver of the studies whose cells are `mmrl SUBCOMMAND CONFIG OVERRIDES... --out OUT/<name>`
# (ladder/run.sh, learning_designs/run.sh): every cell of CELLS whose OUT/<name>/DONE does not
# exist yet is run (so a study stopped midway resumes), then `TABLE CELLS OUT` writes OUT/table.md.
# Usage: run_cells.sh SUBCOMMAND CELLS DONE TABLE OUT [extra mmrl arguments, e.g. -j 2]. MMRL: the binary
# (default build/release/mmrl), so a study can run from a copy while the tree rebuilds.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
# shellcheck source=for_each_cell.sh
source "$here/for_each_cell.sh"
subcommand=$1 cells=$2 done_file=$3 table=$4 out=$5
shift 5
extra=("$@")
mkdir -p "$out"
run_cell() {  # name config overrides...
  local name=$1 config=$2
  shift 2
  "${MMRL:-$root/build/release/mmrl}" "$subcommand" "$root/$config" "$@" --out "$out/$name" "${extra[@]}" >/dev/null
}
for_each_cell "$cells" "$out/{name}/$done_file" run_cell
/usr/bin/python3 "$table" "$cells" "$out" >"$out/table.md"
