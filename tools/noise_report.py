#!/usr/bin/python3
"""Measures the particle-scale noise of the pressure and the free surface, before and after the
clean-pressure changes, side by side, and writes report.md.

usage: noise_report.py [--out out/noise_report] [--isph build/isph] [--quick] [--seeds N]
                       [--jobs J] [--fine] [--set KEY=VALUE ...]

"before" is the solver before the clean-pressure changes (free-surface particles not shifted, A = 2,
no speed floor, the density error of the source measured against 1 everywhere, dry wall particles
counted as fluid, no PPE rows blended towards p = 0 under the surface, no pressure shifting, no
contact ramp, no wall term, and for the dam break the default alpha = 0.01); "after" is the solver's
defaults and the case files, with the --set values. Cases:
- sloshing Sec. 3.2 at L/dx = 50 to t = 12.516 s (t sqrt(g/L) = 39.2), probes every step, both
  schemes, with the shipped case's settings (alpha = 0.1, SPS) and with the paper's (alpha = 0.01,
  laminar): noise index of the left-wall pressure at y = d/2 over t in [1, 12.5] s, the hf rms of
  the left-wall gauge, the Eq. (23) left-wall error, and whether the run finished;
- Lobovsky H = 300 mm at H/dx = 30, both schemes, N seeds of a 1e-9 dx perturbation of the initial
  positions (resolution.jitter): sensor 1 and sensor 4 hf rms over t sqrt(g/H) in [3, 5], the
  sensor-1 window mean and impact time; --fine adds H/dx = 60 with one seed.
Both: persistence (diagnostics.csv: ||p^{n+1} - p^n|| / ||p^{n+1} - p_s^{n+1}|| off the free
surface) averaged over the steps of the same windows, and the shares of the change carried by
particles next to the free surface and next to walls.
Definitions (the clean-pressure issue's): the noise index is rms(p - p_bar) / std(p_bar), p_bar the
centred moving average over 0.05 s (sloshing) or 0.1 in t sqrt(g/H) (dam break), counting the
samples whose window lies inside the window; the hf rms is rms(p - p_bar). --quick runs the
sloshing to 5 s and two seeds. Complete runs in DIR are reused while the program, the case file
and the options are the same. Run with /usr/bin/python3.
"""
import argparse
import concurrent.futures
import json
import os
import sys

from noise_metrics import hf_rms, noise_index
from plot_lobovsky import G, H, RHO, impact_and_mean
from plotting import np
from run_cache import run_or_reuse

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

CONFIGS = {
    "before": ["--set", "solver.free_surface_shifting=false", "--set", "solver.shifting_coefficient=2",
               "--set", "solver.shifting_speed_floor=0", "--set", "solver.surface_density_reference=false",
               "--set", "solver.dry_walls=\"off\"", "--set", "solver.surface_blend=0",
               "--set", "solver.shifting_pressure_coefficient=0", "--set", "solver.wall_contact_ramp=0",
               "--set", "solver.wall_normal_velocity=0"],
    "after": [],
}
# The Lobovsky case file had no alpha of its own before the clean-pressure changes: the default 0.01.
DAM_BREAK_BEFORE = ["--set", "solver.alpha=0.01"]
SCHEMES = {"ISPH": "conventional", "ISPH_CQ": "cq"}
SLOSHING_SETTINGS = {
    "shipped (alpha 0.1, SPS)": [],
    "paper (alpha 0.01, laminar)": ["--set", "solver.alpha=0.01", "--set", 'fluid.turbulence="none"'],
}


def run(isph, out, name, case, options):
    """One run into out/runs/name, unless it is already complete with the same options, program and
    case file (run_cache)."""
    run_dir = os.path.join(out, "runs", name)
    case_file = os.path.join(ROOT, "cases", case + ".toml")
    code = run_or_reuse(isph, case_file, run_dir, options, dict(os.environ, OMP_NUM_THREADS="1"), ".noise_args")
    if code is not None:
        print(f"  {name}: {'ok' if code == 0 else 'DIVERGED'}", flush=True)
    return run_dir


def probes(run_dir):
    return np.genfromtxt(os.path.join(run_dir, "probes.csv"), delimiter=",", names=True)


