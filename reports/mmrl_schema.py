"""The result records' schema, as the tool itself declares it (`mmrl schema`): field names, types
and units for scripts that read summary.json, the CSVs or the store, so that none keeps a field
list of its own. A field a script needs that the tool no longer declares stops it with the
record and the field named, before it reads anything.

    import mmrl_schema
    schema = mmrl_schema.load("build/release/mmrl")
    mmrl_schema.require(schema, "SelfAssignmentRecord", ["truth_gain"])
    units = mmrl_schema.units(schema, "TrialRecord")

Usage as a check: mmrl_schema.py MMRL RECORD [FIELD ...]: prints the record's fields, exits 1
naming any FIELD it lacks.
"""
import json
import subprocess
import sys


def load(mmrl):
    """The schema `mmrl schema` prints (the binary at path `mmrl`; its arguments never pass a shell)."""
    try:
        out = subprocess.run([mmrl, "schema"], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"mmrl_schema: cannot run '{mmrl} schema' ({e}); build the tool first (./scripts/test.sh)")
    return json.loads(out)


def record(schema, name):
    """The declared fields of record `name`, in order (each a dict: name, type, unit, doc, column, csv)."""
    records = schema["records"]
    if name not in records:
        sys.exit(f"mmrl_schema: mmrl {schema['mmrl']} declares no record '{name}' (it has {', '.join(records)})")
    return records[name]["fields"]


def fields(schema, name):
    """The field names of record `name`, in order."""
    return [f["name"] for f in record(schema, name)]


def units(schema, name):
    """{field: unit} of record `name`."""
    return {f["name"]: f["unit"] for f in record(schema, name)}


def require(schema, name, needed):
    """Stops naming the record and the fields when `name` lacks any of `needed`; returns the fields."""
    have = fields(schema, name)
    missing = [n for n in needed if n not in have]
    if missing:
        sys.exit(f"mmrl_schema: record {name} of mmrl {schema['mmrl']} has no field {', '.join(missing)} "
                 f"(it has {', '.join(have)})")
    return have


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    schema = load(sys.argv[1])
    have = require(schema, sys.argv[2], sys.argv[3:])
    print(f"{sys.argv[2]}: {', '.join(have)}")


if __name__ == "__main__":
    main()
