#!/usr/bin/python3
"""Plots every wave gauge of a run against its analytical column, and each free-surface profile
against its analytical one where the run has them (sloshing, solitary wave).

usage: plot_gauges.py RUN_DIR
       plot_gauges.py --out OUT.png [--gauge NAME] [--reference CSV[=LABEL]] [--window T0,T1]
                      RUN_DIR[=LABEL] RUN_DIR[=LABEL] ...
One run: writes RUN_DIR/gauges.png and RUN_DIR/profiles/*.png. Several runs (the same case), or
one with --out: overlays each gauge (or the one named) of every run on the first run's
analytical column in OUT.png, with each run's Eq. (23) error from its summary.json in the
legend; --reference adds the gauge's column of CSV (a time column and one a gauge, as
tools/sloshing_nonlinear.py --out writes), --window plots t in [T0, T1] only.
Run with Debian's interpreter (/usr/bin/python3), which sees python3-matplotlib.
"""
import argparse
import glob
import json
import os
import sys

from gauge_reference import read_gauge_reference
from plotting import np, plt


def load(run):
    """The run's probes and its gauges' Eq. (23) errors (from summary.json, where there is one)."""
    path = os.path.join(run, "probes.csv")
    if not os.path.exists(path):
        sys.exit(f"error: {path} does not exist (is {run} a run directory?)")
    probes = np.genfromtxt(path, delimiter=",", names=True)
    errors = {}
    summary = os.path.join(run, "summary.json")
    if os.path.exists(summary):
        errors = {k: v.get("error") for k, v in json.load(open(summary)).get("elevation_errors", {}).items()}
    return probes, errors


def compare(runs, out, only, reference=None, window=None):
    """Each gauge of every run in one panel, over the first run's analytical column."""
    loaded = [(label,) + load(run) for run, label in runs]
    if reference:
        path, ref_label = (reference.split("=", 1) + ["reference"])[:2]
        try:
            ref = read_gauge_reference(path)
        except ValueError as e:
            sys.exit(f"error: --reference: {e}")
    names = loaded[0][1].dtype.names
    gauges = [n for n in names if n + "_analytical" in names and (only is None or n == only)]
    if not gauges:
        sys.exit(f"error: {runs[0][0]} has no gauge {'named ' + only + ' ' if only else ''}with an analytical column")
    fig, axes = plt.subplots(len(gauges), 1, figsize=(11, 3.0 * len(gauges)), squeeze=False)
    for ax, g in zip(axes[:, 0], gauges):
        first = loaded[0][1]
        ax.plot(first["time"], first[g + "_analytical"], "k--", lw=1.0, label="analytical")
        if reference and g in ref.dtype.names:
            ax.plot(ref["time"], ref[g], color="0.45", ls=":", lw=1.6, label=ref_label)
        for k, (label, probes, errors) in enumerate(loaded):
            if g not in probes.dtype.names:
                sys.exit(f"error: run '{label}' has no gauge {g}")
            err = errors.get(g)
            ax.plot(probes["time"], probes[g], color=f"C{k}", lw=0.9,
                    label=label + (f" (Eq. 23 error {100 * err:.1f} %)" if err is not None else ""))
        ax.set_title(g)
        ax.set_ylabel("elevation [m]")
        if window:
            ax.set_xlim(*window)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIR[=LABEL]")
    ap.add_argument("--out", help="the comparison figure (needed with several runs)")
    ap.add_argument("--gauge", help="only this gauge in the comparison")
    ap.add_argument("--reference", metavar="CSV[=LABEL]", help="another reference for the comparison, a column a gauge")
    ap.add_argument("--window", metavar="T0,T1", help="the comparison's time axis")
    a = ap.parse_args()
    window = None
    if a.window:
        try:
            window = [float(v) for v in a.window.split(",")]
        except ValueError:
            window = []
        if len(window) != 2 or not window[0] < window[1]:
            sys.exit(f"error: --window must be T0,T1 with T0 < T1, not '{a.window}'")
    if len(a.runs) > 1 or a.out:
        if not a.out:
            sys.exit("error: several runs need --out OUT.png")
        compare([(r.split("=", 1) + [os.path.basename(os.path.normpath(r))])[:2] for r in a.runs], a.out, a.gauge,
                a.reference, window)
        return
    run = a.runs[0]
    probes, errors = load(run)
    gauges = [n for n in probes.dtype.names if n + "_analytical" in probes.dtype.names]
    if not gauges:
        sys.exit(f"error: {os.path.join(run, 'probes.csv')} has no gauge with an analytical column")
    fig, axes = plt.subplots(len(gauges), 1, figsize=(10, 2.6 * len(gauges)), squeeze=False)
    for ax, g in zip(axes[:, 0], gauges):
        ax.plot(probes["time"], probes[g], label="ISPH")
        ax.plot(probes["time"], probes[g + "_analytical"], "k--", label="analytical")
        err = errors.get(g)
        ax.set_title(g + (f"  (Eq. 23 error {100 * err:.1f} %)" if err is not None else ""))
        ax.set_ylabel("elevation [m]")
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "gauges.png"), dpi=100)
    print(os.path.join(run, "gauges.png"))
    for csv in sorted(glob.glob(os.path.join(run, "profiles", "*.csv"))):
        p = np.genfromtxt(csv, delimiter=",", names=True)
        fig, ax = plt.subplots(figsize=(10, 3))
        ax.plot(p["x"], p["eta"], label="ISPH")
        if "eta_analytical" in p.dtype.names:
            ax.plot(p["x"], p["eta_analytical"], "k--", label="analytical")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("elevation [m]")
        ax.set_title(os.path.basename(csv))
        ax.legend()
        fig.tight_layout()
        fig.savefig(csv[:-4] + ".png", dpi=100)
        print(csv[:-4] + ".png")


if __name__ == "__main__":
    main()
