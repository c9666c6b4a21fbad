#!/usr/bin/env bash
# tools/sloshing_nonlinear.py, the nonlinear (HOS) sloshing reference, against what is known of
# water waves:
# 1. Order 1 is the linear solution: the swaying tank of the §3.2 case (to 3 s) against the
#    project's own Faltinsen series (src/analysis/sloshing_linear.hpp, 2000 modes, the analytical
#    columns of a coarse `isph run` of the case) at both walls, from t = 0.5 s (before it the
#    impulsive start's corner singularity needs more modes than the 64 kept): within 0.5 % of
#    max|eta|, what 64 modes leave of the series' tail.
# 2. Its nonlinearity is that of water waves: a second-order Stokes wave of steepness ka = 0.1 in
#    depth kh = pi/2, started on the solver's periodic core, travels at the third-order Stokes
#    frequency, omega / omega_0 - 1 = (ka)^2 (2 + 7 S^2) / (4 (1 - S)^2), S = sech(2 kh) (Fenton
#    1985): within 5 % of that correction, the size of the fourth-order term that order 4 carries
#    beyond it ((ka)^2 times a coefficient of order 1 against 0.61). Order 1 leaves the frequency
#    at omega_0 (within 1e-6).
# 3. Free, it keeps its energy: the first mode at 50 mm (ka = 0.16) oscillating without forcing
#    for 5 s, kinetic (1/2 int phi eta_t dx) plus potential (g/2 int eta^2 dx) energy within 1e-6.
# 4. A case that is not a sloshing tank is refused with one message and exit 2, and --compare
#    prints the three columns.
set -euo pipefail
tools=$1
cases=$2
isph=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$tools/sloshing_nonlinear.py" --case "$cases/sloshing_zhang_s32.toml" --end 3 --order 1 --modes 64 --dt 0.002 --out "$work/linear.csv" 2> /dev/null
"$isph" run "$cases/sloshing_zhang_s32.toml" --set resolution.dx=0.05 --set time.end=3 --out "$work/coarse" > /dev/null 2>&1
/usr/bin/python3 - "$tools" "$work/linear.csv" "$work/coarse/probes.csv" <<'PY'
import math, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from sloshing_nonlinear import SwayingTank

g = 9.81
ref = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
probes = np.genfromtxt(sys.argv[3], delimiter=",", names=True)
for column, gauge in ((1, "left_wall"), (2, "right_wall")):
    series = probes[gauge + "_analytical"]
    late = probes["time"] >= 0.5
    order1 = np.interp(probes["time"], ref[:, 0], ref[:, column])
    err = np.max(np.abs(order1[late] - series[late])) / np.max(np.abs(series))
    print(f"order 1 against the linear series at the {gauge}: {100 * err:.3f} % of max|eta|")
    assert err < 0.005, err
L, d = 1.0, 0.5  # the §3.2 tank

# 2. A Stokes wave on the periodic core (wavelength 2 L, depth h = L / 2: kh = pi / 2).
h, kk = 0.5, math.pi / L
S = 1.0 / math.cosh(2 * kk * h)
for order, ka in ((4, 0.1), (1, 0.1)):
    tank = SwayingTank(L, h, 0.0, 1.0, order=order, modes=32)
    amp = ka / kk
    th, al, sh = kk * tank.x, 1.0 / math.tanh(kk * h), math.sinh(kk * h)
    w0 = math.sqrt(g * kk * math.tanh(kk * h))
    tank.eta = amp * np.cos(th) + kk * amp * amp / 4 * al * (3 * al * al - 1) * np.cos(2 * th)
    tank.phi = amp * w0 / kk * al * np.sin(th) + (3 / 8 * amp * amp * w0 * math.cosh(2 * kk * h) / sh**4 + amp * amp * w0 / 2) * np.sin(2 * th)
    dt = 2 * math.pi / w0 / 400
    times, phase = [], []
    for i in range(2400):  # six periods
        tank.step(dt)
        if i % 20 == 19:
            times.append(tank.t)
            phase.append(np.angle(np.fft.rfft(tank.eta)[1]))
    shift = -np.polyfit(times, np.unwrap(phase), 1)[0] / w0 - 1.0
    stokes = ka * ka * (2 + 7 * S * S) / (4 * (1 - S) ** 2)
    print(f"order {order}, ka = {ka}: omega / omega_0 - 1 = {shift:.5f}, third-order Stokes {stokes:.5f}")
    if order == 1:
        assert abs(shift) < 1e-6, shift
    else:
        assert abs(shift - stokes) < 0.05 * stokes, (shift, stokes)

