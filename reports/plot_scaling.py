"""scaling.png from scaling.csv (mmrl scaling): predicted parallel efficiency and wall time against
MPI ranks, with measured walls where given. Usage: plot_scaling.py DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(folder):
    with open(os.path.join(folder, "scaling.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    ranks = [int(r["ranks"]) for r in rows]
    eff = [100 * float(r["efficiency"]) for r in rows]
    wall = [float(r["predicted_wall_s"]) for r in rows]
    busy = [100 * float(r["server_busy"]) for r in rows]
    measured = {int(r["ranks"]): float(r["measured_wall_s"]) for r in rows if r["measured_wall_s"]}
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(ranks, eff, "o-", label="predicted efficiency")
    a.plot(ranks, busy, "s--", color="grey", label="rank 0 server busy")
    if 1 in measured:
        m = sorted(measured)
        a.plot(m, [100 * measured[1] / (r * measured[r]) for r in m], "x", color="red", markersize=10, mew=2,
               label="measured efficiency")
    a.set_xscale("log", base=2)
    a.set_xlabel("MPI ranks")
    a.set_ylabel("%")
    a.set_ylim(0, 105)
    a.set_title("efficiency = wall(1) / (ranks x wall)")
    a.legend(fontsize=8)
    b.plot(ranks, wall, "o-", label="predicted")
    b.plot(ranks, [float(r["critical_path_s"]) for r in rows], ":", color="black", label="critical path")
    b.plot(ranks, [float(r["work_bound_s"]) for r in rows], "--", color="green", label="work / ranks")
    if measured:
        b.plot(sorted(measured), [measured[r] for r in sorted(measured)], "x", color="red", markersize=10, mew=2,
               label="measured")
    b.set_xscale("log", base=2)
    b.set_yscale("log")
    b.set_xlabel("MPI ranks")
    b.set_ylabel("wall s")
    b.set_title("wall time")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "scaling.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
