#!/usr/bin/env bash
# The pressure modes with a trained model (MODEL, trained at dx = 0.04 m on dam breaks by
# cli_generate_train.sh), on a dam break of the same family at the same dx:
#  - "gnn": the network gives the pressure from gnn_start on, the run stays stable and keeps its
#    volume, and summary.json counts the steps of each kind;
#  - "hybrid" with the default guard and no correction iterations: the network takes steps, and
#    the guard keeps the total energy from growing (the unguarded network adds energy after the
#    impact);
#  - "hybrid" with an unreachable guard_residual: every network step falls back to the PPE, which
#    then gives the PPE run's pressure to within its tolerance (same sensor pressure);
#  - "gnn_warmstart": the PPE converges every step from the prediction;
#  - "gnn" with correction_iterations: the few PPE-solver iterations after each prediction keep
#    the total energy from growing, which the uncorrected network does not;
#  - "gnn" with relaxation_sweeps: four Jacobi sweeps after each prediction do the same;
#  - "ppe_truncated" allowed as many iterations as the PPE: the PPE run itself, to the last bit;
#    with none (K = 0), the previous step's pressure reused: no fluid particle off the free
#    surface changes its pressure on any of its steps;
#  - model files that are missing, not HDF5, or trained for other inputs: exit 2, the file named,
#    no output written.
set -eu
isph=$1; cases=$2; model=$3; work=$4
mkdir -p "$work"
base=(run "$cases/dam_break_zhang_s31.toml" --set resolution.dx=0.04 --set geometry.tank_length=1.7
      --set geometry.column_width=0.5 --set geometry.column_height=0.6 --set solver.scheme=cq
      --set time.end=0.6 --set solver.model="$model" --set solver.gnn_start=0.2 --quiet)
