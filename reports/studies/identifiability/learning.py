#!/usr/bin/env python3
"""The learning runs of the identifiability study: per cell (a point of one of the sweeps) the
ceiling (the grid's JSON for the same design), each gate's identification over the learning seeds
(sweep.csv) and the run report's declared contrasts (sweep_contrasts.csv), Holm-adjusted over every
(cell, contrast) of all the sweeps together, and whether the declared criterion is met; with the
results store, also the effect of decisions at state changes itself (held - every step, per cell,
paired by learning seed, Holm over those tests).
Usage: learning.py LEARNING_DIR GRID_DIR [STORE] (writes LEARNING_DIR/learning.md, learning_compact.md,
two figures, and with STORE held_vs_every.md)."""
import csv
import json
import os
import sys

SWEEPS = {  # sweep name -> (config stem of the grid's JSON names, camera, decisions' cap: 0 every step)
    "persistent-8x4": ("persistent", "8x4", 0),
    "paper-8x4": ("paper", "8x4", 0),
    "persistent-16x8": ("persistent", "16x8", 0),
    "persistent-8x4-held": ("persistent", "8x4", 30),
    "paper-8x4-held": ("paper", "8x4", 30),
    "paper-16x8": ("paper", "16x8", 0),
    "persistent-16x8-held": ("persistent", "16x8", 30),
    "paper-16x8-held": ("paper", "16x8", 30),
}


def gated_agents(learning):
    """The gated agents the sweeps evaluated, in the order the tool lists them (sweep.json's
    gated_agents, which the agent registry decides): the study names no agent itself."""
    out = []
    for sweep in SWEEPS:
        path = os.path.join(learning, sweep, "sweep.json")
        if os.path.exists(path):
            with open(path) as f:
                out += [g for g in json.load(f)["gated_agents"] if g not in out]
    return out


GATES = []  # set from the sweeps' own sweep.json in main()
CONTRASTS = ["multi-module - one-module", "multi-module - best:fixed", "oracle - best:fixed",
             "oracle - multi-module", "multi-module - shuffled-gate", "best:gate - multi-module"]


