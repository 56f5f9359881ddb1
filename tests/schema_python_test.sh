#!/usr/bin/env bash
# reports/mmrl_schema.py reads the record fields from the tool (`mmrl schema`): a declared field is
# found, a field the tool does not declare stops the reader naming record and field, and the
# self-assignment table's fields are declared. Usage: schema_python_test.sh MMRL SOURCE_DIR
set -euo pipefail
mmrl="$1"
src="$2"
reader="$src/reports/mmrl_schema.py"
out="$(/usr/bin/python3 "$reader" "$mmrl" TrialRecord seed outcome final_ball_distance)"
[[ "$out" == "TrialRecord: seed, outcome, success, steps, collided, final_ball_distance, final_opponent_distance" ]] || {
  echo "unexpected fields: $out" >&2
  exit 1
}
if err="$(/usr/bin/python3 "$reader" "$mmrl" TrialRecord no_such_field 2>&1)"; then
  echo "a missing field was not refused" >&2
  exit 1
fi
[[ "$err" == *"record TrialRecord of mmrl"*"has no field no_such_field"* ]] || {
  echo "unclear message: $err" >&2
  exit 1
}
# Every field the study scripts read through the schema is declared.
/usr/bin/python3 - "$src" "$mmrl" <<'PY'
import os, sys
src, mmrl = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "reports"))
sys.path.insert(0, os.path.join(src, "reports", "studies", "self_assignment"))
import mmrl_schema, table
mmrl_schema.require(mmrl_schema.load(mmrl), "SelfAssignmentRecord", table.SEED_FIELDS)
PY
echo "ok"
