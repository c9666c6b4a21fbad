#!/usr/bin/python3
"""Runs the paper's validation and generalisation cases with ISPH, ISPH_CQ and ISPH_GNN and writes
a report folder: report.md (every error the paper quotes, ours beside the paper's), figures (PNG)
and the runs themselves.

usage: validation_report.py [--out DIR] [--isph build/isph] [--quick] [--only NAME,...] [--threads N]
                            [--correction-iterations K] [--relaxation-sweeps N] [--coarse-correction C]
                            [--convergence]

Each case runs at the particle spacing of its family's shipped model (models/*.h5), since a model
is used at the dx it was trained at; ISPH and ISPH_CQ run at the same dx, so that the solvers are
compared like for like. ISPH_GNN is the cq scheme with pressure = "hybrid" (the guard on) and K
correction iterations of the PPE solver after each prediction (default 8; 0 is the paper's
uncorrected network). TRUNCATED_PPE is the baseline the network has to beat: the same K
iterations from the previous step's pressure instead of the prediction (pressure = "ppe_truncated";
with K = 0 the previous step's pressure itself). --relaxation-sweeps N adds N Jacobi sweeps on the
PPE before the K iterations to both (`solver.relaxation_sweeps`, default 0), and --coarse-correction C
a coarse-grid correction on cells of C dx between the sweeps' two halves (`solver.coarse_correction`).
--convergence adds the convergence studies of Figs. 10 and 14 (report_convergence.py).
--quick runs every case for a fraction of its duration (the CI version): the numbers are then
not the paper's and the report says so. Runs already complete in DIR are reused while the program,
the case file, the model and the options are the same (a rerun after an interruption goes on where
it stopped). Run with Debian's interpreter (/usr/bin/python3).
"""
import argparse
import glob
import json
import os
import sys
import time

from plot_lobovsky import impact_and_mean, sensor1
from plotting import np, plt
from run_cache import run_or_reuse
from vtu import read_vtu

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
G = 9.81

def solvers(k, sweeps=0, coarse=0.0):
    """Each solver's options, for k correction iterations after `sweeps` Jacobi sweeps (and a
    coarse-grid correction of cells of `coarse` dx between their halves, where coarse > 0)."""
    s = {
        "ISPH": ["--set", "solver.scheme=conventional", "--set", "solver.pressure=ppe"],
        "ISPH_CQ": ["--set", "solver.scheme=cq", "--set", "solver.pressure=ppe"],
        "ISPH_GNN": ["--set", "solver.scheme=cq", "--set", "solver.pressure=hybrid",
                     "--set", f"solver.correction_iterations={k}"],
    }
    # With k = 0 it reuses the previous step's pressure.
    s["TRUNCATED_PPE"] = ["--set", "solver.scheme=cq", "--set", "solver.pressure=ppe_truncated",
                          "--set", f"solver.correction_iterations={k}"]
    if sweeps > 0:
        for name in ("ISPH_GNN", "TRUNCATED_PPE"):
            s[name] += ["--set", f"solver.relaxation_sweeps={sweeps}"]
    if coarse > 0:
        for name in ("ISPH_GNN", "TRUNCATED_PPE"):
            s[name] += ["--set", f"solver.coarse_correction={coarse}"]
    return s

# name, case file, model, end time (s) of the full and the quick run, snapshot time (s).
CASES = [
    ("lobovsky_h300", "dam_break_lobovsky_h300", "dam_break_s31", 1.3988, 0.4, 0.5),
    ("sloshing_s32", "sloshing_zhang_s32", "sloshing_s32", 12.516, 0.5, 8.0),
    ("solitary_s33", "solitary_wave_zhang_s33", "solitary_wave_s33", 4.998, 0.5, 3.2),
    ("semicircle", "dam_break_semicircle", "dam_break_s31", 0.8, 0.25, 0.6),
    ("sloshing_baffle", "sloshing_baffle", "sloshing_s32", 12.516, 0.5, 4.8),
    ("solitary_slope", "solitary_wave_slope", "solitary_wave_s33", 5.5, 0.5, 5.2),
    ("solitary_baffle", "solitary_wave_baffle", "solitary_wave_s33", 3.9, 0.5, 3.2),
]


