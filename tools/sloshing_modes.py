#!/usr/bin/python3
"""The swaying tank's first sloshing mode in a particle run, against the linear and the nonlinear solution.

usage: sloshing_modes.py RUN_DIR [RUN_DIR ...] --case TOML [--amplitude A] [--reference CSV] [--half-beats]

The surface elevation of the tank is a sum of modes, eta = sum_n E_n(t) sin(k_n (x - L/2)) for
the antisymmetric ones (src/analysis/sloshing_linear.hpp). The first one's amplitude is the
projection E_0(t) = (2 / L) integral over the tank of eta(x) sin(pi (x - L/2) / L) dx, and for an
incompressible fluid whose surface is one-valued that is (2 / L) sum_i V_i sin(pi (x_i - L/2) / L)
over the fluid particles (x_i in the tank's frame, V_i = L d / N each): the fluid below the
still level adds nothing, since the sine is odd about the centre. So E_0 is read from the run's
frames (RUN_DIR/particles.pvd), every output interval, with no surface to locate.

In the linear solution E_0 = F sin(omega t) - G sin(omega_1 t): a forced part at the tank's
omega and a free one at the first natural frequency omega_1, set by the impulsive start. For the
run, the nonlinear solution (tools/sloshing_nonlinear.py, its first_mode column; solved here
unless --reference gives its CSV) and the linear one, the script prints the free part's
frequency (fitted over the whole run) and F and G fitted by least squares over whole beat
periods 2 pi / (omega_1 - omega), one after another from t = 0.3 s. An inviscid solution keeps
G; a run whose G falls loses the free mode to dissipation, one whose G grows gains energy in it.
--half-beats adds a second table: the free part's frequency fitted anew over each half beat
period, with F and G at that frequency, so that a frequency that drifts through the run shows
(on the §3.2 case the nonlinear solution's stays within 0.08 % of its whole-run value in every
half beat).
Run with Debian's interpreter (/usr/bin/python3), which sees python3-numpy.
"""
import argparse
import math
import os
import re
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sloshing_nonlinear  # noqa: E402
from gauge_reference import read_gauge_reference  # noqa: E402
import vtu  # noqa: E402

START = 0.3  # s: after the start's fastest transients


def run_first_mode(run, L, d, a, omega):
    """Times and E_0 of a run's frames."""
    path = os.path.join(run, "particles.pvd")
    with open(path) as f:
        entries = re.findall(r'timestep="([^"]+)" part="0" file="([^"]+)"', f.read())
    if len(entries) < 3:
        raise ValueError(f"{path}: fewer than three frames")
    out = []
    for t, name in entries:
        t = float(t)
        frame = vtu.read_vtu(os.path.join(run, name))
        fluid = frame["kind"] == 0
        x = frame["points"][fluid, 0] - a * math.sin(omega * t)  # in the tank's frame
        volume = L * d / np.count_nonzero(fluid)
        out.append((t, 2.0 / L * volume * np.sum(np.sin(math.pi * (x - 0.5 * L) / L))))
    return np.array(out)


def linear_first_mode(t, L, d, a, omega, g):
    w1 = sloshing_nonlinear.natural_frequency(L, d, g)
    b = 4.0 * L / math.pi ** 2
    return b * a * w1 ** 2 / (g * (w1 ** 2 - omega ** 2)) * (omega ** 2 * np.sin(omega * t) - omega * w1 * np.sin(w1 * t))


def least_squares(t, e, omega, w_free):
    """Coefficients of cos and sin at omega and at w_free that fit e(t) best, and the residual's sum of squares."""
    A = np.stack([np.cos(omega * t), np.sin(omega * t), np.cos(w_free * t), np.sin(w_free * t)], 1)
    c, *_ = np.linalg.lstsq(A, e, rcond=None)
    return c, float(np.sum((A @ c - e) ** 2))


def fit(t, e, omega, w_free, t0, t1):
    """Amplitudes of the forced and the free part over [t0, t1]."""
    m = (t >= t0) & (t <= t1)
    c, _ = least_squares(t[m], e[m], omega, w_free)
    return math.hypot(c[0], c[1]), math.hypot(c[2], c[3])


