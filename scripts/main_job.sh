#!/usr/bin/env bash
# The main job: builds, runs the Lobovsky H = 300 mm dam break to t sqrt(g/H) = 8 three times at the
# shipped dam-break model's spacing (dx = 0.01 m, H/dx = 30) -- with the PPE (ISPH_CQ), with the
# hybrid ISPH_GNN (the model's prediction, eight PPE-solver iterations after it, guarded) and with
# the network without Krylov iterations, its prediction smoothed by two Jacobi sweeps, a coarse-grid
# correction on cells of 8 dx and two more sweeps (docs/isph_gnn.md, "Coarse-grid correction": without the
# correction a field-wide pressure oscillation sets in after t sqrt(g/H) = 4.5) -- and plots
# sensor-1 pressure of all three against the experiment: out/dam_break_lobovsky_h300/sensor1.png.
# Extra arguments go to every run.
set -uo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh || exit 1
case=cases/dam_break_lobovsky_h300.toml
out=out/dam_break_lobovsky_h300
model=models/dam_break_s31.h5
common=(--set resolution.dx=0.01 --set solver.scheme=cq --set solver.model="$model")
rc=0
echo "== ISPH_CQ (PPE)"
./build/isph run "$case" --out "$out/ppe" "${common[@]}" --set solver.pressure=ppe "$@" || rc=$?
echo "== ISPH_GNN (hybrid: $model, corrected by 8 PPE-solver iterations, guarded by the PPE residual)"
./build/isph run "$case" --out "$out/hybrid" "${common[@]}" --set solver.pressure=hybrid "$@" || rc=$?
echo "== ISPH_GNN (gnn: $model, no Krylov iterations; 2 Jacobi sweeps, a coarse-grid correction and 2 sweeps after each prediction)"
./build/isph run "$case" --out "$out/gnn_relaxed" "${common[@]}" --set solver.pressure=gnn --set solver.relaxation_sweeps=4 \
  --set solver.coarse_correction=8 "$@" || rc=$?
if [ -f "$out/ppe/probes.csv" ] && [ -f "$out/hybrid/probes.csv" ] && [ -f "$out/gnn_relaxed/probes.csv" ]; then
  /usr/bin/python3 tools/plot_lobovsky.py --reference ../shared/reference --out "$out/sensor1.png" \
    "$out/ppe=ISPH_CQ (PPE)" "$out/hybrid=ISPH_GNN (hybrid)" "$out/gnn_relaxed=ISPH_GNN (network + sweeps and a coarse correction)" || rc=${rc:-1}
  /usr/bin/python3 - "$out" <<'PY' || rc=1
import json, sys
for name in ("ppe", "hybrid", "gnn_relaxed"):
    s = json.load(open(f"{sys.argv[1]}/{name}/summary.json"))
    print(f"{name}: {s['status']}, {s['steps']} steps in {s['wall_seconds']:.1f} s; pressure {s['pressure_seconds_per_step'] * 1e3:.2f} ms/step "
          f"({s['ppe_iterations_mean']:.1f} PPE-solver iterations); {s['gnn_steps']} steps by the network, {s['ppe_steps']} by the PPE ({s['guard_fallbacks']} guard fallbacks)")
PY
fi
exit $rc
