#!/usr/bin/python3
"""Where in frequency a wave gauge's error against its analytical column lies.

usage: gauge_error_bands.py RUN_DIR [--gauge NAME] [--edges-hz 0,0.5,1,2,4,10] [--t0 T] [--t1 T]
                            [--correlate NAME] [--symmetry NAME] [--reference CSV]

For each gauge of RUN_DIR/probes.csv that has an analytical column (or the one named), prints the
Eq. (23) error, rms(num - ana) / max|ana| over the samples in [t0, t1], and splits it over
frequency bands: for each band, the rms of the analytical signal, of the numerical one and of
their difference, all in % of max|ana|. The squares of the band differences add up to the square
of the Eq. (23) error (Parseval). A band where the numerical signal carries more than the
analytical one holds content the linear reference has none of: harmonics of a nonlinear wave, or
noise. --correlate NAME adds, per band, the correlation of the two gauges' errors (the gauge's and
NAME's, band-passed): on the two walls of a sloshing tank a coherent standing wave's harmonics
give errors of one sign (even harmonics) or opposite signs (odd ones), noise uncorrelated ones.
--symmetry NAME splits the error by the tank's mirror symmetry, for two gauges whose linear
solutions are opposite (the two walls of a swaying tank, where the sway drives only the odd,
antisymmetric modes): the odd part (num - num_NAME) / 2 against the gauge's analytical signal,
the linear theory's own scope, and the even part (num + num_NAME) / 2, which the linear solution
has none of (second-order harmonics and set-up, and symmetric noise). Their squares add up to
the square of the Eq. (23) error when the two are uncorrelated. The band table then ends with
two more columns, the odd and the even part's error in each band.
--reference CSV takes each gauge's reference from CSV (a time column and one column a gauge, as
tools/sloshing_nonlinear.py --out writes, interpolated to the run's sample times) in place of its
analytical column: the error then lies against that solution, and with --symmetry the even part
is measured against the reference's own even part, (ref + ref_NAME) / 2.
Samples must be evenly spaced (the probes' sample_interval; a last sample at the run's end time,
off that grid, is left out).
Run with Debian's interpreter (/usr/bin/python3), which sees python3-numpy.
"""
import argparse
import os
import sys

from gauge_reference import read_gauge_reference
from plotting import np


def band_pass(t, signal, lo, hi):
    """The part of an evenly sampled signal with frequencies in [lo, hi) Hz."""
    spectrum = np.fft.rfft(signal)
    freq = np.fft.rfftfreq(len(t), np.median(np.diff(t)))
    return np.fft.irfft(np.where((freq >= lo) & (freq < hi), spectrum, 0.0), len(t))


