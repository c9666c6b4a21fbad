#!/bin/bash
# tools/sloshing_modes.py, the first sloshing mode of a run against the linear and the nonlinear
# solution:
# 1. on the linear solution itself, the fit gives back the closed forms of the forced and the free
#    amplitude (src/analysis/sloshing_linear.hpp) within 0.5 %;
# 2. the nonlinear solution's first mode keeps the linear amplitudes within 2 %: at the §3.2
#    amplitude (k A about 0.08 for the first mode) the first correction to a mode's own amplitude
#    is of third order, (k A)^2 about 1 %;
# 3. on a coarse run (L/dx 25) the projection of the frames finds the first mode with its sign
#    and scale: F and G within 20 % of the linear ones (a sign, a factor 2 in the particles'
#    volume or the tank's displacement left in would fail), and its fitted frequency within 1 %;
# 4. --half-beats: fitted anew over each half beat, the linear solution's free frequency is omega_1
#    within 0.1 % and its F and G the closed forms within 0.5 % (the fit of a constant frequency
#    over a shorter window), the nonlinear solution's frequency its whole-run value within 0.2 %
#    (on the §3.2 case it varies by 0.08 % from one half beat to the next);
# 5. a case that is not a sloshing tank is refused with exit code 2.
set -euo pipefail
tools=$1
cases=$2
isph=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$isph" run "$cases/sloshing_zhang_s32.toml" --set resolution.dx=0.04 --set time.end=6.3 --set time.output_interval=0.05 \
  --out "$work/coarse" > /dev/null 2>&1
/usr/bin/python3 "$tools/sloshing_modes.py" "$work/coarse" --case "$cases/sloshing_zhang_s32.toml" --half-beats > "$work/out.txt"
cat "$work/out.txt"
/usr/bin/python3 - "$work/out.txt" <<'PY'
import math, sys
rows, halves = {}, {}
for line in open(sys.argv[1]):
    parts = line.split()
    if "/" in parts and parts[0] in ("linear", "nonlinear", "coarse"):
        k = parts.index("/")
        cells = (float(parts[k - 2]), float(parts[k - 1]), float(parts[k + 1]))  # frequency, F, G
        # The first table's rows come first; the half-beat table repeats the names.
        (halves if parts[0] in rows else rows)[parts[0]] = cells
        if parts[0] in halves:  # every half beat's triple: frequency, F, "/", G
            halves[parts[0]] = [(float(parts[i - 2]), float(parts[i - 1]), float(parts[i + 1])) for i, p in enumerate(parts) if p == "/"]
g, L, d, a = 9.81, 1.0, 0.5, 0.01
w1 = math.sqrt(g * math.pi / L * math.tanh(math.pi * d / L))
w = 0.8 * w1
b = 4 * L / math.pi ** 2
F = 1e3 * b * a * w ** 2 * w1 ** 2 / (g * (w1 ** 2 - w ** 2))
G = 1e3 * b * a * w * w1 ** 3 / (g * (w1 ** 2 - w ** 2))
print(f"closed forms: F {F:.3f} mm, G {G:.3f} mm")
lin, nonlin, run = rows["linear"], rows["nonlinear"], rows["coarse"]
assert abs(lin[1] / F - 1) < 0.005 and abs(lin[2] / G - 1) < 0.005 and abs(lin[0] - 1) < 1e-3, lin
assert abs(nonlin[1] / F - 1) < 0.02 and abs(nonlin[2] / G - 1) < 0.02, nonlin
assert abs(run[1] / F - 1) < 0.2 and abs(run[2] / G - 1) < 0.2 and abs(run[0] - 1) < 0.01, run
assert len(halves.get("linear", [])) >= 2 and len(halves.get("nonlinear", [])) >= 2 and len(halves.get("coarse", [])) >= 2, halves
for f, Fh, Gh in halves["linear"]:
    assert abs(f - 1) < 1e-3 and abs(Fh / F - 1) < 0.005 and abs(Gh / G - 1) < 0.005, halves["linear"]
for f, _, _ in halves["nonlinear"]:
    assert abs(f - nonlin[0]) < 2e-3, (halves["nonlinear"], nonlin)
PY
if /usr/bin/python3 "$tools/sloshing_modes.py" "$work/coarse" --case "$cases/dam_break_lobovsky_h300.toml" 2> "$work/err.txt"; then
  echo "a dam-break case was accepted"; exit 1
else
  rc=$?; [ "$rc" = 2 ] || { echo "exit $rc, expected 2"; exit 1; }
fi
grep -q 'not a sloshing case' "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
echo "sloshing_modes: ok"