def holm(p):
    order = sorted(range(len(p)), key=lambda i: p[i])
    out, running = [1.0] * len(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        out[i] = running
    return out


def cells(learning, grid):
    rows = []
    for sweep, (config, camera, held) in SWEEPS.items():
        folder = os.path.join(learning, sweep)
        if not os.path.exists(os.path.join(folder, "sweep_contrasts.csv")):
            continue
        per_point = {}
        with open(os.path.join(folder, "sweep.csv")) as f:
            for r in csv.DictReader(f):
                cell = per_point.setdefault(int(r["point"]), {"gates": {}, "id": r["id"]})
                cell["heading"] = int(r.get("camera.heading_sectors") or 1)
                cell["speed"] = float(r["opponent.speed"])
                cell["gates"][r["agent"]] = {k: float(r[k]) if r.get(k) else None
                                             for k in ("rate", "accuracy", "accuracy_lo", "accuracy_hi",
                                                       "median_switch_latency_steps")}
        with open(os.path.join(folder, "sweep_contrasts.csv")) as f:
            for r in csv.DictReader(f):
                per_point[int(r["point"])].setdefault("contrasts", {})[f"{r['a']} - {r['b']}"] = {
                    k: float(r[k]) if r[k] else None for k in ("diff", "diff_lo", "diff_hi", "p")}
        for point, cell in sorted(per_point.items()):
            speed = "0.4" if abs(cell["speed"] - 0.4) < 1e-9 else "0.8"
            name = f"{config}_h{0 if cell['heading'] == 1 else cell['heading']}_d{held}_{camera}_v{speed}"
            with open(os.path.join(grid, name + ".json")) as f:
                ceiling = json.load(f)["ceiling"]
            cell.update(sweep=sweep, point=point, config=config, camera=camera, design=name, held=held,
                        ceiling=ceiling["filter_accuracy_within_period"]["mean"],
                        ceiling_se=ceiling["filter_accuracy_within_period"]["se"],
                        mi_s=ceiling["mutual_information_nats_per_second"])
            rows.append(cell)
    tests = [(i, c) for i, cell in enumerate(rows) for c in CONTRASTS
             if cell.get("contrasts", {}).get(c, {}).get("p") is not None]
    adjusted = holm([rows[i]["contrasts"][c]["p"] for i, c in tests])
    for (i, c), h in zip(tests, adjusted):
        rows[i]["contrasts"][c]["holm"] = h
    for cell in rows:
        present = [g for g in GATES if g in cell["gates"] and cell["gates"][g]["accuracy"] is not None]
        cell["best_gate"] = max(present, key=lambda g: cell["gates"][g]["accuracy"]) if present else None
        get = lambda c: cell.get("contrasts", {}).get(c, {})
        cell["shown"] = bool(cell["best_gate"]) and (get("oracle - best:fixed").get("diff_lo") or -1) > 0 and \
            (get("multi-module - shuffled-gate").get("diff_lo") or -1) > 0 and \
            cell["gates"][cell["best_gate"]]["accuracy"] >= 0.8
    return rows


def label(cell):
    held = ", held" if cell["held"] else ""
    return f"{cell['config']} {cell['camera']}, heading {cell['heading']}, {cell['speed']} m/s{held}"


def pct(x):
    return "-" if x is None else f"{100 * x:.1f}%"


def diff(c):
    if not c or c.get("diff") is None:
        return "-"
    return f"{100 * c['diff']:+.1f} [{100 * c['diff_lo']:+.1f}, {100 * c['diff_hi']:+.1f}] (Holm {c.get('holm', 1):.3f})"


def markdown(rows):
    n = sum(len([c for c in CONTRASTS if c in cell.get("contrasts", {})]) for cell in rows)
    md = ["# The learning runs of the identifiability study", "",
          f"Every cell below is one point of a sweep (10 learning seeds, 1000 trials per agent and seed); the "
          f"ceiling is the grid's filter accuracy within a period for the same design; gates are means over the "
          f"seeds with t 95% intervals; contrasts are percentage points, t intervals across seeds, Holm over all "
          f"{n} (cell, contrast) tests of these sweeps. Generated by learning.py from the sweeps' sweep.csv and "
          f"sweep_contrasts.csv.", "",
          "| cell | ceiling | " + " | ".join(GATES) + " | median switch latency, steps (multi / filter) "
          "| multi-module success | oracle - best:fixed | multi - shuffled | multi - one-module"
          " | best:gate - multi | mechanism shown |",
          "|---|---|" + "---|" * len(GATES) + "---|---|---|---|---|---|---|"]
    for cell in rows:
        gates = []
        for g in GATES:
            a = cell["gates"].get(g)
            gates.append("-" if not a or a["accuracy"] is None else
                         f"{pct(a['accuracy'])} [{100 * a['accuracy_lo']:.1f}, {100 * a['accuracy_hi']:.1f}]")
        get = lambda c: cell.get("contrasts", {}).get(c)
        lat = lambda g: ("-" if g not in cell["gates"] or cell["gates"][g]["median_switch_latency_steps"] in (None, -1)
                         else f"{cell['gates'][g]['median_switch_latency_steps']:.0f}")
        multi = cell["gates"].get("multi-module", {}).get("rate")
        md.append(f"| {label(cell)} | "
                  f"{pct(cell['ceiling'])} | " + " | ".join(gates) +
                  f" | {lat('multi-module')} / {lat('filter-gate')} | {pct(multi)} | {diff(get('oracle - best:fixed'))} | "
                  f"{diff(get('multi-module - shuffled-gate'))} | {diff(get('multi-module - one-module'))} | "
                  f"{diff(get('best:gate - multi-module'))} | {'yes' if cell['shown'] else 'no'} |")
    return "\n".join(md) + "\n"


def compact(rows):
    """The study file's table: the ceiling, eq. 3's gate and the best filter gate, the criterion's contrasts."""
    md = ["| cell | ceiling | multi-module (eq. 3) | filter-gate | oracle - best:fixed | multi - shuffled | "
          "multi - one-module | shown |", "|---|---|---|---|---|---|---|---|"]
    short = lambda c: "-" if not c or c.get("diff") is None else \
        f"{100 * c['diff']:+.1f} [{100 * c['diff_lo']:+.1f}, {100 * c['diff_hi']:+.1f}]{' *' if c.get('holm', 1) < 0.05 else ''}"
    for cell in rows:
        g = lambda name: pct(cell["gates"].get(name, {}).get("accuracy"))
        get = lambda c: cell.get("contrasts", {}).get(c)
        md.append(f"| {label(cell)} | "
                  f"{pct(cell['ceiling'])} | {g('multi-module')} | {g('filter-gate')} | "
                  f"{short(get('oracle - best:fixed'))} | {short(get('multi-module - shuffled-gate'))} | "
                  f"{short(get('multi-module - one-module'))} | {'yes' if cell['shown'] else 'no'} |")
    return "\n".join(md) + "\n\n(* Holm p < 0.05 over all the cells' contrasts.)\n"


def figures(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    x = [c["mi_s"] for c in rows]
    ax.errorbar(x, [c["ceiling"] for c in rows], yerr=[2 * c["ceiling_se"] for c in rows], fmt="k*", ms=10,
                label="ceiling (filter on the true laws)")
    for g, m in zip(GATES, "osD^"):
        pts = [(c["mi_s"], c["gates"][g]) for c in rows if g in c["gates"] and c["gates"][g]["accuracy"] is not None]
        if pts:
            ax.errorbar([p[0] for p in pts], [p[1]["accuracy"] for p in pts],
                        yerr=[[p[1]["accuracy"] - p[1]["accuracy_lo"] for p in pts],
                              [p[1]["accuracy_hi"] - p[1]["accuracy"] for p in pts]], fmt=m, alpha=0.75, label=g)
    ax.axhline(1 / 3, color="grey", ls=":", label="chance")
    ax.axhline(0.8, color="red", ls="--", lw=0.8, label="criterion (80%)")
    ax.set_xlabel("information per second in the ceiling (nats/s)")
    ax.set_ylabel("steps in the true behaviour's module")
    ax.set_title("identification: ceiling and learned gates, one point per cell")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "learning_identification.png"), dpi=110)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for cell in rows:
        c = cell.get("contrasts", {}).get("oracle - best:fixed")
        if not c or not cell["best_gate"]:
            continue
        a = cell["gates"][cell["best_gate"]]["accuracy"]
        ax.errorbar([a], [100 * c["diff"]], yerr=[[100 * (c["diff"] - c["diff_lo"])], [100 * (c["diff_hi"] - c["diff"])]],
                    fmt="o" if cell["config"] == "paper" else "s", color="C0" if cell["heading"] == 1 else "C3",
                    mfc="none" if cell["held"] else None)
        ax.annotate(f"{cell['config']} {cell['camera']} h{cell['heading']} {cell['speed']}{' held' if cell['held'] else ''}",
                    (a, 100 * c["diff"]),
                    fontsize=6, xytext=(4, 3), textcoords="offset points")
    ax.axhline(0, color="grey", ls=":")
    ax.set_xlabel("best gate's identification accuracy")
    ax.set_ylabel("oracle - best fixed module (points)")
    ax.set_title("does knowing the behaviour pay?\ncircles: paper's config; squares: persistent; red: heading in the "
                 "state;\nhollow: decisions at state changes",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "learning_payoff.png"), dpi=110)


