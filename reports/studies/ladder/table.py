#!/usr/bin/python3
"""The ladder study's table: for every design of DESIGNS (run by run.sh into OUT/<name>/), each
rung's filter accuracy (standard error; * not settled) and its gain over the heading rung.

Usage: table.py DESIGNS OUT  (prints Markdown)
"""
import json
import os
import sys


def main(designs, out):
    names = []
    with open(designs) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                names.append(line.split()[0])
    ladders = {}
    for n in names:
        path = os.path.join(out, n, "ladder.json")
        if os.path.exists(path):
            with open(path) as f:
                ladders[n] = json.load(f)
    if not ladders:
        raise SystemExit(f"{out}: no ladder.json of any design in {designs}")
    first = next(iter(ladders.values()))
    rungs = [r["name"] for r in first["rungs"]]
    print("| rung | " + " | ".join(ladders) + " |")
    print("|---|" + "---|" * len(ladders))
    for i, rung in enumerate(rungs):
        cells = []
        for lad in ladders.values():
            r = lad["rungs"][i]
            heading = next(x for x in lad["rungs"] if x["context"] == ["heading"])
            acc = r["ceiling"]["filter_accuracy_within_period"]
            gain = acc["mean"] - heading["ceiling"]["filter_accuracy_within_period"]["mean"]
            mark = "" if acc["settled"] else "*"
            cells.append(f"{acc['mean']:.3f} ({acc['se']:.3f}){mark}, {gain:+.3f}")
        print(f"| {rung} | " + " | ".join(cells) + " |")
    print()
    print("Each cell: the Bayes filter's accuracy within a period (one standard error; * not settled), then "
          "its gain over the heading rung. Revisions: " +
          ", ".join(f"{n} {lad['revision']}" for n, lad in ladders.items()) + ".")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    main(sys.argv[1], sys.argv[2])