def model_dx(model):
    """The particle spacing a model file was trained at, read with h5py."""
    import h5py  # python3-h5py
    path = os.path.join(ROOT, "models", model + ".h5")
    if not os.path.isfile(path):
        sys.exit(f"error: {path}: no such file (the shipped model; scripts/train_model.sh {model} makes it)")
    with h5py.File(path, "r") as f:
        return float(f["architecture"].attrs["dx"]), path


def run_case(isph, out, case, model_path, dx, end, solver, options, threads):
    """Runs one case with one solver into out/runs/<case>/<solver>, unless already complete."""
    run_dir = os.path.join(out, "runs", case[0], solver)
    case_file = os.path.join(ROOT, "cases", case[1] + ".toml")
    settings = ["--set", f"resolution.dx={dx}", "--set", f"time.end={end}", "--set", f"solver.model={model_path}"] + options
    t0 = time.time()
    code = run_or_reuse(isph, case_file, run_dir, settings, dict(os.environ, OMP_NUM_THREADS=str(threads)), ".report_args")
    if code is not None:
        print(f"  {case[0]} {solver}: dx = {dx} m to t = {end} s: {'ok' if code == 0 else 'DIVERGED'} "
              f"in {time.time() - t0:.0f} s", flush=True)
    return run_dir


def csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def rms_error(a, b):
    """Eq. (23): sqrt(sum (a - b)^2 / sum b^2)."""
    a, b = np.asarray(a), np.asarray(b)
    return float(np.sqrt(np.sum((a - b) ** 2) / np.sum(b ** 2))) if np.sum(b ** 2) > 0 else float("nan")


def profile(run_dir, t):
    """The free-surface profile written nearest to time t (x, eta, eta_analytical or None)."""
    files = sorted(glob.glob(os.path.join(run_dir, "profiles", "profile_t*.csv")))
    if not files:
        return None
    best = min(files, key=lambda f: abs(float(os.path.basename(f)[9:-4]) - t))
    p = csv(best)
    return p["x"], p["eta"], (p["eta_analytical"] if "eta_analytical" in p.dtype.names else None)


def summary(run_dir):
    return json.load(open(os.path.join(run_dir, "summary.json")))


def pct(v):
    return "—" if v is None or not np.isfinite(v) else f"{100 * v:.2f} %"


# Metrics: each returns [(metric, {solver: value}, paper {solver: value or None}, note)].
def lobovsky_metrics(runs, case_dir, cfg):
    exp = np.genfromtxt(os.path.join(ROOT, "..", "shared", "reference", "lobovsky2014_h300", "sensor1_y003mm.csv"),
                        delimiter=",", skip_header=1)
    peak_exp = exp[:, 1].max()
    peak, mean, impact, series = {}, {}, {}, {}
    for s, d in runs.items():
        t, v = series[s] = sensor1(d)
        peak[s] = abs(v.max() - peak_exp) / peak_exp
        impact[s], m = impact_and_mean(t, v)
        mean[s] = abs(m - 0.724) / 0.724
    paper = {"ISPH": 0.047, "ISPH_CQ": 0.041, "ISPH_GNN": 0.049}
    rows = [("sensor-1 peak pressure error against the experiment's peak", peak, paper,
             "paper: its §3.1 case (h = 0.37 L, Lobovsky's H = 600 mm data), h/dx = 60"),
            ("sensor-1 mean pressure over t√(g/H) ∈ [3, 5] against the experiment's 0.724 ρgH", mean, None,
             "the robust quantity (the first peak scatters by tens of per cent over repeats)")]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(exp[:, 0], exp[:, 1], color="0.6", lw=0.8, label="experiment (Lobovsky et al. 2014)")
    for k, s in enumerate(runs):
        ax.plot(*series[s], color=f"C{k}", lw=1.0, label=f"{s} (impact at {impact[s]:.2f})")
    ax.set(xlim=(0, 8), ylim=(-0.2, 3.0), xlabel=r"$t\sqrt{g/H}$", ylabel=r"$p/(\rho g H)$",
           title="Dam break H = 300 mm, sensor 1 (cf. the paper's Fig. 5)")
    ax.legend(loc="upper right"); ax.grid(alpha=0.3); fig.tight_layout()
    fig.savefig(os.path.join(case_dir, "sensor1.png"), dpi=110); plt.close(fig)
    return rows


