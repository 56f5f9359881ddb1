#!/usr/bin/env python3
"""The ceiling map: one row and one point per design of a designs file, from the JSON that
`mmrl identifiability --json` wrote for it. Usage: map.py DESIGNS OUT (writes OUT/<designs name>.md
and OUT/<designs name>.png)."""
import json
import math
import os
import sys


def row(name, d):
    c, names = d["ceiling"], d["behaviours"]
    kl = c["kl_nats_per_step"]
    pairs = [(i, j) for i in range(len(names)) for j in range(len(names)) if i != j]
    worst = max(pairs, key=lambda p: kl[p[0]][p[1]]["mean"])
    lr = (names.index("left"), names.index("right")) if "left" in names and "right" in names else None
    ages = c["filter_accuracy_by_steps_since_redraw"]
    learned = d.get("learned")
    return {
        "name": name,
        "fit": c["fit_steps"], "test": c["test_steps"],
        "period": d["period_steps"], "dt": d["control_period_s"],
        "kl_max": kl[worst[0]][worst[1]], "kl_max_pair": f"{names[worst[0]]}‖{names[worst[1]]}",
        "kl_lr": kl[lr[0]][lr[1]] if lr else None,
        "mi": c["mutual_information_nats_per_step"], "mi_s": c["mutual_information_nats_per_second"],
        "acc": c["filter_accuracy_within_period"], "acc_end": ages[-1],
        "learned_acc": learned["filter_accuracy_within_period"] if learned else None,
        "change": c["cell_change_rate_per_step"], "seconds": d["seconds"],
        "settled": c.get("settled"), "frames": c.get("control_steps_per_step", 1.0),
        "info_end": c.get("information_nats_at_period_end"),
        "policy": d.get("ceiling_on_policy"), "gate": d.get("gate_on_policy"),
    }


def settled(e):
    """The two extrapolations (from the fit groups, from the halves) agree within 2 standard errors."""
    if e.get("check") is None or e.get("mean") is None or e.get("se") is None:
        return False
    return abs(e["mean"] - e["check"]) <= 2 * e["se"]


def pm(e, digits=4, star=True):
    """mean ± se, starred when a ceiling's figure has not settled (see docs/identifiability.md); a
    fixed model's figures (the learned laws, the gate) have no fit to settle."""
    return f"{e['mean']:.{digits}f} ± {e['se']:.{digits}f}{'' if settled(e) or not star else '*'}"


def main():
    designs, out = sys.argv[1], sys.argv[2]
    stem = os.path.splitext(os.path.basename(designs))[0]
    rows = []
    with open(designs) as f:
        for line in f:
            parts = line.split()
            if not parts or parts[0].startswith("#"):
                continue
            path = os.path.join(out, parts[0] + ".json")
            if os.path.exists(path):
                with open(path) as j:
                    rows.append((row(parts[0], json.load(j)), " ".join(parts[1:])))
    lines = [
        "| design | settings | fit / test steps | steps per period | largest KL per step (nats) | KL left‖right | "
        "MI per step (nats) | MI per second | filter accuracy in a period | at the period's end | information by the period's end (nats of 1.10) | "
        "learned seed 0's filter | under the learned policy: ceiling's filter / gate | opponent cell changes per step | control steps per step | settled | seconds |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r, settings in rows:
        lines.append(
            f"| {r['name']} | `{settings}` | {r['fit'] / 1e6:.1f} M / {r['test'] / 1e6:.2f} M | {r['period']} | "
            f"{pm(r['kl_max'], 5)} ({r['kl_max_pair']}) | {pm(r['kl_lr'], 5) if r['kl_lr'] else '-'} | {pm(r['mi'], 5)} | "
            f"{r['mi_s']:.4f} | {pm(r['acc'], 3)} | {r['acc_end']['mean']:.3f} | {pm(r['info_end'], 3) if r['info_end'] else '-'} | "
            f"{pm(r['learned_acc'], 3, False) if r['learned_acc'] else '-'} | "
            f"{(pm(r['policy']['filter_accuracy_within_period'], 3) + ' / ' + pm(r['gate'], 3, False)) if r['policy'] else '-'} | "
            f"{' / '.join(f'{v:.3f}' for v in r['change'])} | "
            f"{r['frames']:.2f} | {'-' if r['settled'] is None else ('yes' if r['settled'] else '**no**')} | {r['seconds']:.0f} |")
    lines.append("")
    lines.append("\\* not settled: the extrapolations to infinite fit data from the 16 fit groups and from their halves "
                 "differ by more than 2 standard errors (the figure's bias does not shrink as 1/N yet at this budget). "
                 "Figures are extrapolated to infinite fit data; ± is one standard error (test and fit noise). "
                 "Seconds were measured with other work on the machine.")
    with open(os.path.join(out, stem + ".md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:  # the table is the result; the figure is a view of it
        print(f"no figure: {e}", file=sys.stderr)
        return
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw={"width_ratios": [1, 1.2]})
    # (a) accuracy against information per second, one point per design
    for r, _ in rows:
        colour = "C2" if "_h8_" in r["name"] or "heading" in r["name"] else "C0"
        ax.errorbar(r["mi_s"], r["acc"]["mean"], yerr=2 * r["acc"]["se"], fmt="o", color=colour,
                    mfc=colour if settled(r["acc"]) else "none")
        if r["learned_acc"]:
            ax.errorbar(r["mi_s"], r["learned_acc"]["mean"], yerr=2 * r["learned_acc"]["se"], fmt="s", color="C1", mfc="none")
        if r["gate"]:
            ax.errorbar(r["mi_s"], r["gate"]["mean"], yerr=2 * r["gate"]["se"], fmt="^", color="C3", mfc="none")
    ax.axhline(1 / 3, color="grey", ls=":", lw=1)
    ax.axhline(0.8, color="C3", ls="--", lw=1)
    ax.set_xscale("symlog", linthresh=1e-3)
    ax.set_xlabel("mutual information per second (nats/s; symlog)")
    ax.set_ylabel("identification accuracy within a period")
    ax.set_title("circles: filter on the true laws (green: heading in the state; hollow: not settled)\n"
                 "squares: learning seed 0's laws; triangles: its gate on its own trials", fontsize=8)
    # (b) every design's ceiling, sorted, against chance and the mechanism's 80%
    order = sorted(rows, key=lambda t: t[0]["acc"]["mean"])
    ys = range(len(order))
    for y, (r, _) in zip(ys, order):
        colour = "C2" if "_h8_" in r["name"] or "heading" in r["name"] else "C0"
        bx.errorbar(r["acc"]["mean"], y, xerr=2 * r["acc"]["se"], fmt="o", color=colour,
                    mfc=colour if settled(r["acc"]) else "none")
        bx.plot(r["acc_end"]["mean"], y, "|", color=colour, ms=8)
    bx.set_yticks(list(ys))
    bx.set_yticklabels([r["name"] for r, _ in order], fontsize=7)
    bx.axvline(1 / 3, color="grey", ls=":", lw=1)
    bx.axvline(0.8, color="C3", ls="--", lw=1)
    bx.set_xlim(0.3, 1.0)
    bx.set_xlabel("ceiling: filter accuracy within a period (| at the period's end); dashed: the 80% criterion")
    fig.suptitle("Identifiability ceiling per observation design (bars: 2 standard errors)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, stem + ".png"), dpi=110)


if __name__ == "__main__":
    main()
