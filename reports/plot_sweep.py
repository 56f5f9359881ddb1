#!/usr/bin/python3
"""Draws a sweep's figures from sweep.csv and sweep.json in its report folder, and saves the data
behind each figure as a CSV of the same name.

  heatmap_success_<agent>.png   success over the first two swept keys; in each cell the rate, and a
                                mark per baseline it beats after Holm (p < 0.05): 1 one-module,
                                O oracle, F best fixed module (a lower-case letter: worse); a cell
                                run with an adaptive budget gets only E (e: worse) when e-BH
                                decides it against its adaptive baseline at 0.05, since t tests
                                on stopped seeds are not valid
  heatmap_accuracy_<agent>.png  identification accuracy (share of steps in the true module)
  lines_<agent>.png             success against the first swept key, one line per value of the
                                second, with the 95% interval across learning seeds as a band

Usage: plot_sweep.py OUT_DIR
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKS = {"one-module": "1", "oracle": "O", "best:fixed": "F"}


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def ordered(values):
    """Distinct values in numeric order when they are numbers, else in first-seen order."""
    seen = list(dict.fromkeys(values))
    if all(number(v) is not None for v in seen):
        return sorted(seen, key=number)
    return seen


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def grid(rows, xkey, ykey, value):
    xs = ordered([r[xkey] for r in rows])
    ys = ordered([r[ykey] for r in rows]) if ykey else [""]
    z = [[None for _ in xs] for _ in ys]
    cells = {}
    for r in rows:
        i = ys.index(r[ykey]) if ykey else 0
        j = xs.index(r[xkey])
        z[i][j] = number(r[value])
        cells[(i, j)] = r
    return xs, ys, z, cells


def heatmap(out, agent, rows, axes, value, title, name, baselines):
    xkey, ykey = axes[0], (axes[1] if len(axes) > 1 else None)
    xs, ys, z, cells = grid(rows, xkey, ykey, value)
    fig, ax = plt.subplots(figsize=(1.0 * len(xs) + 2.5, 0.7 * len(ys) + 1.8))
    data = [[(v if v is not None else float("nan")) * 100 for v in row] for row in z]
    im = ax.imshow(data, origin="lower", cmap="viridis", aspect="auto", vmin=0, vmax=100)
    for (i, j), r in cells.items():
        marks = ""
        adaptive = r.get("adaptive_baseline", "")
        for b in ([] if adaptive else baselines):
            p = number(r.get(f"{b}_holm_p", ""))
            d = number(r.get(f"{b}_diff", ""))
            if p is not None and d is not None and p < 0.05:
                marks += MARKS.get(b, "?") if d > 0 else MARKS.get(b, "?").lower()
        if adaptive and baselines:
            level, d = number(r.get("adaptive_ebh", "")), number(r.get(f"{adaptive}_diff", ""))
            if level is not None and d is not None and level <= 0.05:
                marks += "E" if d > 0 else "e"
        v = z[i][j]
        label = ("-" if v is None else f"{100 * v:.0f}") + (f"\n{marks}" if marks else "")
        ax.text(j, i, label, ha="center", va="center", color="white", fontsize=8)
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(xkey)
    if ykey:
        ax.set_ylabel(ykey)
    ax.set_title(f"{title} of {agent} (%)", fontsize=9)
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{name}_{agent}.png"), dpi=110)
    plt.close(fig)
    write_csv(os.path.join(out, f"{name}_{agent}.csv"), [ykey or "row", xkey, value],
              [[ys[i], xs[j], "" if z[i][j] is None else z[i][j]] for i in range(len(ys)) for j in range(len(xs))])


def lines(out, agent, rows, axes):
    xkey, ykey = axes[0], (axes[1] if len(axes) > 1 else None)
    groups = ordered([r[ykey] for r in rows]) if ykey else [""]
    fig, ax = plt.subplots(figsize=(6.5, 4))
    data = []
    for g in groups:
        pts = [r for r in rows if (not ykey or r[ykey] == g)]
        pts.sort(key=lambda r: (number(r[xkey]) is None, number(r[xkey]) or 0, r[xkey]))
        xs = list(range(len(pts))) if any(number(r[xkey]) is None for r in pts) else [number(r[xkey]) for r in pts]
        y = [100 * (number(r["rate"]) or 0) for r in pts]
        lo = [100 * (number(r["rate_lo"]) if number(r["rate_lo"]) is not None else number(r["rate"]) or 0) for r in pts]
        hi = [100 * (number(r["rate_hi"]) if number(r["rate_hi"]) is not None else number(r["rate"]) or 0) for r in pts]
        line = ax.plot(xs, y, "o-", label=f"{ykey}={g}" if ykey else agent)[0]
        ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.15)
        data += [[g, r[xkey], a, b, c] for r, a, b, c in zip(pts, y, lo, hi)]
    ax.set_xlabel(xkey)
    ax.set_ylabel(f"success of {agent} (%)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"lines_{agent}.png"), dpi=110)
    plt.close(fig)
    write_csv(os.path.join(out, f"lines_{agent}.csv"), [ykey or "group", xkey, "rate_pct", "lo_pct", "hi_pct"], data)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    with open(os.path.join(out, "sweep.json")) as f:
        meta = json.load(f)
    with open(os.path.join(out, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    axes = meta["axes"] or ["point"]
    # Beyond two axes, the figures show the points where the other axes are at their first value.
    for extra in axes[2:]:
        first = ordered([r[extra] for r in rows])[0]
        rows = [r for r in rows if r[extra] == first]
    baselines = [k[: -len("_holm_p")] for k in (rows[0].keys() if rows else []) if k.endswith("_holm_p")]
    for agent in meta["gated_agents"]:
        mine = [r for r in rows if r["agent"] == agent]
        if not mine:
            continue
        heatmap(out, agent, mine, axes, "rate", "success", "heatmap_success", baselines)
        heatmap(out, agent, mine, axes, "accuracy", "identification accuracy", "heatmap_accuracy", [])
        lines(out, agent, mine, axes)


if __name__ == "__main__":
    main()
