#!/usr/bin/env python3
"""The paper's speed study (Sec. 4.2, Table 1, Fig. 25) in the real time loop.

Runs build/bench/isph_bench_scaling for each flume of Table 1 (dx = 0.01 m; depth 0.25 m with
lengths 10, 40 and 80 m, depth 0.5 m with lengths 80 and 160 m: 25k to 800k fluid particles) and each
pressure method (Jacobi-BiCGSTAB, the paper's solver; ILU(0)-BiCGSTAB; AMG-BiCGSTAB; the network
alone; the network with the main job's cycle of Jacobi sweeps and a coarse-grid correction). Writes scaling.csv, scaling.md (the README's table) and the two plots of Fig. 25:
pressure time per step against N, and the speed-up (PPE solve time per step over the network's
prediction time per step) against N, with the whole step's speed-up beside it.

  /usr/bin/python3 tools/scaling_report.py [--out DIR] [--sizes 25k,100k,...] [--pressures ...]
                                           [--warmup W] [--steps S] [--repeat R] [--bench PATH]

Each run is its own process (its peak memory is its own); with --repeat R each flume and method
runs R times and the fastest run is reported. Results already in DIR/runs/ are reused,
so an interrupted report resumes where it stopped; --fresh runs them all again.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

FLUMES = {  # Table 1: label -> (length, depth)
    "25k": (10.0, 0.25),
    "100k": (40.0, 0.25),
    "200k": (80.0, 0.25),
    "400k": (80.0, 0.5),
    "800k": (160.0, 0.5),
}
PRESSURES = ["bicgstab_jacobi", "bicgstab_ilu0", "amg", "gnn", "gnn_bf16", "gnn_cycle"]
PPE = ["bicgstab_jacobi", "bicgstab_ilu0", "amg"]
NETWORKS = ["gnn", "gnn_bf16", "gnn_cycle"]
LABELS = {"bicgstab_jacobi": "Jacobi-BiCGSTAB", "bicgstab_ilu0": "ILU(0)-BiCGSTAB", "amg": "AMG-BiCGSTAB",
          "gnn": "network (K = 0)", "gnn_bf16": "network in bf16 (K = 0)", "gnn_cycle": "network + cycle (K = 0)"}


def pressure_core_s(r):
    """The PPE solve's time per step, or the network's prediction: its forward pass and, with the
    cycle, the sweeps and the coarse correction (timed as the solve)."""
    return r["gnn_s"] + r["solve_s"] if r["pressure"] in NETWORKS else r["solve_s"]
FIELDS = ["label", "pressure", "repeats", "n_fluid", "n_total", "threads", "warmup", "steps", "ppe_iterations",
          "neighbours_s", "operators_s", "assembly_s", "solve_s", "gnn_s", "residuals_s", "rest_s", "pressure_s", "step_s",
          "particle_steps_per_s", "bytes_per_particle", "peak_bytes"]


def run_best(bench, label, pressure, args, runs_dir):
    """The fastest (by whole-step time) of --repeat runs: this machine's timings vary by tens of
    per cent from run to run with the load of its host, and the fastest run is the least disturbed."""
    runs = [run_one(bench, label, pressure, args, runs_dir, k) for k in range(args.repeat)]
    best = min(runs, key=lambda r: r["step_s"])
    best["repeats"] = len(runs)
    return best


def run_one(bench, label, pressure, args, runs_dir, k=0):
    path = os.path.join(runs_dir, f"{label}_{pressure}.json" if k == 0 else f"{label}_{pressure}.{k}.json")
    if os.path.exists(path) and not args.fresh:
        with open(path) as f:
            return json.load(f)
    length, depth = FLUMES[label]
    cmd = [bench, "--length", str(length), "--depth", str(depth), "--pressure", pressure,
           "--warmup", str(args.warmup), "--steps", str(args.steps)]
    t0 = time.time()
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"error: {' '.join(cmd)} failed ({out.returncode}): {out.stderr.strip()}")
    r = json.loads(out.stdout.strip().splitlines()[-1])
    r["label"] = label
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(r, f)
    os.replace(tmp, path)
    print(f"  {label:>5} {pressure:<16} {time.time() - t0:6.1f} s  step {r['step_s'] * 1e3:8.1f} ms  "
          f"pressure {r['pressure_s'] * 1e3:8.1f} ms  iterations {r['ppe_iterations']:.1f}", flush=True)
    return r


def write_table(rows, path):
    by = {(r["label"], r["pressure"]): r for r in rows}
    labels = [l for l in FLUMES if any(k[0] == l for k in by)]
    lines = ["| flume | N fluid | pressure | iterations | solve or prediction ms | pressure stage ms | step ms | "
             "particle-steps/s | bytes/particle |", "|---|---|---|---|---|---|---|---|---|"]
    for l in labels:
        for p in PRESSURES:
            r = by.get((l, p))
            if not r:
                continue
            it = f"{r['ppe_iterations']:.1f}" if p not in NETWORKS else "-"
            core = pressure_core_s(r)
            lines.append(f"| {l} | {r['n_fluid']} | {LABELS[p]} | {it} | {core * 1e3:.1f} | {r['pressure_s'] * 1e3:.1f} | "
                         f"{r['step_s'] * 1e3:.1f} | {r['particle_steps_per_s']:.3g} | {r['bytes_per_particle']:.0f} |")
    lines += ["", "The pressure stage: the PPE's assembly and solve; for the network alone its prediction (graph, "
              "inputs, forward pass, wall pressures) and the part of the PPE's assembly it needs (its input gamma, "
              "the wall rows, the floating groups); with the cycle, the whole PPE's assembly, the sweeps, the coarse "
              "correction and the two residuals it reports.", "",
              "Speed-up of the network (K = 0): the PPE solve's time per step over the network's prediction time per "
              "step (the paper's definition; with the cycle, the prediction and the cycle); and the whole step's.", "",
              "| flume | network | vs Jacobi (solve) | vs ILU(0) (solve) | vs AMG (solve) | whole step vs best PPE |",
              "|---|---|---|---|---|---|"]
    for l in labels:
        for n in NETWORKS:
            g = by.get((l, n))
            if not g or pressure_core_s(g) <= 0:
                continue
            cells = [LABELS[n]]
            for p in PPE:
                r = by.get((l, p))
                cells.append(f"{r['solve_s'] / pressure_core_s(g):.1f}x" if r else "-")
            best = min((by[(l, p)] for p in PPE if (l, p) in by), key=lambda r: r["step_s"], default=None)
            cells.append(f"{best['step_s'] / g['step_s']:.2f}x ({LABELS[best['pressure']]})" if best else "-")
            lines.append(f"| {l} | " + " | ".join(cells) + " |")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return "\n".join(lines)


def plot(rows, out_dir):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from plotting import plt
    by = {(r["label"], r["pressure"]): r for r in rows}
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for p in PRESSURES:
        pts = sorted((r["n_fluid"], pressure_core_s(r)) for r in rows if r["pressure"] == p)
        if pts:
            ax.loglog([a for a, _ in pts], [b for _, b in pts], "o-", label=LABELS[p])
    ax.set_xlabel("fluid particles N")
    ax.set_ylabel("pressure time per step [s]")
    ax.set_title("Pressure time per step (Fig. 25a), 2 threads")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "scaling_pressure_time.png"), dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for n, marker in zip(NETWORKS, ("o", "s", "^")):
        for p in PPE:
            pts = []
            for l in FLUMES:
                r, g = by.get((l, p)), by.get((l, n))
                if r and g and pressure_core_s(g) > 0:
                    pts.append((g["n_fluid"], r["solve_s"] / pressure_core_s(g), r["step_s"] / g["step_s"]))
            if pts:
                line, = ax.semilogx([a for a, _, _ in pts], [b for _, b, _ in pts], marker + "-",
                                    label=f"{LABELS[n]}, solve: {LABELS[p]}")
                ax.semilogx([a for a, _, _ in pts], [c for _, _, c in pts], marker + "--", color=line.get_color(),
                            label=f"{LABELS[n]}, whole step: {LABELS[p]}")
    ax.axhline(85.0, color="k", lw=0.8, ls=":", label="paper, 800k (GPU network vs CPU BiCGSTAB)")
    ax.set_xlabel("fluid particles N")
    ax.set_ylabel("speed-up of the network")
    ax.set_yscale("log")
    ax.set_title("Speed-up (Fig. 25b), 2 threads")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "scaling_speedup.png"), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--out", default=os.path.join(root, "out", "scaling"))
    ap.add_argument("--bench", default=os.path.join(root, "build", "bench", "isph_bench_scaling"))
    ap.add_argument("--sizes", default=",".join(FLUMES))
    ap.add_argument("--pressures", default=",".join(PRESSURES))
    ap.add_argument("--warmup", type=int, default=10)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=1, help="runs of each flume and method; the fastest is kept")
    ap.add_argument("--fresh", action="store_true", help="run every flume again, ignoring earlier results")
    args = ap.parse_args()
    sizes = [s for s in args.sizes.split(",") if s]
    pressures = [p for p in args.pressures.split(",") if p]
    for s in sizes:
        if s not in FLUMES:
            sys.exit(f"error: unknown size '{s}' (expected one of {', '.join(FLUMES)})")
    for p in pressures:
        if p not in PRESSURES:
            sys.exit(f"error: unknown pressure '{p}' (expected one of {', '.join(PRESSURES)})")
    if args.repeat < 1 or args.steps < 1 or args.warmup < 0:
        sys.exit("error: --repeat and --steps must be positive, --warmup not negative")
    if not os.access(args.bench, os.X_OK):
        sys.exit(f"error: {args.bench} not found; build first (scripts/build.sh)")
    runs_dir = os.path.join(args.out, "runs")
    os.makedirs(runs_dir, exist_ok=True)
    print(f"scaling report: {len(sizes)} flumes x {len(pressures)} pressure methods, "
          f"{args.warmup} + {args.steps} steps each, results in {args.out}", flush=True)
    rows = [run_best(args.bench, s, p, args, runs_dir) for s in sizes for p in pressures]
    with open(os.path.join(args.out, "scaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print(write_table(rows, os.path.join(args.out, "scaling.md")))
    plot(rows, args.out)
    print(f"wrote {args.out}/scaling.csv, scaling.md, scaling_pressure_time.png, scaling_speedup.png")


if __name__ == "__main__":
    main()
