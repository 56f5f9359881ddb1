#!/usr/bin/python3
"""The planner benchmark: every method x form x size, timed side by side in one run.

Generates the benchmark MDPs once (bench/planner/gen_mdp.py; sizes small nb = no = 41, k = 5;
medium 121, k = 7; large 241, k = 9; 9 actions) and exports a learned module of the paper's
experiment (learned-left: `mmrl export-mdp configs/paper.yaml --module left --joint`, 34 x 34
cells, solved at gamma 0.99 as the engine plans it), measures the machine's limits in the same
run (mmrl_machine_limits: a STREAM-style read, the multiply-add rate), solves each MDP with
`mmrl plan --json` (gamma 0.95, tolerance 1e-6) and times scipy's factored sweep
(Pb_a @ W @ Po_a.T) on the same files as an outside reference. With --aitoolbox BIN, also
AI-Toolbox's sparse value iteration (bench/planner/aitoolbox_vi.cpp) on the explicit files, its
V compared with ours. Writes planner.json (every measurement), planner.md, planner.html and
time_to_bound.png into OUT.

Usage: planner_report.py --mmrl BIN --limits BIN --mdp-root DIR --out OUT [--sizes ...] [--aitoolbox BIN]
Every program is started from an argument list (no shell).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import scipy.io  # noqa: E402

SIZES = {"small": (41, 5), "medium": (121, 7), "large": (241, 9)}
LEARNED = {"learned-left": ("configs/paper.yaml", "left")}  # exported modules: (config, module)
GAMMA, LEARNED_GAMMA, TOL = 0.95, 0.99, 1e-6
# Policy iteration factorises I - gamma P_pi by sparse LU at every improvement; on the large
# model one LU alone runs for many minutes (fill-in), so it is measured on small and medium only.
PI_SIZES = {"small", "medium"}


def run_json(argv):
    out = subprocess.run(argv, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def generate(root, name, here, mmrl):
    folder = os.path.join(root, name)
    if name in LEARNED:  # exported anew every run (a few seconds): it follows the config and the code
        config, module = LEARNED[name]
        subprocess.run([mmrl, "export-mdp", os.path.join(here, "..", config), "--module", module, "--joint",
                        "-o", folder], check=True, capture_output=True)
        return folder
    if os.path.exists(os.path.join(folder, "meta.json")):  # generated once: gen_mdp.py is deterministic
        return folder
    nb, k = SIZES[name]
    gen = os.path.join(here, "..", "bench", "planner", "gen_mdp.py")
    subprocess.run([sys.executable, gen, "--nb", str(nb), "--no", str(nb), "--kb", str(k), "--ko", str(k),
                    "--out", folder], check=True, capture_output=True)
    return folder


def max_abs_diff(path_a, path_b):
    return float(np.max(np.abs(np.fromfile(path_a) - np.fromfile(path_b))))


def scipy_factored_ms_per_sweep(folder, gamma, sweeps=20):
    meta = json.load(open(os.path.join(folder, "meta.json")))
    A, nb, no = meta["A"], meta["nb"], meta["no"]
    Pb = [scipy.io.mmread(os.path.join(folder, f"Pb_{a}.mtx")).tocsr() for a in range(A)]
    Po = [scipy.io.mmread(os.path.join(folder, f"Po_{a}.mtx")).tocsr() for a in range(A)]
    PoT = [p.T.tocsr() for p in Po]
    # gen_mdp.py also writes numpy copies; mmrl export-mdp writes only the format's own files
    R = (np.load(os.path.join(folder, "R.npy")) if os.path.exists(os.path.join(folder, "R.npy"))
         else np.asarray(scipy.io.mmread(os.path.join(folder, "R.mtx"))))
    term = np.loadtxt(os.path.join(folder, "terminal.txt"), dtype=np.int64).astype(bool)
    V = np.zeros(nb * no)
    t = time.perf_counter()
    for _ in range(sweeps):
        W = V.reshape(nb, no)
        Q = np.empty((nb * no, A))
        for a in range(A):
            Q[:, a] = R[:, a] + gamma * (Pb[a] @ (PoT[a].T @ W.T).T).ravel()  # Pb W Po^T
        Q[term] = 0.0
        V = Q.max(axis=1)
    return 1e3 * (time.perf_counter() - t) / sweeps


def best_of(readings):
    return {key: {t: max(r[key][t] for r in readings) for t in ("1", "2")}
            for key in ("read_gb_per_s", "multiply_add_gflop_per_s")}


def bytes_per_explicit_sweep(r):
    S, A = r["states"], r["actions"]
    return r["nonzeros"] * 12 + (S + 1) * 4 * A + 2 * S * A * 8  # values + columns, row pointers, R and Q


def measure(args, here, scratch):
    """Every run of every size, and the machine's limits read before each size and after the last."""
    # The machine swings about 2x between moments: measure its limits before every size and take
    # the best of all (its capability), keeping every reading in planner.json.
    readings = [run_json([args.limits])]
    rows = []
    for name in args.sizes.split(","):
        folder = generate(args.mdp_root, name, here, args.mmrl)
        gamma = LEARNED_GAMMA if name in LEARNED else GAMMA
        readings.append(run_json([args.limits]))
        scipy_ms = scipy_factored_ms_per_sweep(folder, gamma)
        v_ours = os.path.join(scratch, f"V_{name}_mmrl.bin")
        for method in ("value-iteration", "policy-iteration"):
            if method == "policy-iteration" and name not in PI_SIZES:
                continue
            forms = ("factored", "explicit", "explicit-cholmod") if method == "value-iteration" else ("factored", "explicit")
            for form in forms:
                for threads in (1, 2) if method == "value-iteration" and form != "explicit-cholmod" else (1,):
                    print(f"planner bench: {name} {method} {form} {threads} thread(s)", file=sys.stderr, flush=True)
                    argv = [args.mmrl, "plan", "--mdp", folder, "--method", method, "--form", form,
                            "--gamma", str(gamma), "--tolerance", str(TOL), "--threads", str(threads), "--json"]
                    if (method, form, threads) == ("value-iteration", "factored", 1):
                        argv += ["--save-v", v_ours]
                    r = run_json(argv)
                    r.update(size=name, solver="mmrl", scipy_factored_ms_per_sweep=scipy_ms)
                    if method != "value-iteration":
                        pass  # an LU per improvement: no sweep rate to set against the machine
                    elif form.startswith("explicit"):
                        r["gb_per_s"] = bytes_per_explicit_sweep(r) / (r["ms_per_sweep"] * 1e6)
                    else:
                        r["gflop_per_s"] = r["flops_per_sweep"] / (r["ms_per_sweep"] * 1e6)
                        r["speedup_vs_scipy_per_sweep"] = scipy_ms / r["ms_per_sweep"]
                    rows.append(r)
        if args.aitoolbox:
            print(f"planner bench: {name} AI-Toolbox value-iteration", file=sys.stderr, flush=True)
            v_peer = os.path.join(scratch, f"V_{name}_aitoolbox.bin")
            r = run_json([args.aitoolbox, "--mdp", folder, "--gamma", str(gamma), "--tolerance", str(TOL),
                          "--save-v", v_peer])
            r.update(size=name, method="value-iteration", form="AI-Toolbox (explicit, Eigen)", threads=1,
                     scipy_factored_ms_per_sweep=scipy_ms, max_abs_v_diff_vs_mmrl=max_abs_diff(v_peer, v_ours))
            ours = [x for x in rows if x["size"] == name and x["method"] == "value-iteration" and x["form"] == "factored"]
            r["mmrl_factored_speedup"] = {str(x["threads"]): r["solve_ms"] / x["solve_ms"] for x in ours}
            rows.append(r)
    readings.append(run_json([args.limits]))
    return readings, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mmrl", required=True)
    ap.add_argument("--limits", required=True)
    ap.add_argument("--mdp-root", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", default="small,medium,large,learned-left")
    ap.add_argument("--revision", default="unknown")
    ap.add_argument("--aitoolbox", help="mmrl_aitoolbox_vi (built with -DMMRL_AITOOLBOX_DIR): AI-Toolbox as a peer")
    args = ap.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    os.makedirs(args.out, exist_ok=True)
    for name in args.sizes.split(","):
        if name not in SIZES and name not in LEARNED:
            sys.exit(f"planner bench: --sizes: unknown size '{name}' (expected {', '.join([*SIZES, *LEARNED])})")
    with tempfile.TemporaryDirectory(prefix="mmrl_planner_v_") as scratch:  # each solver's V, to compare
        readings, rows = measure(args, here, scratch)
    limits = best_of(readings)
    for r in rows:  # ratios against the best limits of the whole run
        t = str(r["threads"])
        if "gb_per_s" in r:
            r["share_of_read_bandwidth"] = r["gb_per_s"] / limits["read_gb_per_s"][t]
        if "gflop_per_s" in r:
            r["share_of_multiply_add_rate"] = r["gflop_per_s"] / limits["multiply_add_gflop_per_s"][t]
            r["times_the_bound"] = 1.0 / r["share_of_multiply_add_rate"]  # ms per sweep / (flops / rate)
    result = {"revision": args.revision, "gamma": GAMMA, "learned_gamma": LEARNED_GAMMA, "tolerance": TOL, "limits": limits,
              "limit_readings": readings, "runs": rows}
    json.dump(result, open(os.path.join(args.out, "planner.json"), "w"), indent=1)
    write_tables(result, args.out)
    plot(rows, args.out)


def write_tables(result, out):
    lim = result["limits"]
    head = ("| size | states | method | form | threads | sweeps | ms per sweep | ms to bound | bound on max abs(V - V*) "
            "| model MiB | peak RSS MiB | vs the machine | scipy factored ms/sweep |\n" + "|---" * 13 + "|\n")
    lines = []
    for r in result["runs"]:
        if r.get("solver") == "AI-Toolbox":
            speed = " / ".join(f"{v:.1f}x" for t, v in sorted(r["mmrl_factored_speedup"].items()))
            machine = (f"peer; max abs(V - V_mmrl) {r['max_abs_v_diff_vs_mmrl']:.1g}; mmrl factored reaches the bound "
                       f"{speed} sooner on 1 / 2 threads")
            lines.append(f"| {r['size']} | {r['states']} | {r['method']} | {r['form']} | {r['threads']} | {r['sweeps']} | "
                         f"{r['ms_per_sweep']:.3f} | {r['solve_ms']:.1f} | - | - | - | {machine} | "
                         f"{r['scipy_factored_ms_per_sweep']:.3f} |")
            continue
        if r["method"] != "value-iteration":
            machine = "- (LU-bound, not a sweep)"
        elif r["form"].startswith("explicit"):
            machine = f"{r['gb_per_s']:.1f} GB/s = {100 * r['share_of_read_bandwidth']:.0f}% of read bandwidth"
        else:
            machine = (f"{r['gflop_per_s']:.2f} GFLOP/s = {100 * r['share_of_multiply_add_rate']:.0f}% of multiply-add "
                       f"rate ({r['times_the_bound']:.2f}x the bound); {r['speedup_vs_scipy_per_sweep']:.1f}x scipy")
        lines.append(f"| {r['size']} | {r['states']} | {r['method']} | {r['form']} | {r['threads']} | {r['sweeps']} | "
                     f"{r['ms_per_sweep']:.3f} | {r['solve_ms']:.1f} | {r['error_bound']:.2g} | {r['model_mib']:.1f} | "
                     f"{r['peak_rss_mib']:.0f} | {machine} | {r['scipy_factored_ms_per_sweep']:.3f} |")
    md = (f"# Planner benchmark\n\nRevision `{result['revision']}`; gamma {result['gamma']} (learned modules "
          f"{result['learned_gamma']}), tolerance {result['tolerance']} "
          f"on the Bellman residual (the bound is gamma / (1 - gamma) x residual). Machine limits: the best of {len(result['limit_readings'])} readings taken during the run: "
          f"read {lim['read_gb_per_s']['1']:.1f} GB/s on 1 thread, {lim['read_gb_per_s']['2']:.1f} on 2; multiply-add "
          f"{lim['multiply_add_gflop_per_s']['1']:.1f} GFLOP/s on 1 thread, {lim['multiply_add_gflop_per_s']['2']:.1f} on 2. scipy's factored sweep (Pb_a @ W @ Po_a.T, "
          f"one thread) is timed on the same files.\n\n"
          + head + "\n".join(lines) + "\n\n![time to bound](time_to_bound.png)\n\n"
          "Policy iteration (exact evaluation by UMFPACK's sparse LU at every improvement) is not run on the large "
          "model: one LU of its 58,081-state system runs for many minutes because of fill-in.\n")
    open(os.path.join(out, "planner.md"), "w").write(md)
    html = ["<!doctype html><html><head><meta charset='utf-8'><title>Planner benchmark</title><style>"
            "body{font-family:sans-serif;max-width:75em;margin:2em auto}table{border-collapse:collapse}"
            "td,th{border:1px solid #bbb;padding:.2em .5em;text-align:right}</style></head><body>",
            f"<h1>Planner benchmark</h1><p>Revision <code>{result['revision']}</code>; read {lim['read_gb_per_s']['1']:.1f} / "
            f"{lim['read_gb_per_s']['2']:.1f} GB/s on 1 / 2 threads, multiply-add {lim['multiply_add_gflop_per_s']['1']:.1f} "
            f"GFLOP/s per thread (same run).</p><table>"]
    cells = [c.strip() for c in head.splitlines()[0].strip("|").split("|")]
    html.append("<tr>" + "".join(f"<th>{c}</th>" for c in cells) + "</tr>")
    for line in lines:
        html.append("<tr>" + "".join(f"<td>{c.strip()}</td>" for c in line.strip("|").split("|")) + "</tr>")
    html.append("</table><img src='time_to_bound.png' alt='time to bound'></body></html>")
    open(os.path.join(out, "planner.html"), "w").write("\n".join(html))


def plot(rows, out):
    # Lines join the generated benchmark sizes (gamma 0.95); an exported learned module (gamma
    # 0.99, more sweeps) is drawn as a lone marker of the same colour, not joined to them.
    fig, ax = plt.subplots(figsize=(10, 5))
    styles = (("factored", "o", "-"), ("explicit", "s", "--"), ("explicit-cholmod", "^", ":"),
              ("AI-Toolbox (explicit, Eigen)", "x", "-."))
    for method in ("value-iteration", "policy-iteration"):
        for form, marker, line in styles:
            for threads in (1, 2):
                mine = [r for r in rows if r["method"] == method and r["form"] == form and r["threads"] == threads]
                if not mine:
                    continue
                label = f"{method}, {form}, {threads} thread(s)"
                alpha = 1.0 if threads == 2 else 0.55
                bench = [(r["states"], r["solve_ms"]) for r in mine if r["size"] in SIZES]
                learned = [(r["states"], r["solve_ms"]) for r in mine if r["size"] in LEARNED]
                (handle,) = ax.plot(*zip(*bench), marker=marker, linestyle=line, label=label, alpha=alpha) if bench else \
                    ax.plot([], [], marker=marker, linestyle=line, label=label, alpha=alpha)
                if learned:
                    ax.plot(*zip(*learned), marker=marker, linestyle="none", markersize=9, markerfacecolor="none",
                            color=handle.get_color(), alpha=alpha)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("states (hollow markers: the learned module, gamma 0.99)")
    ax.set_ylabel("ms to the error bound (tolerance 1e-6)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_to_bound.png"), dpi=120)


if __name__ == "__main__":
    main()