def gauge_metrics(runs, case_dir, cfg, gauge, paper_note, scale_len):
    err, rows = {}, []
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, (s, d) in enumerate(runs.items()):
        p = csv(os.path.join(d, "probes.csv"))
        e = summary(d).get("elevation_errors", {}).get(gauge, {}).get("error")
        err[s] = e if e is not None else float("nan")
        ax.plot(p["time"] * np.sqrt(G / scale_len), p[gauge] / scale_len, color=f"C{k}", lw=0.9, label=s)
        if k == 0:
            ax.plot(p["time"] * np.sqrt(G / scale_len), p[gauge + "_analytical"] / scale_len, "k--", lw=0.8,
                    label="linear solution")
    ax.set(xlabel=r"$t\sqrt{g/L}$", ylabel=r"$\eta/L$", title=f"{cfg} gauge {gauge} (cf. the paper's Fig. 8)")
    ax.legend(); ax.grid(alpha=0.3); fig.tight_layout()
    fig.savefig(os.path.join(case_dir, f"gauge_{gauge}.png"), dpi=110); plt.close(fig)
    rows.append((f"Eq. (23) error of the {gauge} elevation against the linear solution", err, None, paper_note))
    return rows


def sloshing_metrics(runs, case_dir, cfg):
    return gauge_metrics(runs, case_dir, cfg, "left_wall",
                         "paper: Fig. 10 gives it as a graph only (ISPH_GNN below ISPH at every dx)", 1.0)


def solitary_metrics(runs, case_dir, cfg):
    d0 = 0.25
    prof, vol, energy = {}, {}, {}
    fig, ax = plt.subplots(figsize=(9, 3.5))
    for k, (s, d) in enumerate(runs.items()):
        pr = profile(d, 3.193)
        if pr is not None:
            x, eta, ana = pr
            w = (x / d0 >= 8.8) & (x / d0 <= 20.0)
            prof[s] = rms_error(eta[w], ana[w]) if ana is not None and w.any() else float("nan")
            ax.plot(x / d0, eta / d0, color=f"C{k}", lw=0.9, label=s)
            if k == 0 and ana is not None:
                ax.plot(x / d0, ana / d0, "k--", lw=0.8, label="Boussinesq")
        sm = summary(d)
        vol[s] = sm.get("volume_error_max", float("nan"))
        energy[s] = sm.get("solitary_wave", {}).get("total_energy_drift", float("nan"))
    ax.set(xlabel="x/d", ylabel=r"$\eta/d$", title="Solitary wave H = 0.28 d at t√(g/d) = 20 (cf. the paper's Fig. 12)")
    ax.legend(); ax.grid(alpha=0.3); fig.tight_layout()
    fig.savefig(os.path.join(case_dir, "profile.png"), dpi=110); plt.close(fig)
    return [("wave-profile error over x/d ∈ [8.8, 20] at t√(g/d) = 20 against Boussinesq", prof, None,
             "paper: Fig. 14 gives it as a graph only"),
            ("largest fluid-volume error", vol, {"ISPH": 0.0016, "ISPH_CQ": 0.0014, "ISPH_GNN": 0.002}, "paper: at dx = d/20"),
            ("total-energy drift after the wavemaker stops", energy, {"ISPH": 0.00046, "ISPH_GNN": 0.00048},
             "paper: against ISPH_CQ over t√(g/d) ∈ [12.5, 31.3]; ours: drift of each run itself")]


