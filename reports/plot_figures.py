#!/usr/bin/python3
"""Draws a run's figures from the files mmrl wrote into its output folder.

  success_rates.png  success rate per agent: mean over learning seeds, t interval, each seed a dot
  contrasts.png      per-seed differences of every declared contrast, with the t interval
  latency_survival.png  share of switches not yet identified, by steps since the switch (survival.csv)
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

COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray",
           "tab:olive", "tab:cyan"]


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def success_rates(summary, out):
    agents = summary["agents"]
    names = [a["agent"] for a in agents]
    rates = [100 * a["rate"] for a in agents]
    fig, ax = plt.subplots(figsize=(max(6, 0.95 * len(names)), 3.8))
    ax.bar(names, rates, color=[COLOURS[i % len(COLOURS)] for i in range(len(names))], alpha=0.55)
    for i, a in enumerate(agents):
        if a.get("seed_ci95"):
            lo, hi = (100 * v for v in a["seed_ci95"])
            ax.errorbar([i], [100 * a["rate"]], yerr=[[100 * a["rate"] - lo], [hi - 100 * a["rate"]]], color="k", capsize=6)
        seeds = a.get("seed_rates", [])
        ax.plot([i + 0.18 * ((k % 5) - 2) / 2 for k in range(len(seeds))], [100 * v for v in seeds], "k.", ms=4)
        if a.get("paper"):
            rate = 100 * a["paper"]["successes"] / a["paper"]["trials"]
            ax.plot([i - 0.4, i + 0.4], [rate] * 2, "k--", lw=1)
    ax.tick_params(axis="x", labelrotation=25)
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 100)
    ax.set_title(f"{summary['learn_seeds']} learning seed(s) x {summary['trials_per_agent']} trials "
                 "(dots: seeds; bars: t interval; dashed: the paper)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "success_rates.png"), dpi=120)
    plt.close(fig)


def contrasts(summary, out):
    cs = summary.get("contrasts", [])
    if not cs:
        return
    fig, ax = plt.subplots(figsize=(7, 0.55 * len(cs) + 1.2))
    for i, c in enumerate(cs):
        y = len(cs) - 1 - i
        d = [100 * v for v in c["differences"]]
        ax.plot(d, [y] * len(d), "o", color="tab:gray", ms=4)
        if c.get("ci95"):
            lo, hi = (100 * v for v in c["ci95"])
            ax.plot([lo, hi], [y, y], "-", color="k", lw=2)
        ax.plot([100 * c["mean_difference"]], [y], "D", color="k", ms=6)
    ax.axvline(0, color="tab:red", lw=1)
    ax.set_yticks(range(len(cs)), [f"{c['a']} - {c['b']}" for c in reversed(cs)], fontsize=8)
    ax.set_xlabel("difference in success rate (points); dots: learning seeds")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "contrasts.png"), dpi=120)
    plt.close(fig)


def latency(out):
    path = os.path.join(out, "survival.csv")
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    curves = {}
    for r in rows:
        curves.setdefault(r["agent"], []).append((int(r["steps"]), float(r["survival"])))
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    for i, (name, pts) in enumerate(curves.items()):
        xs, ys = zip(*pts)
        ax.step(xs, ys, where="post", label=name, color=COLOURS[i % len(COLOURS)])
    ax.set_xlabel("control steps since the true behaviour switched")
    ax.set_ylabel("share not yet identified")
    ax.set_xlim(0, 90)
    ax.set_ylim(0, 1.02)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "latency_survival.png"), dpi=120)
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
    contrasts(summary, out)
    latency(out)
    rows = read_trace(os.path.join(out, "figure_trace.csv"))
    if rows:
        paths(summary, rows, out)
        gates(summary, rows, out)


if __name__ == "__main__":
    main()
