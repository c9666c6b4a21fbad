"""The convergence part of the validation report (the paper's Figs. 10 and 14): the sloshing
left-wall error (Eq. 23, over the whole run) and the solitary-wave profile error at t sqrt(g/d) = 20
against the particle spacing, for ISPH, ISPH_CQ and ISPH_GNN. As in the paper, one model per family
(trained at one dx) runs at every spacing; the program warns that the spacing differs from the
model's. Called by validation_report.py --convergence."""
import os

from plotting import np, plt

G = 9.81
# name, case file, model, length scale (m), scale name, spacings as scale/dx, end (s).
STUDIES = [
    ("sloshing_s32", "sloshing_zhang_s32", "sloshing_s32", 1.0, "L", [50, 70, 100], 12.516),
    ("solitary_s33", "solitary_wave_zhang_s33", "solitary_wave_s33", 0.25, "d", [10, 15, 20], 4.998),
]
SOLVERS = ("ISPH", "ISPH_CQ", "ISPH_GNN")


def error_of(study, run_dir, helpers):
    """The study's error of one run, or nan where the run diverged."""
    sm = helpers["summary"](run_dir)
    if sm["status"] != "ok":
        return float("nan")
    if study[0] == "sloshing_s32":
        e = sm.get("elevation_errors", {}).get("left_wall", {}).get("error")
        return float("nan") if e is None else e
    pr = helpers["profile"](run_dir, 3.193)
    if pr is None or pr[2] is None:
        return float("nan")
    x, eta, ana = pr
    w = (x / study[3] >= 8.8) & (x / study[3] <= 20.0)
    return helpers["rms_error"](eta[w], ana[w])


def convergence(out, solver_options, run, helpers, quick):
    """Runs every study; writes convergence_<name>.png under out/convergence and returns the rows
    (study, spacing label, {solver: error}) for the report's table."""
    case_dir = os.path.join(out, "convergence")
    os.makedirs(case_dir, exist_ok=True)
    rows = []
    for study in STUDIES:
        name, case_file, model, scale, label, ratios, end = study
        model_dx, model_path = helpers["model_dx"](model)
        if quick:
            ratios, end = ratios[:2], 0.5
        errors = {s: [] for s in SOLVERS}
        for r in ratios:
            dx = round(scale / r, 6)
            print(f"convergence {name}: {label}/dx = {r} (dx = {dx} m; model trained at {model_dx} m)", flush=True)
            for s in SOLVERS:
                # At the model's own dx the report's runs of the case are the same runs: reused.
                d = run((name if dx == model_dx else f"{name}_{label}dx{r}", case_file), model_path, dx, end, s,
                        solver_options[s])
                errors[s].append(error_of(study, d, helpers))
            rows.append((name, f"{label}/dx = {r}", {s: errors[s][-1] for s in SOLVERS}))
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        x = np.array(ratios, float)
        for k, s in enumerate(SOLVERS):
            y = np.array(errors[s])
            ax.loglog(x, y, "o-", color=f"C{k}", label=s)
        finite = [e for s in SOLVERS for e in errors[s] if np.isfinite(e)]
        if finite:
            y0 = max(finite)
            for order, style in ((1, "k--"), (2, "k:")):
                ax.loglog(x, y0 * (x[0] / x) ** order, style, lw=0.8, label=f"order {order}")
        ax.set(xlabel=f"{label}/dx", ylabel="error",
               title=("sloshing left wall, Eq. (23) (cf. Fig. 10)" if name == "sloshing_s32"
                      else "solitary profile at t√(g/d) = 20 (cf. Fig. 14)"))
        ax.legend(fontsize=8); ax.grid(alpha=0.3, which="both"); fig.tight_layout()
        fig.savefig(os.path.join(case_dir, f"convergence_{name}.png"), dpi=110); plt.close(fig)
    return rows