summary() { /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(' '.join(str(j[k]) for k in sys.argv[2:]))" "$@"; }
# The largest total energy of a run over its initial one (diagnostics.csv).
growth() { /usr/bin/python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(max(float(x[\"total_energy\"]) for x in r) / float(r[0][\"total_energy\"]))" "$1"; }

"$isph" "${base[@]}" --set solver.pressure=ppe --out "$work/ppe"
"$isph" "${base[@]}" --set solver.pressure=gnn --out "$work/gnn"
"$isph" "${base[@]}" --set solver.pressure=hybrid --set solver.correction_iterations=0 --out "$work/guarded" 2> /dev/null
"$isph" "${base[@]}" --set solver.pressure=hybrid --set solver.guard_residual=1e-12 --out "$work/hybrid" 2> "$work/hybrid.log"
"$isph" "${base[@]}" --set solver.pressure=gnn_warmstart --out "$work/warm"
"$isph" "${base[@]}" --set solver.pressure=gnn --set solver.correction_iterations=8 --out "$work/corrected"
"$isph" "${base[@]}" --set solver.pressure=gnn --set solver.relaxation_sweeps=4 --out "$work/relaxed"
"$isph" "${base[@]}" --set solver.pressure=ppe_truncated --set solver.correction_iterations=2000 --out "$work/truncated"
"$isph" "${base[@]}" --set solver.pressure=ppe_truncated --set solver.correction_iterations=0 --set time.end=0.3 --out "$work/truncated0"

read -r steps gnn ppe fallbacks mode <<< "$(summary "$work/gnn/summary.json" steps gnn_steps ppe_steps guard_fallbacks pressure_mode)"
dt=$(summary "$work/gnn/summary.json" dt)
# Steps before gnn_start = 0.2 s use the PPE: t_{n+1} = (n + 1) dt < 0.2 - dt / 2.
before=$(awk -v dt="$dt" 'BEGIN { n = 0; while ((n + 1) * dt < 0.2 - 0.5 * dt) n++; print n }')
echo "gnn: $steps steps, $gnn by the network, $ppe by the PPE ($before before gnn_start), $fallbacks fallbacks"
[ "$mode" = gnn ] && [ "$ppe" -eq "$before" ] && [ "$gnn" -eq $((steps - before)) ] && [ "$fallbacks" -eq 0 ] ||
  { echo "the gnn run's step counts are wrong"; exit 1; }
read -r status volume <<< "$(summary "$work/gnn/summary.json" status volume_error_max)"
# The PPE keeps the volume of this case within a few per cent at dx = 0.04 (the regression tests);
# a network pressure that lets particles bunch or fly apart shows as a larger change.
awk -v v="$volume" -v s="$status" 'BEGIN { exit !(s == "ok" && v < 0.05) }' || { echo "gnn run: status $status, volume error $volume"; exit 1; }
grep -q "pressure_source,gnn_residual" "$work/gnn/diagnostics.csv"
# Before the impact (t < 0.4 s) the flow is gravity-driven: a pressure within the model's test
# error (about 10 %) moves the front by far less than that; 2 % of the PPE's front is a loose bound.
/usr/bin/python3 - "$work/ppe/diagnostics.csv" "$work/gnn/diagnostics.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
worst = max(abs(float(x["front_x"]) - float(y["front_x"])) / float(x["front_x"])
            for x, y in zip(a, b) if float(x["time"]) < 0.4)
print(f"gnn vs PPE before the impact: front differs by at most {100 * worst:.2f} %")
sys.exit(0 if worst < 0.02 else 1)
PY

# A dam break loses energy. At this coarse dx the PPE's discretisation lets the total rise by
# about 1.6 % before the impact; the guarded hybrid may exceed the PPE run's largest total energy
# by at most 1 % of the initial (the unguarded network adds about 15 % after the impact).
read -r gnn fallbacks <<< "$(summary "$work/guarded/summary.json" gnn_steps guard_fallbacks)"
e_ppe=$(growth "$work/ppe/diagnostics.csv"); e_gnn=$(growth "$work/gnn/diagnostics.csv")
e_guarded=$(growth "$work/guarded/diagnostics.csv")
echo "largest total energy over the initial: PPE $e_ppe, hybrid (default guard: $gnn network steps, $fallbacks fallbacks) $e_guarded, unguarded gnn $e_gnn"
awk -v g="$e_guarded" -v p="$e_ppe" -v n="$gnn" 'BEGIN { exit !(g < p + 0.01 && n > 0) }' || { echo "the guarded hybrid gains energy"; exit 1; }

read -r gnn ppe fallbacks <<< "$(summary "$work/hybrid/summary.json" gnn_steps ppe_steps guard_fallbacks)"
echo "hybrid with an unreachable guard: $gnn network steps, $ppe PPE steps, $fallbacks fallbacks"
[ "$gnn" -eq 0 ] && [ "$fallbacks" -eq $((steps - before)) ] || { echo "every network step should have fallen back"; exit 1; }
grep -q "^guard: step" "$work/hybrid.log" || { echo "fallbacks were not logged"; exit 1; }
# Solved to the same tolerance (1e-6) from another initial guess, the flow is the PPE run's until
# its own sensitivity amplifies the differences: the kinetic energy agrees closely to the end.
/usr/bin/python3 - "$work/ppe/diagnostics.csv" "$work/hybrid/diagnostics.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
pairs = [(float(x["kinetic_energy"]), float(y["kinetic_energy"])) for x, y in zip(a, b)]
scale = max(p for p, _ in pairs)
worst = max(abs(p - q) for p, q in pairs) / scale
print(f"hybrid-with-fallbacks vs PPE: kinetic energy differs by at most {worst:.2e} of its largest value")
sys.exit(0 if len(a) == len(b) and worst < 1e-3 else 1)
PY

read -r unconverged gnn ppe <<< "$(summary "$work/warm/summary.json" ppe_unconverged_steps gnn_steps ppe_steps)"
[ "$unconverged" -eq 0 ] && [ "$gnn" -eq 0 ] && [ "$ppe" -eq "$steps" ] || { echo "gnn_warmstart: $unconverged unconverged, $gnn network steps"; exit 1; }
echo "gnn_warmstart: the PPE converged every step"

# Eight iterations of the PPE solver after each prediction remove the particle-scale residual the
# network leaves: the unguarded, corrected network may then exceed the PPE run's largest total
# energy by at most 1 % of the initial, the bound the guard meets above.
read -r gnn iterations <<< "$(summary "$work/corrected/summary.json" gnn_steps ppe_iterations_mean)"
e_corrected=$(growth "$work/corrected/diagnostics.csv")
echo "largest total energy over the initial: PPE $e_ppe, gnn with 8 correction iterations $e_corrected ($gnn network steps, $iterations iterations a step), uncorrected gnn $e_gnn"
awk -v c="$e_corrected" -v p="$e_ppe" -v n="$gnn" 'BEGIN { exit !(c < p + 0.01 && n > 0) }' || { echo "the corrected gnn gains energy"; exit 1; }
# Four Jacobi sweeps (no Krylov iterations) smooth the same particle-scale residual: the same bound.
read -r gnn sweeps <<< "$(summary "$work/relaxed/summary.json" gnn_steps relaxation_sweeps)"
e_relaxed=$(growth "$work/relaxed/diagnostics.csv")
echo "largest total energy over the initial: gnn with $sweeps Jacobi sweeps $e_relaxed ($gnn network steps)"
awk -v c="$e_relaxed" -v p="$e_ppe" -v n="$gnn" -v s="$sweeps" 'BEGIN { exit !(c < p + 0.01 && n > 0 && s == 4) }' || { echo "the relaxed gnn gains energy"; exit 1; }
# ppe_truncated takes over at gnn_start from the previous pressure, as the PPE does; allowed the
# PPE's max_iterations it stops at the PPE's tolerance, so the runs must agree bit for bit.
read -r mode ppe <<< "$(summary "$work/truncated/summary.json" pressure_mode ppe_steps)"
[ "$mode" = ppe_truncated ] && [ "$ppe" -eq "$steps" ] && cmp -s "$work/ppe/probes.csv" "$work/truncated/probes.csv" ||
  { echo "ppe_truncated with the PPE's iteration limit differs from the PPE run"; exit 1; }
echo "ppe_truncated (2000 iterations): the PPE run's probes to the last bit"
# With K = 0 the persistence (the change of the pressure off the free surface over the step) is
# exactly 0 on every truncated step (pressure_source 4), and the steps before gnn_start solve.
/usr/bin/python3 - "$work/truncated0/diagnostics.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["pressure_source"] not in ("", None)]
frozen = [float(r["persistence"]) for r in rows if r["pressure_source"] == "4"]
solved = [float(r["persistence"]) for r in rows if r["pressure_source"] == "0" and float(r["time"]) > 0]
print(f"ppe_truncated, K = 0: {len(frozen)} steps reusing the pressure, largest persistence {max(frozen, default=-1):.3g}; "
      f"{len(solved)} solved steps before gnn_start, largest {max(solved, default=0):.3g}")
sys.exit(0 if frozen and max(frozen) == 0.0 and solved and max(solved) > 0.0 else 1)
PY

# Model files that cannot be used.
echo "not a model" > "$work/not_a_model.h5"
/usr/bin/python3 - "$model" "$work/other_inputs.h5" <<'PY'
import shutil, sys, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    f.attrs["inputs"] = "u_star,v_star,gamma,density"
PY
for case in "missing.h5:no such file" "not_a_model.h5:not an HDF5 file" "other_inputs.h5:the model's inputs are"; do
  file=${case%%:*}; pattern=${case#*:}
  set +e
  "$isph" "${base[@]}" --set solver.pressure=hybrid --set solver.model="$work/$file" --out "$work/bad_$file" 2> "$work/bad.log"; rc=$?
  set -e
  [ $rc -eq 2 ] && grep -q "$file" "$work/bad.log" && grep -q "$pattern" "$work/bad.log" && [ ! -e "$work/bad_$file" ] ||
    { echo "model $file: exit $rc, expected 2 naming the file and '$pattern', no output"; cat "$work/bad.log"; exit 1; }
  echo "ok   $file: $(head -n1 "$work/bad.log")"
done
