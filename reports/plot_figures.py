#!/usr/bin/python3
"""Draws a run's figures from the files mmrl wrote into its output folder.

  success_rates.png  success rate per agent with 95% Wilson intervals (from summary.json)
  fig5_paths.png     paths of robot, ball and opponent in the traced trial (the paper's Fig. 5)
  fig6_gates.png     gating signal of every module over time, true behaviour beneath (Fig. 6)

Usage: plot_figures.py OUT_DIR
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def success_rates(summary, out):
    agents = summary["agents"]
    names = [a["agent"] for a in agents]
    rates = [100 * a["rate"] for a in agents]
    lo = [100 * (a["rate"] - a["wilson95"][0]) for a in agents]
    hi = [100 * (a["wilson95"][1] - a["rate"]) for a in agents]
    fig, ax = plt.subplots(figsize=(max(6, 1.0 * len(names)), 3.8))
    ax.bar(names, rates, yerr=[lo, hi], capsize=6, color=[COLOURS[i % len(COLOURS)] for i in range(len(names))])
    ax.tick_params(axis="x", labelrotation=25)
    for i, a in enumerate(agents):
        if a.get("paper"):
            rate = 100 * a["paper"]["successes"] / a["paper"]["trials"]
            ax.plot([i - 0.4, i + 0.4], [rate] * 2, "k--", lw=1)
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 100)
    ax.set_title(f"{summary['trials_per_agent']} trials per agent (dashed: the paper)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "success_rates.png"), dpi=120)
    plt.close(fig)


def paths(summary, rows, out):
    w, l = summary["field"]["width"], summary["field"]["length"]
    fig, ax = plt.subplots(figsize=(4.5, 5.5))
    ax.add_patch(Rectangle((0, 0), w, l, fill=False, lw=2))
    for key, label, colour in (("robot", "robot", "tab:blue"), ("ball", "ball", "tab:orange"), ("opp", "opponent", "tab:red")):
        xs = [float(r[f"{key}_x"]) for r in rows]
        ys = [float(r[f"{key}_y"]) for r in rows]
        ax.plot(xs, ys, "-", color=colour, label=label)
        ax.plot(xs[0], ys[0], "o", color=colour)
        ax.plot(xs[-1], ys[-1], "s", color=colour)
    # letters along the robot's path, as the paper's sequence indexes
    n = len(rows)
    for k, i in enumerate(range(0, n, max(1, n // 6))):
        ax.annotate(chr(ord("a") + k), (float(rows[i]["robot_x"]), float(rows[i]["robot_y"])), fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlim(-0.1, w + 0.1)
    ax.set_ylim(-0.1, l + 0.1)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"one successful {summary['figure_agent']} trial (o start, s end)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_paths.png"), dpi=120)
    plt.close(fig)


def gates(summary, rows, out):
    modules = summary["modules"]
    module_of = summary["module_of_behaviour"]
    t = [int(r["step"]) * summary["control_period"] for r in rows]
    fig, (ax, strip) = plt.subplots(2, 1, figsize=(7, 4), sharex=True, gridspec_kw={"height_ratios": [4, 1]})
    for m, name in enumerate(modules):
        ax.plot(t, [float(r[f"gate_{name}"]) for r in rows], color=COLOURS[m % len(COLOURS)], label=f"module '{name}'")
    ax.set_ylabel("gating signal g (normalised)")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(fontsize=8, loc="upper right")
    true_b = [module_of[int(r["behaviour"])] for r in rows]  # the module of the true behaviour
    used = [int(r["module"]) for r in rows]
    strip.scatter(t, [1] * len(t), c=[COLOURS[b % len(COLOURS)] for b in true_b], marker="|", s=200)
    strip.scatter(t, [0] * len(t), c=[COLOURS[b % len(COLOURS)] for b in used], marker="|", s=200)
    strip.set_yticks([0, 1], ["module used", "true behaviour's module"])
    strip.set_ylim(-0.6, 1.6)
    strip.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6_gates.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    success_rates(summary, out)
    rows = read_trace(os.path.join(out, "figure_trace.csv"))
    if rows:
        paths(summary, rows, out)
        gates(summary, rows, out)


if __name__ == "__main__":
    main()