def against_cq(runs, column, t_max=None, source="diagnostics.csv"):
    ref = csv(os.path.join(runs["ISPH_CQ"], source))
    out = {}
    for s, d in runs.items():
        if s == "ISPH_CQ":
            continue
        a = csv(os.path.join(d, source))
        n = min(len(a), len(ref))
        w = np.ones(n, bool) if t_max is None else ref["time"][:n] <= t_max
        out[s] = rms_error(a[column][:n][w], ref[column][:n][w])
    return out


def semicircle_metrics(runs, case_dir, cfg):
    L = 2.0  # the paper's L: the distance from the left wall to the semicircle's centre
    t_max = 1.3 * np.sqrt(L / G)
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for k, (s, d) in enumerate(runs.items()):
        a = csv(os.path.join(d, "diagnostics.csv"))
        axs[0].plot(a["time"] * np.sqrt(G / L), a["front_x"] / L, color=f"C{k}", label=s)
        axs[1].plot(a["time"] * np.sqrt(G / L), a["column_height"] / L, color=f"C{k}", label=s)
    axs[0].set(xlabel=r"$t\sqrt{g/L}$", ylabel="front x / L", title="water front (cf. Fig. 18a)")
    axs[1].set(xlabel=r"$t\sqrt{g/L}$", ylabel="column height / L", title="column height (cf. Fig. 18b)")
    for ax in axs:
        ax.legend(); ax.grid(alpha=0.3)
    fig.tight_layout(); fig.savefig(os.path.join(case_dir, "front_height.png"), dpi=110); plt.close(fig)
    return [("water-front error against ISPH_CQ, t√(g/L) ∈ [0, 1.3]", against_cq(runs, "front_x", t_max),
             {"ISPH": 0.0058, "ISPH_GNN": 0.0059}, ""),
            ("column-height error against ISPH_CQ, t√(g/L) ∈ [0, 1.3]", against_cq(runs, "column_height", t_max),
             {"ISPH": 0.0043, "ISPH_GNN": 0.0041}, "")]


def profile_against_cq(runs, case_dir, cfg, t, x_range, scale, paper, label):
    ref = profile(runs["ISPH_CQ"], t)
    err = {}
    fig, ax = plt.subplots(figsize=(9, 3.5))
    for k, (s, d) in enumerate(runs.items()):
        pr = profile(d, t)
        if pr is None:
            continue
        x, eta, _ = pr
        ax.plot(x / scale, eta / scale, color=f"C{k}", lw=0.9, label=s)
        if s != "ISPH_CQ" and ref is not None:
            w = (x / scale >= x_range[0]) & (x / scale <= x_range[1])
            n = min(len(x), len(ref[0]))
            w = w[:n]
            err[s] = rms_error(eta[:n][w], ref[1][:n][w])
    ax.set(xlabel=f"x/{'L' if scale == 1.0 else 'd'}", ylabel="η (scaled)", title=f"{cfg}: profile at t = {t} s")
    ax.legend(); ax.grid(alpha=0.3); fig.tight_layout()
    fig.savefig(os.path.join(case_dir, f"profile_t{t}.png"), dpi=110); plt.close(fig)
    return (f"{label} against ISPH_CQ (x range {x_range[0]}–{x_range[1]})", err, paper, "")


def sloshing_baffle_metrics(runs, case_dir, cfg):
    return [profile_against_cq(runs, case_dir, cfg, 4.789, (0, 1), 1.0, {"ISPH": 0.067, "ISPH_GNN": 0.046},
                               "free surface at t√(g/L) = 15 (Fig. 20a)"),
            profile_against_cq(runs, case_dir, cfg, 11.494, (0, 1), 1.0, {"ISPH": 0.069, "ISPH_GNN": 0.044},
                               "free surface at t√(g/L) = 36 (Fig. 20b)")]


def solitary_slope_metrics(runs, case_dir, cfg):
    return [profile_against_cq(runs, case_dir, cfg, 5.2, (0, 26), 0.25, {"ISPH": 0.026, "ISPH_GNN": 0.029},
                               "wave profile at t√(g/d) = 32.6 (Fig. 22)")]