def persistence(run_dir, t0, t1, time_scale=1.0):
    """Mean persistence over the steps in [t0, t1] (diagnostics.csv), and the mean shares of the
    step's change near the free surface and near walls."""
    d = np.genfromtxt(os.path.join(run_dir, "diagnostics.csv"), delimiter=",", names=True)
    t = d["time"] * time_scale
    sel = (t >= t0) & (t <= t1)
    if not sel.any():
        return float("nan"), float("nan"), float("nan")
    return (float(np.mean(d["persistence"][sel])), float(np.mean(d["change_near_surface"][sel])),
            float(np.mean(d["change_near_wall"][sel])))


def status(run_dir):
    s = json.load(open(os.path.join(run_dir, "summary.json")))
    return s, s["status"] == "ok"


def sloshing_metrics(run_dir, end):
    s, ok = status(run_dir)
    p = probes(run_dir)
    t = p["time"]
    t1 = min(end, t[-1])
    m = {"finished": "yes" if ok else f"diverged at {s['sim_time']:.1f} s"}
    m["noise index"] = noise_index(t, p["left_wall_pressure"], 0.05, 1.0, t1) if t1 > 1.5 else float("nan")
    m["gauge hf rms [mm]"] = 1e3 * hf_rms(t, p["left_wall"], 0.05, 1.0, t1) if t1 > 1.5 else float("nan")
    err = s.get("elevation_errors", {}).get("left_wall", {}).get("error")
    m["Eq. (23) left wall"] = 100.0 * err if (ok and err is not None) else float("nan")
    pers, surf, wall = persistence(run_dir, 1.0, t1)
    m["persistence"] = pers
    m["change near surface / near walls"] = f"{100 * surf:.0f} % / {100 * wall:.0f} %" if np.isfinite(surf) else "—"
    return m


def lobovsky_metrics(run_dir):
    _, ok = status(run_dir)
    p = probes(run_dir)
    t = p["time"] * np.sqrt(G / H)
    s1 = p["sensor1"] / (RHO * G * H)
    s4 = p["sensor4"] / (RHO * G * H)
    if not ok or t[-1] < 5.05:
        return None
    impact, s1_mean = impact_and_mean(t, s1)
    pers, surf, wall = persistence(run_dir, 3.0, 5.0, np.sqrt(G / H))
    return {"s1 hf": hf_rms(t, s1, 0.1, 3, 5), "s1 mean": s1_mean, "impact": float(impact),
            "s4 hf": hf_rms(t, s4, 0.1, 3, 5), "s4 mean": impact_and_mean(t, s4)[1], "persistence": pers,
            "change near surface": surf, "change near walls": wall}