def held_vs_every(rows, store):
    """Held - every step on success, per held cell and agent (multi-module, one-module): per-seed rates
    from the store, paired by learning seed with the same cell of the every-step sweeps."""
    import sqlite3
    from scipy import stats
    db = sqlite3.connect(f"file:{store}?mode=ro", uri=True)
    def rates(sweep, point, agent):
        q = ("select t.learn_seed, avg(t.success) from trials t join runs r on r.id = t.run "
             "where r.name = ? and t.point = ? and t.agent = ? group by t.learn_seed order by t.learn_seed")
        return dict(db.execute(q, (sweep, point, agent)).fetchall())
    tests = []
    for cell in rows:
        if not cell["held"]:
            continue
        twin = [c for c in rows if not c["held"] and c["config"] == cell["config"] and c["camera"] == cell["camera"]
                and c["heading"] == cell["heading"] and abs(c["speed"] - cell["speed"]) < 1e-9]
        if not twin:
            continue
        for agent in ("multi-module", "one-module"):
            h, e = rates(cell["sweep"], cell["point"], agent), rates(twin[0]["sweep"], twin[0]["point"], agent)
            seeds = sorted(set(h) & set(e))
            d = [h[k] - e[k] for k in seeds]
            n = len(d)
            mean = sum(d) / n
            sd = (sum((x - mean) ** 2 for x in d) / (n - 1)) ** 0.5
            half = stats.t.ppf(0.975, n - 1) * sd / n ** 0.5
            p = 2 * stats.t.sf(abs(mean) / (sd / n ** 0.5), n - 1) if sd > 0 else (0.0 if mean else 1.0)
            tests.append(dict(cell=label(cell), agent=agent, n=n, held=sum(h[k] for k in seeds) / n,
                              every=sum(e[k] for k in seeds) / n, diff=mean, lo=mean - half, hi=mean + half, p=p))
    for t, a in zip(tests, holm([t["p"] for t in tests])):
        t["holm"] = a
    md = ["# Decisions at state changes: held - every step", "",
          f"Success of each agent with decisions at state changes minus the same cell with decisions every step "
          f"(the heading runs' sweeps), per learning seed (paired: the same seeds draw the same trial starts), "
          f"t 95% intervals across the seeds, Holm over these {len(tests)} tests. From the store by learning.py.", "",
          "| cell | agent | seeds | held | every step | held - every step, points | Holm p |", "|---|---|---|---|---|---|---|"]
    for t in tests:
        md.append(f"| {t['cell']} | {t['agent']} | {t['n']} | {pct(t['held'])} | {pct(t['every'])} | "
                  f"{100 * t['diff']:+.1f} [{100 * t['lo']:+.1f}, {100 * t['hi']:+.1f}] | {t['holm']:.3g} |")
    return "\n".join(md) + "\n"


def main():
    learning, grid = sys.argv[1], sys.argv[2]
    GATES[:] = gated_agents(learning)
    rows = cells(learning, grid)
    if len(sys.argv) > 3:
        with open(os.path.join(learning, "held_vs_every.md"), "w") as f:
            f.write(held_vs_every(rows, sys.argv[3]))
    with open(os.path.join(learning, "learning.md"), "w") as f:
        f.write(markdown(rows))
    with open(os.path.join(learning, "learning_compact.md"), "w") as f:
        f.write(compact(rows))
    figures(rows, learning)
    print(f"{len(rows)} cells; mechanism shown in {sum(c['shown'] for c in rows)}")


if __name__ == "__main__":
    main()
