#!/usr/bin/python3
"""Fully nonlinear potential-flow reference for the swaying-tank sloshing case.

usage: sloshing_nonlinear.py [--case TOML] [--length L --depth D --amplitude A --omega-ratio R]
                             [--end T] [--order M] [--modes N] [--dt DT] [--out CSV]
                             [--compare RUN_DIR [RUN_DIR ...] [--gauge NAME ...]]

Without --case all four of --length, --depth, --amplitude and --omega-ratio are needed; with
it, those given replace the case's values (a case's motion.omega_ratio stays a ratio: with
--length or --depth, omega follows the new tank's omega_1, as in `isph run --set`).

Solves the sloshing of the case's rectangular tank, swaying as X(t) = a sin(omega t) from an
impulsive start (the start of the linear solution, src/analysis/sloshing_linear.hpp, and of the
particle run), with the higher-order spectral (HOS) method of West et al. (1987, J. Geophys.
Res. 92, 11803) and Dommermuth & Yue (1987, J. Fluid Mech. 184, 267), in the tank's frame:

  eta_t  = (1 + eta_x^2) W - phi_x eta_x
  phi_t  = -g eta - X''(t) (x - L/2) - phi_x^2 / 2 + (1 + eta_x^2) W^2 / 2

with phi the potential on the surface and W the vertical velocity there. The walls are the
mirror planes of an even extension to a periodic tank of length 2 L, so cosine modes satisfy the
no-flux condition at the walls and the bed exactly; W is found from phi by the HOS expansion of
order M about the still level (M = 1 is the linear solution, mode for mode: the same truncated
series as the linear reference). The products are dealiased (a grid of (M + 1) N points on each
wall-to-wall length), the time stepping is the classical fourth-order Runge-Kutta. The motion is
inviscid: what a particle run adds by viscosity or numerical dissipation shows as a difference.

--out writes time, the elevation (m above the still level) at the left wall, the right wall
and the centre, and the first mode's amplitude E_0 (tools/sloshing_modes.py). --compare reads
each RUN_DIR/probes.csv and prints, for each wave gauge with an analytical (linear) column, the
Eq. (23) error rms(num - ref) / max|ref| against the linear solution and against this nonlinear
one, and the nonlinear solution's own error against the linear one (the part of the linear
comparison that is physics, not the particle run).
Run with Debian's interpreter (/usr/bin/python3), which sees python3-numpy.
"""
import argparse
import math
import os
import sys
import tomllib

import numpy as np

G = 9.81