def solitary_baffle_metrics(runs, case_dir, cfg):
    return [profile_against_cq(runs, case_dir, cfg, 3.193, (8, 18), 0.25, {"ISPH": 0.024, "ISPH_GNN": 0.035},
                               "wave profile at t√(g/d) = 20 (Fig. 24)")]


METRICS = {"lobovsky_h300": lobovsky_metrics, "sloshing_s32": sloshing_metrics, "solitary_s33": solitary_metrics,
           "semicircle": semicircle_metrics, "sloshing_baffle": sloshing_baffle_metrics,
           "solitary_slope": solitary_slope_metrics, "solitary_baffle": solitary_baffle_metrics}


def snapshot(runs, case_dir, t, name):
    """Particles coloured by pressure at the frame nearest t, one panel per solver (cf. Figs. 4, 7, 17...)."""
    fig, axs = plt.subplots(len(runs), 1, figsize=(9, 2.6 * len(runs)), squeeze=False)
    for ax, (s, d) in zip(axs[:, 0], runs.items()):
        frames = sorted(glob.glob(os.path.join(d, "frames", "frame_*.vtu")))
        if not frames:
            continue
        pvd = open(os.path.join(d, "particles.pvd")).read()
        times = [float(x.split('"')[1]) for x in pvd.split("timestep=")[1:]]
        k = int(np.argmin([abs(tt - t) for tt in times]))
        f = read_vtu(frames[min(k, len(frames) - 1)])
        xy, p, kind = f["points"], f["pressure"], f["kind"]
        fl = kind == 0
        ax.scatter(xy[~fl, 0], xy[~fl, 1], s=0.3, c="0.75")
        sc = ax.scatter(xy[fl, 0], xy[fl, 1], s=0.6, c=p[fl], cmap="jet", vmin=0, vmax=np.percentile(p[fl], 99.5))
        ax.set_aspect("equal"); ax.set_title(f"{s}, t = {times[k]:.3f} s", fontsize=9)
        fig.colorbar(sc, ax=ax, label="p [Pa]", shrink=0.8)
    fig.tight_layout(); fig.savefig(os.path.join(case_dir, f"pressure_{name}.png"), dpi=100); plt.close(fig)


