"""The self-assignment study's table from each cell's summary.json (run.sh writes them).

Usage: table.py CELLS OUT > OUT/table.md (MMRL: the tool whose schema it checks, default build/release/mmrl). Per cell: modules created (mean over learning seeds,
seeds with the true number), purity and ARI (means), the success of multi-module, self-assignment
and one-module, and the declared contrasts with t intervals across seeds and the run's Holm p. The
issue's goals are checked where they apply: where multi-module - one-module is above 0, is
self-assignment - multi-module above -2 points; and is self-assignment - one-module never below 0.
"""
import json
import os
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "reports"))
import mmrl_schema  # noqa: E402  (the record fields, as the tool declares them)

# What this table reads of each learning seed's SelfAssignmentRecord (summary.json self_assignment.seeds).
SEED_FIELDS = ["truth_gain", "truth_evidence_gain", "truth_heldout_gain", "truth_heldout_labelled_gain",
               "heldout_transitions", "score_by_modules", "modules", "criterion"]


def pts(v):
    return f"{100 * v:+.1f}"


def contrast(summary, a, b):
    for c in summary["contrasts"]:
        if c["a"] == a and c["b"] == b:
            return c
    return None


def cell(c):
    if c is None:
        return "-"
    lo, hi = c["ci95"] if c["ci95"] else (c["mean_difference"], c["mean_difference"])
    return f"{pts(c['mean_difference'])} [{pts(lo)}, {pts(hi)}] (Holm {c['holm_p']:.2g})"


def main():
    cells, out = sys.argv[1], sys.argv[2]
    schema = mmrl_schema.load(os.environ.get("MMRL", os.path.join(ROOT, "build", "release", "mmrl")))
    mmrl_schema.require(schema, "SelfAssignmentRecord", SEED_FIELDS)
    print("| cell | behaviours | modules (seeds with the true number) | purity | ARI | "
          "true labels' held-out gain, nats: paths summed; labels known; min to max over seeds | "
          "the kept modules' held-out gain, nats, min to max | "
          "true labels' posterior gain: score (evidence alone), nats, min to max over seeds | "
          "multi-module | self-assignment | one-module | multi - one | self - multi | self - one | self - best:fixed | goals |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for line in open(cells):
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        name = words[0]
        path = os.path.join(out, name, "summary.json")
        if not os.path.exists(path):
            print(f"| {name} | not run | | | | | | | | | | | | | | |")
            continue
        s = json.load(open(path))
        sa = s["self_assignment"]
        rate = {a["agent"]: a["rate"] for a in s["agents"]}
        mo, sm, so = contrast(s, "multi-module", "one-module"), contrast(s, "self-assignment", "multi-module"), \
            contrast(s, "self-assignment", "one-module")
        goals = []
        if mo and mo["ci95"] and mo["ci95"][0] > 0:
            goals.append("within 2 of multi: " + ("yes" if sm["ci95"][0] > -0.02 else "NO"))
        if so and so["ci95"]:
            goals.append("not below one-module: " + ("yes" if so["ci95"][1] >= 0 else "NO"))
        seeds = sa["seeds"]
        gains, evidence, held, known = ([seed.get(f, 0.0) for seed in seeds] for f in SEED_FIELDS[:4])
        heldout = seeds and seeds[0].get("criterion") == "heldout"
        span = lambda v: f"{min(v):+.0f} to {max(v):+.0f}"  # noqa: E731
        kept = [seed["score_by_modules"][seed["modules"] - 1] - seed["score_by_modules"][0] for seed in seeds]
        held_cell = f"{span(held)}; {span(known)}" if heldout else "-"
        print(f"| {name} | {sa['behaviours']} | {sa['modules_mean']:.1f} ({sa['seeds_right_count']} of {len(sa['modules'])}) | "
              f"{sa['purity']:.3f} | {sa['ari']:.3f} | {held_cell} | {span(kept) if heldout else '-'} | "
              f"{span(gains)} ({span(evidence)}) | "
              f"{100 * rate.get('multi-module', float('nan')):.1f}% | "
              f"{100 * rate['self-assignment']:.1f}% | {100 * rate.get('one-module', float('nan')):.1f}% | {cell(mo)} | "
              f"{cell(sm)} | {cell(so)} | {cell(contrast(s, 'self-assignment', 'best:fixed'))} | {'; '.join(goals)} |")
    revisions = set()
    for line in open(cells):
        words = line.split()
        if words and not words[0].startswith("#") and os.path.exists(os.path.join(out, words[0], "summary.json")):
            revisions.add(json.load(open(os.path.join(out, words[0], "summary.json")))["revision"])
    print(f"\nRevision(s): {', '.join(sorted(revisions))}. Intervals: Student t across the 10 learning seeds; Holm within "
          "each run's declared contrasts.")


if __name__ == "__main__":
    main()