class SwayingTank:
    """HOS state of a tank of length L and depth d swaying as a sin(omega t)."""

    def __init__(self, length, depth, amplitude, omega, order=4, modes=128, g=G):
        if not (length > 0 and depth > 0 and omega > 0 and g > 0):
            raise ValueError("length, depth, omega and g must be positive")
        if order < 1 or modes < 4:
            raise ValueError("order must be at least 1 and modes at least 4")
        self.L, self.d, self.a, self.omega, self.g, self.M = length, depth, amplitude, omega, g, order
        self.modes = modes
        # Grid on the even extension [0, 2L): n points per wall-to-wall length, x = L at index n.
        self.n = (order + 1) * modes
        self.nx = 2 * self.n
        self.x = np.arange(self.nx) * (2.0 * length / self.nx)
        kappa = np.arange(self.nx // 2 + 1) * (math.pi / length)
        self.kappa = kappa
        mode = np.arange(kappa.size)
        self.keep = mode < modes  # the retained modes: cos(m pi x / L), m < modes
        # Applied to the state after each step: an exponential low-pass, mode m multiplied by
        # exp(-36 (m / modes)^20). It leaves the first quarter of the modes alone (less than 1e-10
        # a step) and damps the last ones, where the nonlinear terms pile up energy that no
        # dealiasing removes (without it, at 128 modes and orders 2-4, the §3.2 case diverged
        # within 0.8-1.8 s).
        self.smooth = np.where(self.keep, np.exp(-36.0 * (mode / modes) ** 20), 0.0)
        self.tanh = np.tanh(kappa * depth)
        self.ikx = 1j * kappa * self.keep
        self.s = np.where(self.x <= length, self.x, 2.0 * length - self.x) - 0.5 * length  # x - L/2, mirrored
        # Impulsive start: the tank at X = 0 moving at a omega; the impulse gives phi = -a omega (x - L/2).
        self.t = 0.0
        self.eta = np.zeros(self.nx)
        self.phi = self.filter(-amplitude * omega * self.s)

    def filter(self, f):
        return np.fft.irfft(np.fft.rfft(f) * self.keep, self.nx)

    def dx(self, f):
        return np.fft.irfft(np.fft.rfft(f) * self.ikx, self.nx)

    def dz(self, spectrum, k):
        """k-th vertical derivative at the still level of the potential whose surface values have
        this spectrum (cosh(kappa (z + d)) / cosh(kappa d) in depth)."""
        factor = self.kappa ** k * (self.tanh if k % 2 else 1.0)
        return np.fft.irfft(spectrum * factor * self.keep, self.nx)

    def vertical_velocity(self, eta, phi):
        """W^(m), m = 1..M: the vertical velocity at the surface, order by order in the surface's
        elevation (W = sum of them)."""
        M = self.M
        powers = [np.ones_like(eta)]
        for k in range(1, M):
            powers.append(powers[-1] * eta / k)  # eta^k / k!
        spectra = [np.fft.rfft(phi) * self.keep]  # phi^(m) at the still level, m = 1..M
        for m in range(2, M + 1):
            s = np.zeros_like(eta)
            for k in range(1, m):
                s -= powers[k] * self.dz(spectra[m - 1 - k], k)
            spectra.append(np.fft.rfft(s) * self.keep)
        w = []
        for m in range(1, M + 1):
            wm = np.zeros_like(eta)
            for k in range(0, m):
                wm += powers[k] * self.dz(spectra[m - 1 - k], k + 1)
            w.append(wm)
        return w

    def acceleration(self, t):
        return -self.a * self.omega ** 2 * math.sin(self.omega * t)

    def rates(self, t, eta, phi):
        """The surface conditions, each term kept to order M (West et al.'s consistent form)."""
        M = self.M
        w = self.vertical_velocity(eta, phi)
        ex, px = self.dx(eta), self.dx(phi)
        ex2 = ex * ex
        w_sum = sum(w)
        deta = w_sum.copy()
        dphi = -self.g * eta - self.acceleration(t) * self.s
        if M >= 2:
            deta -= px * ex
            dphi -= 0.5 * px * px
            for m1 in range(1, M):
                for m2 in range(1, M - m1 + 1):
                    dphi += 0.5 * w[m1 - 1] * w[m2 - 1]
        if M >= 3:
            deta += ex2 * sum(w[: M - 2])
            for m1 in range(1, M - 2):
                for m2 in range(1, M - 2 - m1 + 1):
                    dphi += 0.5 * ex2 * w[m1 - 1] * w[m2 - 1]
        return self.filter(deta), self.filter(dphi)

    def step(self, dt):
        t, e, p = self.t, self.eta, self.phi
        k1 = self.rates(t, e, p)
        k2 = self.rates(t + dt / 2, e + dt / 2 * k1[0], p + dt / 2 * k1[1])
        k3 = self.rates(t + dt / 2, e + dt / 2 * k2[0], p + dt / 2 * k2[1])
        k4 = self.rates(t + dt, e + dt * k3[0], p + dt * k3[1])
        self.eta = e + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        self.phi = p + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        self.eta = np.fft.irfft(np.fft.rfft(self.eta) * self.smooth, self.nx)
        self.phi = np.fft.irfft(np.fft.rfft(self.phi) * self.smooth, self.nx)
        self.t = t + dt

    def gauges(self):
        """Elevation at the left wall, the right wall and the centre."""
        return self.eta[0], self.eta[self.n], self.eta[self.n // 2]

    def first_mode(self):
        """E_0 = (2 / L) integral over [0, L] of eta sin(pi (x - L/2) / L) dx: minus the cos(pi x / L) coefficient."""
        return -2.0 * np.fft.rfft(self.eta)[1].real / self.nx


def natural_frequency(length, depth, g=G):
    k = math.pi / length
    return math.sqrt(g * k * math.tanh(k * depth))


def solve(length, depth, amplitude, omega, end, order, modes, dt, g=G, progress=None):
    """Times, gauge elevations (left wall, right wall, centre) and the first mode's amplitude every dt up to end."""
    if not (dt > 0 and end > 0):
        raise ValueError("dt and end must be positive")
    tank = SwayingTank(length, depth, amplitude, omega, order, modes, g)
    steps = int(math.ceil(end / dt - 1e-9))
    out = np.empty((steps + 1, 5))
    out[0] = (0.0, *tank.gauges(), tank.first_mode())
    for i in range(1, steps + 1):
        tank.step(dt)
        out[i] = (tank.t, *tank.gauges(), tank.first_mode())
        if not np.all(np.isfinite(out[i])):
            raise RuntimeError(f"the HOS solution diverged at t = {tank.t:.3f} s")
        if progress and i % max(1, steps // 10) == 0:
            progress(i, steps)
    return out


def case_parameters(path):
    """(L, d, a, omega, g, end) of a sloshing case file."""
    L, d, a, omega, _, g, end = case_values(path)
    return L, d, a, omega, g, end


def case_values(path):
    """(L, d, a, omega, omega_ratio, g, end) of a sloshing case file; omega_ratio None where it gives omega."""
    with open(path, "rb") as f:
        case = tomllib.load(f)
    if case.get("case", {}).get("kind") != "sloshing":
        raise ValueError(f"{path}: not a sloshing case ([case] kind = \"sloshing\")")
    if case.get("obstacles"):
        raise ValueError(f"{path}: the tank has obstacles, which this reference (a bare rectangular tank) does not model")
    geo, motion = case.get("geometry", {}), case.get("motion", {})
    L, d, a = geo.get("tank_length"), geo.get("water_depth"), motion.get("amplitude")
    g = case.get("fluid", {}).get("gravity", G)
    if None in (L, d, a) or ("omega" in motion) == ("omega_ratio" in motion):
        raise ValueError(f"{path}: needs geometry.tank_length, geometry.water_depth, motion.amplitude and one of motion.omega and motion.omega_ratio")
    ratio = motion.get("omega_ratio")
    omega = motion["omega"] if ratio is None else ratio * natural_frequency(L, d, g)
    return L, d, a, omega, ratio, g, case.get("time", {}).get("end")


def eq23(num, ref):
    return float(np.sqrt(np.mean((num - ref) ** 2)) / np.max(np.abs(ref)))


def compare(run, ref, gauges):
    path = os.path.join(run, "probes.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    t = data["time"]
    if t[-1] > ref[-1, 0] + 1e-9:
        raise ValueError(f"{path} runs to t = {t[-1]:g} s, beyond the reference's {ref[-1, 0]:g} s (--end)")
    columns = {"left_wall": 1, "right_wall": 2, "centre": 3}
    names = gauges or [n for n in data.dtype.names if n + "_analytical" in data.dtype.names]
    print(f"{run}: Eq. (23) error in % over t in [0, {t[-1]:g}] s: rms(num - ref) / max|ref| against the")
    print("  linear solution and against the nonlinear one; the latter also over max|linear| (the nonlinear")
    print("  crests stand higher, so its own max gives a smaller figure for the same difference); and the")
    print("  nonlinear solution against the linear one (what of the linear comparison is physics)")
    print(f"  {'gauge':12s} {'vs linear':>10s} {'vs nonlinear':>13s} {'(of max|lin|)':>14s} {'nonlinear vs linear':>20s}")
    for name in names:
        if name not in columns or name not in data.dtype.names:
            raise ValueError(f"gauge '{name}': the reference has left_wall, right_wall and centre")
        nonlinear = np.interp(t, ref[:, 0], ref[:, columns[name]])
        linear = data[name + "_analytical"] if name + "_analytical" in data.dtype.names else None
        if linear is not None and np.max(np.abs(linear)) > 0.0:
            lin = f"{100 * eq23(data[name], linear):10.2f}"
            of_lin = f"{100 * eq23(data[name], nonlinear) * np.max(np.abs(nonlinear)) / np.max(np.abs(linear)):14.2f}"
            floor = f"{100 * eq23(nonlinear, linear):20.2f}"
        else:  # no linear column, or a node of the linear solution (the centre)
            lin, of_lin, floor = f"{'-':>10s}", f"{'-':>14s}", f"{'-':>20s}"
        print(f"  {name:12s} {lin} {100 * eq23(data[name], nonlinear):13.2f} {of_lin} {floor}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--case", help="a sloshing case file: its tank, depth, motion and end time")
    parser.add_argument("--length", type=float)
    parser.add_argument("--depth", type=float)
    parser.add_argument("--amplitude", type=float)
    parser.add_argument("--omega-ratio", type=float, help="omega over the first natural frequency")
    parser.add_argument("--end", type=float)
    parser.add_argument("--order", type=int, default=4, help="HOS order M (1: linear)")
    parser.add_argument("--modes", type=int, default=128, help="cosine modes kept, wall to wall")
    parser.add_argument("--dt", type=float, default=0.001)
    parser.add_argument("--out", help="CSV of time, the three gauges and the first mode")
    parser.add_argument("--compare", metavar="RUN_DIR", nargs="+", help="runs of the case to compare")
    parser.add_argument("--gauge", action="append", help="a gauge of --compare (default: those with an analytical column)")
    args = parser.parse_args()
    try:
        if args.case:  # the flags given beside it replace the case's values
            L, d, a, omega, ratio, g, end = case_values(args.case)
            L = args.length if args.length is not None else L
            d = args.depth if args.depth is not None else d
            a = args.amplitude if args.amplitude is not None else a
            # A case that gives omega as a ratio keeps the ratio in another tank, as the solver does.
            ratio = args.omega_ratio if args.omega_ratio is not None else ratio
            if ratio is not None:
                omega = ratio * natural_frequency(L, d, g)
        else:
            L, d, a, r, g, end = args.length, args.depth, args.amplitude, args.omega_ratio, G, None
            if None in (L, d, a, r):
                raise ValueError("give --case, or all of --length, --depth, --amplitude and --omega-ratio")
            omega = r * natural_frequency(L, d, g)
        end = args.end if args.end is not None else end
        if end is None:
            raise ValueError("no end time: give --end")
        bar = (lambda i, n: print(f"progress {100 * i // n:3d}%  t = {i * args.dt:.3f} s", file=sys.stderr)) if not sys.stderr.isatty() else \
              (lambda i, n: print(f"\rprogress {100 * i // n:3d}%", end="" if i < n else "\n", file=sys.stderr))
        ref = solve(L, d, a, omega, end, args.order, args.modes, args.dt, g, progress=bar)
        if args.out:
            tmp = args.out + ".tmp"
            np.savetxt(tmp, ref, delimiter=",", header="time,left_wall,right_wall,centre,first_mode", comments="", fmt="%.10g")
            os.replace(tmp, args.out)
        for run in args.compare or []:
            compare(run, ref, args.gauge)
    except (ValueError, RuntimeError, OSError, tomllib.TOMLDecodeError) as e:
        print(f"sloshing_nonlinear.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