def free_frequency(t, e, omega, w1, t0=START, t1=math.inf):
    """The free part's frequency that fits E_0 best over [t0, t1] (the whole run from START unless
    given), within 3 % of omega_1."""
    m = (t >= t0) & (t <= t1)
    best = None
    for w in np.linspace(0.97 * w1, 1.03 * w1, 1201):
        _, r = least_squares(t[m], e[m], omega, w)
        if best is None or r < best[0]:
            best = (r, w)
    return best[1]


def consecutive_windows(period, last):
    """Windows [t0, t1] of the given length, one after another from START, that end by `last`."""
    return [(START + k * period, START + (k + 1) * period) for k in range(int((last - START) // period))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", metavar="RUN_DIR", nargs="+")
    parser.add_argument("--case", required=True, help="the runs' sloshing case file")
    parser.add_argument("--amplitude", type=float, help="the runs' motion amplitude, if set apart from the case file")
    parser.add_argument("--reference", metavar="CSV", help="tools/sloshing_nonlinear.py --out of the same case")
    parser.add_argument("--half-beats", action="store_true", help="also fit the free frequency, F and G over each half beat period")
    args = parser.parse_args()
    try:
        L, d, a, omega, g, _ = sloshing_nonlinear.case_parameters(args.case)
        if args.amplitude is not None:
            a = args.amplitude
        w1 = sloshing_nonlinear.natural_frequency(L, d, g)
        runs = [(run, run_first_mode(run, L, d, a, omega)) for run in args.runs]
        last = max(r[-1, 0] for _, r in runs)
        if args.reference:
            ref = read_gauge_reference(args.reference, cover=(0.0, last), columns=("first_mode",))
            ref_t, ref_e = ref["time"], ref["first_mode"]
        else:
            out = sloshing_nonlinear.solve(L, d, a, omega, last, 4, 128, 0.001, g)
            ref_t, ref_e = out[:, 0], out[:, 4]
        beat = 2.0 * math.pi / (w1 - omega)
        windows = consecutive_windows(beat, last)
        if not windows:
            raise ValueError(f"the runs end at t = {last:g} s, before one beat period ({beat:.2f} s) after t = {START} s")
        tl = np.linspace(0.0, last, int(last / 0.005) + 1)
        rows = [("linear solution", tl, linear_first_mode(tl, L, d, a, omega, g)),
                ("nonlinear solution", ref_t, ref_e)] + [(os.path.basename(os.path.normpath(run)), r[:, 0], r[:, 1]) for run, r in runs]
        print(f"First sloshing mode E_0: free part's frequency over omega_1 = {w1:.4f} rad/s (fitted over t >= {START} s),")
        print(f"forced (F) and free (G) amplitudes in mm (4 digits), over beat periods of {beat:.2f} s:")
        print("  " + f"{'':28s} {'free freq.':>10s}" + "".join(f"   [{t0:5.2f}, {t1:5.2f}] s F / G" for t0, t1 in windows))
        for name, t, e in rows:
            wf = free_frequency(t, e, omega, w1)
            cells = "".join(f"   {1e3 * f:12.4g} / {1e3 * gg:6.4g}" for f, gg in (fit(t, e, omega, wf, t0, t1) for t0, t1 in windows))
            print(f"  {name[:28]:28s} {wf / w1:10.4f}{cells}")
        if args.half_beats:
            halves = consecutive_windows(beat / 2, last)
            print(f"Over half beat periods ({beat / 2:.2f} s): the free part's frequency over omega_1, fitted in each, and F / G at it (mm):")
            print("  " + f"{'':28s}" + "".join(f"   [{t0:5.2f}, {t1:5.2f}] s  freq. F / G" for t0, t1 in halves))
            for name, t, e in rows:
                cells = ""
                for t0, t1 in halves:
                    wf = free_frequency(t, e, omega, w1, t0, t1)
                    f, gg = fit(t, e, omega, wf, t0, t1)
                    cells += f"   {wf / w1:10.4f} {1e3 * f:5.2f} / {1e3 * gg:5.2f}"
                print(f"  {name[:28]:28s}{cells}")
    except (ValueError, RuntimeError, OSError, KeyError, tomllib.TOMLDecodeError) as e:
        print(f"sloshing_modes.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
