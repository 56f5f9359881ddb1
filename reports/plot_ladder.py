#!/usr/bin/python3
"""Draws the information ladder's figure from ladder.csv in OUT_DIR (written by `mmrl ladder`).

  ladder.png  the Bayes filter's accuracy per rung, on all steps and on the steps the opponent
              was not pinned, with 2 standard errors; chance, the heading rung and the heading
              rung + 0.05 (the gain that makes a rung a learning design) as lines; the
              reference rung (the simulator's truth) hatched; a rung not settled marked *

Usage: plot_ladder.py OUT_DIR
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    with open(os.path.join(out, "ladder.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "ladder.json")) as f:
        meta = json.load(f)
    if not rows:
        raise SystemExit("ladder.csv has no rungs")
    chance = 1.0 / len(meta["behaviours"])
    names = [r["rung"] + ("" if r["settled"] == "1" else " *") for r in rows]
    acc = [float(r["accuracy"]) for r in rows]
    acc_se = [2 * float(r["accuracy_se"]) for r in rows]
    unp = [float(r["accuracy_unpinned"]) for r in rows]
    unp_se = [2 * float(r["accuracy_unpinned_se"]) for r in rows]
    heading = next((float(r["accuracy"]) for r in rows if r["context"] == "heading"), None)
    x = range(len(rows))
    fig, ax = plt.subplots(figsize=(9, 4.8))
    w = 0.38
    for i, r in enumerate(rows):
        hatch = "//" if r["reference"] == "1" else None
        ax.bar(i - w / 2, acc[i], w, yerr=acc_se[i], color="tab:blue", hatch=hatch, capsize=3,
               label="all steps" if i == 0 else None)
        ax.bar(i + w / 2, unp[i], w, yerr=unp_se[i], color="tab:orange", hatch=hatch, capsize=3,
               label="opponent not pinned" if i == 0 else None)
    ax.axhline(chance, color="grey", linestyle=":", label=f"chance {chance:.3f}")
    if heading is not None:
        ax.axhline(heading, color="tab:blue", linestyle="--", linewidth=0.8, label="heading rung")
        ax.axhline(heading + 0.05, color="tab:green", linestyle="--", linewidth=0.8,
                   label="heading + 0.05 (a learning design)")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, rotation=25, ha="right", fontsize=8)
    ax.set_ylabel("filter accuracy within a period")
    ax.set_ylim(0, 1)
    ax.set_title(f"Information ladder: {meta['config']} {meta['overrides'] if meta['overrides'] != 'none' else ''}"
                 f" (revision {meta['revision']})", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ladder.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    main(sys.argv[1])
