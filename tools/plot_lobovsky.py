#!/usr/bin/python3
"""Plots sensor-1 pressure of Lobovsky H = 300 mm dam-break runs against the experiment.

usage: plot_lobovsky.py [--reference DIR] [--out OUT.png] RUN_DIR[=LABEL] ...
The figure goes to OUT.png (default: sensor1.png in the first run's folder). For each run the
impact time and the mean pressure over t sqrt(g/H) in [3, 5] are printed beside the experiment's.
Run with Debian's interpreter (/usr/bin/python3), which sees python3-matplotlib.
"""
import argparse
import os
import sys

from plotting import np, plt

H, G, RHO = 0.3, 9.81, 997.0


def sensor1(run):
    path = os.path.join(run, "probes.csv")
    if not os.path.isfile(path):
        sys.exit(f"error: {path}: no such file (is {run} a run folder?)")
    probes = np.genfromtxt(path, delimiter=",", names=True)
    if "sensor1" not in probes.dtype.names:
        sys.exit(f"error: {path} has no column 'sensor1'")
    return probes["time"] * np.sqrt(G / H), probes["sensor1"] / (RHO * G * H)


def impact_and_mean(t, p):
    """The impact time (first p > 0.2 rho g H) and the mean p/(rho g H) over t sqrt(g/H) in [3, 5]."""
    window = (t >= 3) & (t <= 5)
    impact = t[np.argmax(p > 0.2)] if np.any(p > 0.2) else float("nan")
    mean = p[window].mean() if window.any() else float("nan")
    return impact, mean


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR[=LABEL]")
    ap.add_argument("--reference", default=os.path.join(here, "..", "..", "shared", "reference"))
    ap.add_argument("--out")
    a = ap.parse_args()
    runs = [(r.split("=", 1) + [os.path.basename(os.path.normpath(r))])[:2] for r in a.runs]
    out = a.out or os.path.join(runs[0][0], "sensor1.png")
    exp = np.genfromtxt(os.path.join(a.reference, "lobovsky2014_h300", "sensor1_y003mm.csv"), delimiter=",", skip_header=1)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(exp[:, 0], exp[:, 1], color="0.6", lw=0.8, label="experiment (Lobovsky et al. 2014)")
    lines = []
    for k, (run, label) in enumerate(runs):
        t, p = sensor1(run)
        ax.plot(t, p, color=f"C{k}", lw=1.0, label=label)
        impact, mean = impact_and_mean(t, p)
        lines.append(f"{label}: sensor 1 impact at t sqrt(g/H) = {impact:.3f} (experiment 2.43-2.46); "
                     f"mean p/(rho g H) over [3, 5] = {mean:.3f} (experiment 0.724)")
    ax.set_xlim(0, 8)
    ax.set_ylim(-0.2, 3.0)
    ax.set_xlabel(r"$t\sqrt{g/H}$")
    ax.set_ylabel(r"$p/(\rho g H)$")
    ax.set_title("Dam break H = 300 mm, sensor 1 (y = 3 mm, right wall)")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