def fmt(v, digits=3):
    return "—" if v is None or (isinstance(v, float) and not np.isfinite(v)) else (v if isinstance(v, str) else f"{v:.{digits}g}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "noise_report"))
    ap.add_argument("--isph", default=os.path.join(ROOT, "build", "isph"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seeds", type=int, default=None)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--fine", action="store_true")
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE",
                    help="a case-file value for the after runs (repeatable), e.g. solver.dry_walls=\"all\"")
    a = ap.parse_args()
    if not os.path.isfile(a.isph):
        sys.exit(f"error: {a.isph}: no such program (scripts/build.sh builds it)")
    seeds = a.seeds if a.seeds is not None else (2 if a.quick else 5)
    if seeds < 1:
        sys.exit("error: --seeds must be at least 1")
    end = 5.0 if a.quick else 12.516
    os.makedirs(a.out, exist_ok=True)

    jobs = []  # (key, case, options)
    for cfg, cfg_opts in CONFIGS.items():
        if cfg == "after":
            cfg_opts = cfg_opts + [x for kv in a.sets for x in ("--set", kv)]
        for sname, scheme in SCHEMES.items():
            for k, (setting, set_opts) in enumerate(SLOSHING_SETTINGS.items()):
                opts = ["--set", "resolution.dx=0.02", "--set", f"time.end={end}", "--set", "time.sample_interval=0",
                        "--set", "time.output_interval=0", "--set", f"solver.scheme={scheme}"] + set_opts + cfg_opts
                jobs.append((("slosh", cfg, sname, setting), "sloshing_zhang_s32", opts, f"slosh_{k}_{scheme}_{cfg}"))
            lob_runs = [("0.01", s) for s in range(1, seeds + 1)] + ([("0.005", 1)] if a.fine else [])
            for dx, seed in lob_runs:
                opts = ["--set", f"resolution.dx={dx}", "--set", "resolution.jitter=1e-9", "--set", f"resolution.jitter_seed={seed}",
                        "--set", "time.output_interval=0", "--set", f"solver.scheme={scheme}"] + cfg_opts
                if cfg == "before":
                    opts += DAM_BREAK_BEFORE
                jobs.append((("lob", cfg, sname, dx, seed), "dam_break_lobovsky_h300", opts, f"lob_{dx}_{scheme}_{cfg}_s{seed}"))
    print(f"noise report: {len(jobs)} runs into {a.out} ({a.jobs} at a time)", flush=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        dirs = dict(zip([j[0] for j in jobs], ex.map(lambda j: run(a.isph, a.out, j[3], j[1], j[2]), jobs)))

    lines = ["# Noise report", "",
             f"`tools/noise_report.py{' --quick' if a.quick else ''}`; sloshing to t = {end} s; "
             f"{seeds} seed(s) of a 1e-9 dx perturbation for the dam break. before: free-surface particles "
             "not shifted, A = 2, no speed floor, density error against 1, dry walls counted, no blended rows, no pressure "
             "shifting, no contact ramp, no wall term (wall_normal_velocity 0), and the dam break at alpha = 0.01 (before the clean-pressure changes); "
             "after: the defaults and the case files" + (f", with {', '.join(a.sets)}" if a.sets else "") + ".", ""]
    lines += ["## Sloshing Sec. 3.2, L/dx = 50, left wall", "",
              "| settings | solver | metric | before | after |", "|---|---|---|---|---|"]
    for setting in SLOSHING_SETTINGS:
        for sname in SCHEMES:
            before = sloshing_metrics(dirs[("slosh", "before", sname, setting)], end)
            after = sloshing_metrics(dirs[("slosh", "after", sname, setting)], end)
            for metric in before:
                lines.append(f"| {setting} | {sname} | {metric} | {fmt(before[metric])} | {fmt(after[metric])} |")
    lines += ["", "## Lobovsky H = 300 mm, sensors 1 and 4 over t sqrt(g/H) in [3, 5] (units of rho g H)", "",
              "Each cell: the median over the seeds, with the range in brackets. Experiment: sensor-1 mean 0.724, "
              "impact 2.44, hf rms 0.005; sensor-4 level 0.53.", "",
              "| H/dx | solver | metric | before | after |", "|---|---|---|---|---|"]
    for dx, hdx in (("0.01", 30), ("0.005", 60)):
        for sname in SCHEMES:
            cells = {}
            for cfg in CONFIGS:
                ms = [lobovsky_metrics(d) for k, d in dirs.items() if k[0] == "lob" and k[1] == cfg and k[2] == sname and k[3] == dx]
                if not ms:
                    continue
                done = [m for m in ms if m is not None]
                cells[cfg] = (done, len(ms) - len(done))
            if not cells:
                continue
            for metric in ("s1 hf", "s1 mean", "impact", "s4 hf", "s4 mean", "persistence", "change near surface",
                           "change near walls"):
                row = []
                for cfg in CONFIGS:
                    done, failed = cells[cfg]
                    v = [m[metric] for m in done]
                    txt = f"{np.median(v):.3f} [{min(v):.3f}, {max(v):.3f}]" if v else "—"
                    row.append(txt + (f", {failed} diverged" if failed else ""))
                lines.append(f"| {hdx} | {sname} | {metric} | {row[0]} | {row[1]} |")
            for cfg in CONFIGS:
                v = [m["s1 mean"] for m in cells[cfg][0]]
                if len(v) > 1:
                    lines.append(f"| {hdx} | {sname} | s1 mean spread (max/min - 1), {cfg} | | {100 * (max(v) / min(v) - 1):.1f} % |")
    report = os.path.join(a.out, "report.md")
    with open(report + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(report + ".tmp", report)
    print("\n".join(lines))
    print(f"\nwrote {report}")


if __name__ == "__main__":
    main()
