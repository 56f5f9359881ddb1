#!/usr/bin/python3
"""The learning designs' table: for every cell of CELLS (run by run.sh into OUT/<name>/), issue 14's
mechanism criterion: oracle - best fixed and multi-module - shuffled gate, both with their 95%
interval above 0, and a gate identifying >= 80% of steps (the best gate's accuracy is shown; only
eq. 3's gate has a shuffled control in these configs, so the shuffled contrast is eq. 3's).

Usage: table.py CELLS OUT  (prints Markdown)
"""
import json
import os
import sys


def contrast(summary, a, b):
    for c in summary["contrasts"]:
        if c["a"] == a and c["b"] == b:
            return c
    return None


def fmt(c):
    if c is None:
        return "-"
    lo, hi = c["ci95"]
    return f"{100 * c['mean_difference']:+.1f} [{100 * lo:+.1f}, {100 * hi:+.1f}]"


def main(cells, out):
    names = []
    with open(cells) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                names.append(line.split()[0])
    print("| cell | oracle - best fixed | multi-module - shuffled gate | multi-module - one-module | "
          "best gate accuracy | criterion met | revision |")
    print("|---|---|---|---|---|---|---|")
    for n in names:
        path = os.path.join(out, n, "summary.json")
        if not os.path.exists(path):
            print(f"| {n} | not run | | | | | |")
            continue
        with open(path) as f:
            s = json.load(f)
        oracle = contrast(s, "oracle", "best:fixed")
        shuffled = contrast(s, "multi-module", "shuffled-gate")
        modules = contrast(s, "multi-module", "one-module")
        gates = [d for d in s["diagnostics"] if d["agent"] != "oracle"]
        if not gates:
            print(f"| {n} | {fmt(oracle)} | {fmt(shuffled)} | {fmt(modules)} | no gated agent | no | {s['revision']} |")
            continue
        best = max(gates, key=lambda d: d["accuracy"])
        met = (oracle is not None and oracle["ci95"][0] > 0 and shuffled is not None and shuffled["ci95"][0] > 0
               and best["accuracy"] >= 0.8)
        print(f"| {n} | {fmt(oracle)} | {fmt(shuffled)} | {fmt(modules)} | "
              f"{100 * best['accuracy']:.1f}% ({best['agent']}) | {'yes' if met else 'no'} | {s['revision']} |")
    print()
    print("Differences in success-rate points, mean over learning seeds with the 95% t interval across "
          "them; the gate accuracy is the share of control steps in the true behaviour's module.")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    main(sys.argv[1], sys.argv[2])