def band_split(t, num, ana, edges_hz):
    """Rows (lo, hi, ana rms, num rms, difference rms), in the signals' units, and the total error rms."""
    dt = np.diff(t)
    if len(t) < 8 or np.max(np.abs(dt - np.median(dt))) > 1e-3 * np.median(dt):
        raise ValueError("the samples must be at least 8 and evenly spaced")
    rows = []
    for lo, hi in zip(edges_hz[:-1], edges_hz[1:]):
        rms = [float(np.sqrt(np.mean(band_pass(t, s, lo, hi) ** 2))) for s in (ana, num, num - ana)]
        rows.append((lo, hi, *rms))
    return rows, float(np.sqrt(np.mean((num - ana) ** 2)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run")
    parser.add_argument("--gauge", help="one gauge (default: every gauge with an analytical column)")
    parser.add_argument("--edges-hz", default="0,0.5,1,2,4,10", help="band edges in Hz; the last band runs to the Nyquist frequency")
    parser.add_argument("--t0", type=float, default=-np.inf)
    parser.add_argument("--t1", type=float, default=np.inf)
    parser.add_argument("--correlate", metavar="NAME", help="another gauge: the correlation of the two errors per band")
    parser.add_argument("--symmetry", metavar="NAME", help="the mirror gauge: the error's odd and even parts")
    parser.add_argument("--reference", metavar="CSV", help="gauge references to use in place of the analytical columns")
    args = parser.parse_args()
    path = os.path.join(args.run, "probes.csv")
    if not os.path.exists(path):
        sys.exit(f"error: {path} does not exist (is {args.run} a run directory?)")
    try:
        edges = [float(e) for e in args.edges_hz.split(",")]
    except ValueError:
        sys.exit(f"error: --edges-hz must be numbers separated by commas, not '{args.edges_hz}'")
    if len(edges) < 2 or any(b <= a for a, b in zip(edges, edges[1:])) or edges[0] < 0:
        sys.exit("error: --edges-hz must be at least two increasing, non-negative frequencies")
    probes = np.genfromtxt(path, delimiter=",", names=True)
    names = probes.dtype.names
    reference = {n: probes[n + "_analytical"] for n in names if n + "_analytical" in names}
    if args.reference:
        try:
            ref = read_gauge_reference(args.reference, cover=(probes["time"][0], probes["time"][-1]))
        except ValueError as e:
            sys.exit(f"error: --reference: {e}")
        for n in ref.dtype.names:
            if n != "time" and n in names:
                reference[n] = np.interp(probes["time"], ref["time"], ref[n])
    with_analytical = [n for n in names if n in reference]
    gauges = with_analytical
    if args.gauge:
        if args.gauge not in gauges:
            sys.exit(f"error: {path} has no gauge '{args.gauge}' with an analytical column (it has: {', '.join(gauges) or 'none'})")
        gauges = [args.gauge]
    if not gauges:
        sys.exit(f"error: {path} has no gauge with an analytical column")
    if args.correlate and args.correlate not in with_analytical:
        sys.exit(f"error: {path} has no gauge '{args.correlate}' with an analytical column to correlate with")
    if args.symmetry and args.symmetry not in with_analytical:
        sys.exit(f"error: {path} has no gauge '{args.symmetry}' with an analytical column to split the error by")
    t = probes["time"]
    window = (t >= args.t0) & (t <= args.t1)
    # A run's last sample falls at its end time, off the sampling grid when the end is not a
    # multiple of the interval: left out.
    if len(t) > 2 and t[-1] - t[-2] < 0.999 * (t[-2] - t[-3]):
        window[-1] = False
    for g in gauges:
        num, ana = probes[g][window], reference[g][window]
        if not (np.all(np.isfinite(num)) and np.all(np.isfinite(ana))):
            sys.exit(f"error: gauge {g} has non-finite samples in the window")
        scale = np.max(np.abs(ana))
        if scale == 0.0:
            sys.exit(f"error: the analytical column of gauge {g} is zero in the window: Eq. (23) is undefined")
        odd_error = even_error = None  # by the mirror symmetry, with --symmetry
        if args.symmetry:
            mirror, mirror_ana = probes[args.symmetry][window], reference[args.symmetry][window]
            if not args.reference and np.max(np.abs(mirror_ana + ana)) > 1e-6 * scale:
                sys.exit(f"error: the analytical columns of {g} and {args.symmetry} are not opposite: no mirror symmetry to split by")
            odd_error = (num - mirror) / 2 - (ana - mirror_ana) / 2
            even_error = (num + mirror) / 2 - (ana + mirror_ana) / 2
        try:
            rows, total = band_split(t[window], num, ana, edges + [np.inf])
        except ValueError as e:
            sys.exit(f"error: {path}: {e}")
        print(f"{g}: Eq. (23) error {100 * total / scale:.2f} % over t in [{t[window][0]:g}, {t[window][-1]:g}] s")
        if odd_error is not None:
            even = "even part's error" if args.reference else "even part"  # against the reference's own even part
            odd_rms, even_rms = (np.sqrt(np.mean(e ** 2)) for e in (odd_error, even_error))
            print(f"  by symmetry with {args.symmetry}: odd part's error {100 * odd_rms / scale:.2f} %, "
                  f"{even} {100 * even_rms / scale:.2f} % (rms, % of max|analytical|)")
        other = None
        if args.correlate:
            other = probes[args.correlate][window] - reference[args.correlate][window]
        print("  band [Hz]        analytical  numerical  difference   (rms, % of max|analytical|)"
              + (f"   correlation with {args.correlate}'s error" if other is not None else "")
              + ("   odd part, even part" if odd_error is not None else ""))
        for lo, hi, a, n, d in rows:
            label = f"[{lo:g}, {hi:g})" if np.isfinite(hi) else f"[{lo:g}, Nyquist]"
            line = f"  {label:<16} {100 * a / scale:9.2f}  {100 * n / scale:9.2f}  {100 * d / scale:10.2f}"
            if other is not None:
                mine, theirs = band_pass(t[window], num - ana, lo, hi), band_pass(t[window], other, lo, hi)
                # Bands without error (round-off, below 1e-6 of max|analytical|) have no correlation.
                tiny = 1e-6 * scale
                line += f"   {np.corrcoef(mine, theirs)[0, 1]:+.2f}" if min(np.std(mine), np.std(theirs)) > tiny else "   -"
            if odd_error is not None:
                parts = [np.sqrt(np.mean(band_pass(t[window], e, lo, hi) ** 2)) for e in (odd_error, even_error)]
                line += f"   {100 * parts[0] / scale:8.2f}  {100 * parts[1] / scale:8.2f}"
            print(line)


if __name__ == "__main__":
    main()
