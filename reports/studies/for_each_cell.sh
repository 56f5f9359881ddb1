# Sourced by the study drivers (identifiability/run.sh, self_assignment/run.sh, run_cells.sh): the loop over a
# cells file. Each line is "name config overrides..." (blank lines and # comments skipped);
# for_each_cell CELLS DONE FN calls `FN name config overrides...` for every cell whose file DONE
# (a path with {name} in it) does not exist yet, so a study stopped midway resumes.
for_each_cell() {
  local cells=$1 done_pattern=$2 fn=$3 name config overrides
  while read -r name config overrides; do
    [[ -z "$name" || "$name" == \#* ]] && continue
    [[ -f "${done_pattern//\{name\}/$name}" ]] && continue
    # shellcheck disable=SC2086  # the overrides are the fixed words of the cells file
    "$fn" "$name" "$config" $overrides
    echo "$name: done" >&2
  done <"$cells"
}