def energy_volume(runs, case_dir):
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
    for k, (s, d) in enumerate(runs.items()):
        a = csv(os.path.join(d, "diagnostics.csv"))
        axs[0].plot(a["time"], a["volume"] / a["volume"][0], color=f"C{k}", label=s)
        axs[1].plot(a["time"], a["total_energy"] / a["total_energy"][0], color=f"C{k}", label=s)
    axs[0].set(xlabel="t [s]", ylabel="volume / initial", title="volume (cf. Fig. 15)")
    axs[1].set(xlabel="t [s]", ylabel="total energy / initial", title="energy (cf. Fig. 16)")
    for ax in axs:
        ax.legend(); ax.grid(alpha=0.3)
    fig.tight_layout(); fig.savefig(os.path.join(case_dir, "volume_energy.png"), dpi=110); plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "validation_report"))
    ap.add_argument("--isph", default=os.path.join(ROOT, "build", "isph"))
    ap.add_argument("--quick", action="store_true", help="a fraction of each case's duration (CI)")
    ap.add_argument("--only", help="comma-separated case names: " + ", ".join(c[0] for c in CASES))
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--correction-iterations", type=int, default=8,
                    help="PPE-solver iterations after each prediction (0: the paper's uncorrected network)")
    ap.add_argument("--relaxation-sweeps", type=int, default=0,
                    help="Jacobi sweeps on the PPE after each prediction, before the K iterations (both GNN and truncated)")
    ap.add_argument("--coarse-correction", type=float, default=0.0,
                    help="a coarse-grid correction of cells of this many dx between the sweeps' halves (both GNN and truncated)")
    ap.add_argument("--convergence", action="store_true",
                    help="also the sloshing and solitary-wave errors against dx (Figs. 10, 14)")
    a = ap.parse_args()
    if a.correction_iterations < 0:
        sys.exit("error: --correction-iterations must not be negative")
    if a.relaxation_sweeps < 0:
        sys.exit("error: --relaxation-sweeps must not be negative")
    if a.coarse_correction != 0 and a.coarse_correction < 2:
        sys.exit("error: --coarse-correction must be 0 or at least 2 (cells of that many dx)")
    solver_options = solvers(a.correction_iterations, a.relaxation_sweeps, a.coarse_correction)
    names = list(solver_options)
    if not os.access(a.isph, os.X_OK):
        sys.exit(f"error: {a.isph}: no such program (build first: scripts/build.sh)")
    cases = CASES
    if a.only:
        only = a.only.split(",")
        unknown = [n for n in only if n not in [c[0] for c in CASES]]
        if unknown:
            sys.exit(f"error: unknown case(s) {', '.join(unknown)} (expected some of {', '.join(c[0] for c in CASES)})")
        cases = [c for c in CASES if c[0] in only]
    os.makedirs(a.out, exist_ok=True)
    t_start = time.time()
    sections, table, timing = [], [], []
    for case in cases:
        dx, model_path = model_dx(case[2])
        end = case[4] if a.quick else case[3]
        print(f"{case[0]} ({case[1]}, model {case[2]}, dx = {dx} m)", flush=True)
        runs = {s: run_case(a.isph, a.out, case, model_path, dx, end, s, o, a.threads) for s, o in solver_options.items()}
        case_dir = os.path.join(a.out, case[0])
        os.makedirs(case_dir, exist_ok=True)
        status = {s: summary(d) for s, d in runs.items()}
        ok = {s: d for s, d in runs.items() if status[s]["status"] == "ok"}
        diverged = [s for s in runs if s not in ok]
        try:
            rows = METRICS[case[0]](ok, case_dir, case[1])
        except KeyError as e:  # a solver the metric compares against diverged
            rows = [(f"not measured: {e.args[0]} diverged", {}, {}, "")]
        snapshot(ok, case_dir, min(case[5], end), "snapshot")
        if case[0] == "solitary_s33":
            energy_volume(ok, case_dir)
        for metric, values, paper, note in rows:
            table.append((case[0], metric, values, paper or {}, note))
        for s, sm in status.items():
            timing.append((case[0], s, sm["status"], sm["n_fluid"], sm["steps"], sm.get("pressure_seconds_per_step", 0.0),
                           sm.get("ppe_iterations_mean", 0.0), sm.get("gnn_steps", 0), sm.get("guard_fallbacks", 0), sm["wall_seconds"]))
        figs = sorted(os.path.basename(f) for f in glob.glob(os.path.join(case_dir, "*.png")))
        sections.append((case[0], case[1], case[2], dx, end, diverged, figs))

    convergence_rows = []
    if a.convergence:
        import report_convergence
        helpers = {"summary": summary, "profile": profile, "rms_error": rms_error, "model_dx": model_dx}
        convergence_rows = report_convergence.convergence(
            a.out, solver_options,
            lambda case, model_path, dx, end, s, o: run_case(a.isph, a.out, case, model_path, dx, end, s, o, a.threads),
            helpers, a.quick)

    with open(os.path.join(a.out, "report.md.tmp"), "w") as f:
        f.write(f"# Validation report: {', '.join(names)} against the paper\n\n")
        if a.quick:
            f.write("**Quick version** (`--quick`): every case ran for a fraction of its duration; the errors are "
                    "not comparable with the paper's.\n\n")
        f.write(f"Made by `tools/validation_report.py{' --quick' if a.quick else ''}` in {time.time() - t_start:.0f} s "
                f"on {a.threads} thread(s). ISPH_GNN: the cq scheme with `pressure = \"hybrid\"` and the shipped model "
                f"of the case's family, at that model's dx, with {a.correction_iterations} correction iterations of the "
                "PPE solver after each prediction (`solver.correction_iterations`)."
                + (f" TRUNCATED_PPE: the same {a.correction_iterations} iterations from the previous step's pressure, "
                   "without the network (`pressure = \"ppe_truncated\"`), from the same `gnn_start`."
                   if a.correction_iterations > 0 else
                   " TRUNCATED_PPE: the previous step's pressure reused, without the network (`pressure = "
                   "\"ppe_truncated\"`, no iterations), from the same `gnn_start`.")
                + (f" Both with {a.relaxation_sweeps} Jacobi sweeps on the PPE before the iterations "
                   "(`solver.relaxation_sweeps`)." if a.relaxation_sweeps > 0 else "")
                + (f" Both with a coarse-grid correction on cells of {a.coarse_correction:g} dx between the sweeps' halves "
                   "(`solver.coarse_correction`)." if a.coarse_correction > 0 else "") + "\n\n")
        f.write("## Errors (ours, and the paper's where it quotes one)\n\n")
        paper_names = ["ISPH", "ISPH_CQ", "ISPH_GNN"]
        f.write("| case | metric | " + " | ".join(names) + " | " + " | ".join("paper " + s for s in paper_names)
                + " | GNN / ISPH | note |\n")
        f.write("|---|---|" + "---|" * (len(names) + len(paper_names) + 2) + "\n")
        for case, metric, v, p, note in table:
            ratio = v.get("ISPH_GNN", float("nan")) / v["ISPH"] if v.get("ISPH") else float("nan")
            f.write(f"| {case} | {metric} | " + " | ".join(pct(v.get(s)) for s in names) + " | "
                    + " | ".join(pct(p.get(s)) for s in paper_names) + " | "
                    f"{'—' if not np.isfinite(ratio) else f'{ratio:.2f}'} | {note} |\n")
        f.write("\n## Pressure time and the guard\n\n")
        f.write("| case | solver | status | fluid particles | steps | pressure s/step | PPE-solver iterations/step "
                "| GNN steps | guard fallbacks | wall s |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|\n")
        for c, s, st, n, steps, pps, it, g, fb, w in timing:
            f.write(f"| {c} | {s} | {st} | {n} | {steps} | {pps:.2e} | {it:.1f} | {g} | {fb} | {w:.0f} |\n")
        if convergence_rows:
            f.write("\n## Convergence (cf. Figs. 10 and 14)\n\nOne model per family, trained at the first "
                    "spacing, runs at every spacing (as in the paper).\n\n")
            conv = [s for s in names if s in convergence_rows[0][2]]
            f.write("| study | spacing | " + " | ".join(conv) + " | GNN / ISPH |\n|---|---|" + "---|" * (len(conv) + 1) + "\n")
            for study, spacing, v in convergence_rows:
                ratio = v["ISPH_GNN"] / v["ISPH"] if v.get("ISPH") else float("nan")
                f.write(f"| {study} | {spacing} | " + " | ".join(pct(v.get(s)) for s in conv)
                        + f" | {'—' if not np.isfinite(ratio) else f'{ratio:.2f}'} |\n")
            for fig in sorted(glob.glob(os.path.join(a.out, "convergence", "*.png"))):
                f.write(f"\n![{os.path.basename(fig)}](convergence/{os.path.basename(fig)})\n")
        f.write("\n## Cases\n\n")
        for name, case_file, model, dx, end, diverged, figs in sections:
            f.write(f"### {name}\n\n`cases/{case_file}.toml` at dx = {dx} m to t = {end} s, model `models/{model}.h5`."
                    f"{' Diverged: ' + ', '.join(diverged) + '.' if diverged else ''}\n\n")
            for fig in figs:
                f.write(f"![{fig}]({name}/{fig})\n\n")
    os.replace(os.path.join(a.out, "report.md.tmp"), os.path.join(a.out, "report.md"))
    print(f"wrote {os.path.join(a.out, 'report.md')} in {time.time() - t_start:.0f} s")


if __name__ == "__main__":
    main()