# 3. The free first mode's energy.
tank = SwayingTank(L, d, 0.0, 1.0, order=4, modes=64)
tank.eta = tank.filter(0.05 * np.cos(math.pi * tank.x / L))
tank.phi = np.zeros_like(tank.eta)
cell = tank.x[1] - tank.x[0]
def energy():
    eta_t, _ = tank.rates(tank.t, tank.eta, tank.phi)
    return 0.5 * np.sum(tank.phi * eta_t) * cell + 0.5 * g * np.sum(tank.eta**2) * cell
e0 = energy()
for _ in range(2500):
    tank.step(0.002)
drift = energy() / e0 - 1.0
print(f"free first mode at 50 mm, 5 s: energy drift {drift:.2e}, left wall now {1e3 * tank.eta[0]:.2f} mm")
assert abs(drift) < 1e-6, drift
assert abs(tank.eta[0]) > 1e-3  # it moved
PY
# 4. Bad input; --compare on a constructed run record.
if /usr/bin/python3 "$tools/sloshing_nonlinear.py" --case "$cases/dam_break_lobovsky_h300.toml" 2> "$work/err.txt"; then
  echo "a dam-break case was accepted"; exit 1
else
  rc=$?; [ "$rc" = 2 ] || { echo "exit $rc, expected 2"; exit 1; }
fi
grep -q 'not a sloshing case' "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
# A flag given beside --case replaces the case's value: the same file as the tank given by flags.
/usr/bin/python3 "$tools/sloshing_nonlinear.py" --case "$cases/sloshing_zhang_s32.toml" --amplitude 0.005 --end 0.3 --out "$work/flag.csv" 2> /dev/null
/usr/bin/python3 "$tools/sloshing_nonlinear.py" --length 1 --depth 0.5 --amplitude 0.005 --omega-ratio 0.8 --end 0.3 --out "$work/bare.csv" 2> /dev/null
cmp "$work/flag.csv" "$work/bare.csv" || { echo "--amplitude beside --case was not used"; exit 1; }
# A case that gives omega as a ratio keeps the ratio in a tank of another length, as the solver
# does (omega = 0.8 omega_1 of the 2 m tank, not the 1 m tank's omega).
/usr/bin/python3 "$tools/sloshing_nonlinear.py" --case "$cases/sloshing_zhang_s32.toml" --length 2 --end 0.3 --out "$work/long_flag.csv" 2> /dev/null
/usr/bin/python3 "$tools/sloshing_nonlinear.py" --length 2 --depth 0.5 --amplitude 0.01 --omega-ratio 0.8 --end 0.3 --out "$work/long_bare.csv" 2> /dev/null
cmp "$work/long_flag.csv" "$work/long_bare.csv" || { echo "--length beside --case kept the 1 m tank's omega"; exit 1; }
mkdir -p "$work/run"
/usr/bin/python3 - "$work/linear.csv" "$work/run/probes.csv" <<'PY'
import sys
import numpy as np
ref = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
with open(sys.argv[2], "w") as f:
    f.write("time,left_wall,left_wall_analytical\n")
    for t, left in zip(ref[::10, 0], ref[::10, 1]):
        f.write(f"{t:.6f},{1.1 * left:.9g},{left:.9g}\n")
PY
/usr/bin/python3 "$tools/sloshing_nonlinear.py" --case "$cases/sloshing_zhang_s32.toml" --end 3 --order 1 --modes 64 --dt 0.002 --compare "$work/run" 2> /dev/null > "$work/out.txt"
cat "$work/out.txt"
# The constructed gauge is 1.1 times the order-1 solution: 10 % of its rms over its max against it
# (rms / max of the beating signal over 3 s: about 0.49).
awk '$1 == "left_wall" { exit !($2 > 4 && $2 < 6 && $2 == $3 && $3 == $4 && $5 < 0.01) }' "$work/out.txt" ||
  { echo "--compare: unexpected figures"; exit 1; }
echo "sloshing_nonlinear: ok"
