#!/usr/bin/env bash
# One model trained on two families together (`isph train --data A --data B`), a coarse dam break
# at dx = 0.04 m and a coarse sloshing tank at dx = 0.05 m:
#  1. the inputs are standardised with the statistics of both training splits together, as numpy
#     computes them from the two train.h5 files;
#  2. the record lists both datasets and gives the test error on each; the model, trained on two
#     spacings, has none of its own and takes the graph radius in the dataset's or the case's dx;
#  3. `isph model evaluate` on each family's test set gives that dataset's figures of the record;
#  4. the solver runs with it, warning at a spacing it was not trained at; the same dataset given
#     twice, and a dataset whose statistics have no counts to pool, are refused (exit 2);
#  5. with the frame's pressure scale (--pressure-scale frame) the scaled inputs are standardised
#     with their statistics over both training splits, as numpy computes them frame by frame; model
#     evaluate gives the record's figures on each family, the solver runs with the model, and the
#     PyTorch rebuild (tools/gnn_model.py) gives what `isph model predict` gives.
set -eu
isph=$1; cases=$2; tools=$(dirname "$0")/../tools
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cat > "$work/dam_break.toml" <<SPEC
[sweep]
base_case = "$cases/dam_break_zhang_s31.toml"
train_cases = 3
test_cases = 1
seed = 5
frames = 20
frame_interval = 0.012
dx = 0.04
[sweep.set]
"geometry.tank_length" = 1.7
[sweep.vary]
"geometry.column_height" = { range = [0.25, 0.5], times = "geometry.tank_length" }
SPEC
cat > "$work/sloshing.toml" <<SPEC
[sweep]
base_case = "$cases/sloshing_zhang_s32.toml"
train_cases = 3
test_cases = 1
seed = 6
frames = 20
frame_interval = 0.02
dx = 0.05
[sweep.vary]
"motion.amplitude" = [0.005, 0.015]
SPEC
"$isph" generate "$work/dam_break.toml" --out "$work/dam_break" --quiet
"$isph" generate "$work/sloshing.toml" --out "$work/sloshing" --quiet

# (one path with a trailing slash: the record still names it by its folder)
"$isph" train --data "$work/dam_break" --data "$work/sloshing/" --out "$work/joint.h5" --epochs 6 --batch-frames 4 --quiet
"$isph" model info "$work/joint.h5" > "$work/info.txt"
cat "$work/info.txt"
grep -q "^graph: r0 = 1.7 dx (trained on several spacings" "$work/info.txt" || { echo "the model should have no spacing of its own"; exit 1; }
grep -q '"dataset":"dam_break".*"dataset":"sloshing"' "$work/info.txt" || { echo "the record should list both datasets"; exit 1; }

# 1. The standardisation of the inputs, as numpy computes it over every fluid particle of both
# training splits (these coarse sweeps have no pressure outliers; metadata.json counts them):
# pooled, or (a second argument "frame") of the inputs scaled frame by frame by the frame's
# pressure scale, the rms of p_previous - p_s (at least 1e-3 of the largest p_s).
check_statistics() {
/usr/bin/python3 - "$work" "$1" "${2:-none}" <<'PY'
import json, sys
import h5py, numpy as np
work, info, scale = sys.argv[1:]
values = {k: [] for k in ("u_star", "v_star", "gamma", "p_previous_dynamic")}
for name in ("dam_break", "sloshing"):
    meta = json.load(open(f"{work}/{name}/metadata.json"))
    assert meta["normalisation"]["outliers"] == 0, f"{name}: outliers in the coarse sweep"
    with h5py.File(f"{work}/{name}/train.h5", "r") as f:
        for g in f.values():
            n = int(g.attrs["n_fluid"])
            for fr in range(g["p_dynamic"].shape[0]):
                p = g["p_previous_dynamic"][fr, :n].astype(np.float64)
                s = max(np.sqrt(np.mean(p * p)), 1e-3 * float(np.max(g["p_s"][fr, :n]))) if scale == "frame" else 1.0
                gamma = g["gamma"][fr, :n] * (meta["dx"] ** 2 / s if scale == "frame" else 1.0)
                values["u_star"].append(g["u_star"][fr, :n, 0]); values["v_star"].append(g["u_star"][fr, :n, 1])
                values["gamma"].append(gamma); values["p_previous_dynamic"].append(p / s)
printed = {}
for line in open(info):
    parts = line.strip().rstrip(",").split()
    if len(parts) == 3 and parts[0].rstrip(":") in values:
        printed[parts[0].rstrip(":")] = (float(parts[1].rstrip(",")), float(parts[2]))
for k, v in values.items():
    x = np.concatenate(v).astype(np.float64)
    mean, std = x.mean(), x.std()
    m, sd = printed[k]
    # model info prints 6 significant digits; the inputs are float32.
    assert abs(m - mean) <= 1e-4 * max(abs(mean), std), f"{k}: mean {m} against {mean} over both datasets ({scale})"
    assert abs(sd - std) <= 1e-4 * std, f"{k}: std {sd} against {std} over both datasets ({scale})"
    print(f"{k}: mean {m:.6g}, std {sd:.6g} ({scale}); numpy over both training splits {mean:.6g}, {std:.6g}")
PY
}

# 2-3. Each family's test set, scored by the inference engine at that dataset's dx, as the record
# of MODEL (its `model info` in INFO) has it: check_evaluate MODEL INFO.
check_evaluate() {
  for name in dam_break sloshing; do
    rec=$(grep "^  test_rel_l2_by_dataset: " "$2" | sed "s/.*\"$name\":\([0-9.e-]*\).*/\1/")
    pers=$(grep "^  test_persistence_rel_l2_by_dataset: " "$2" | sed "s/.*\"$name\":\([0-9.e-]*\).*/\1/")
    "$isph" model evaluate "$1" --data "$work/$name" > "$work/evaluate_$name.txt"
    cat "$work/evaluate_$name.txt"
    awk -v e="$rec" -v p="$pers" '{ for (i = 1; i <= NF; ++i) { if ($i == "surface") m = $(i + 1); if ($i == "persistence") q = $(i + 1) } }
      END { m += 0; q += 0; exit !(e > 0 && m > 0 && (m - e) ^ 2 <= (1e-3 * e) ^ 2 && (q - p) ^ 2 <= (1e-3 * p) ^ 2) }' "$work/evaluate_$name.txt" ||
      { echo "$name: model evaluate of $1 disagrees with the record ($rec, persistence $pers)"; exit 1; }
  done
}
check_statistics "$work/info.txt"
check_evaluate "$work/joint.h5" "$work/info.txt"

# 4. The solver runs with it: at one of its spacings without a warning, at a third one with a
# warning that names the spacings it was trained at.
for dx in 0.05 0.0625; do
  "$isph" run "$cases/sloshing_zhang_s32.toml" --set resolution.dx=$dx --set time.end=0.1 --set 'solver.pressure="gnn"' \
    --set "solver.model=\"$work/joint.h5\"" --out "$work/run_$dx" > "$work/run_$dx.log" 2>&1 || { cat "$work/run_$dx.log"; exit 1; }
done
if grep -q "was trained at dx" "$work/run_0.05.log"; then cat "$work/run_0.05.log"; echo "no spacing warning expected at dx 0.05"; exit 1; fi
grep -q "was trained at dx = 0.04, 0.05 m and this run has dx = 0.0625 m" "$work/run_0.0625.log" ||
  { cat "$work/run_0.0625.log"; echo "expected a warning naming the model's spacings"; exit 1; }

# 5. The frame's pressure scale.
"$isph" train --data "$work/dam_break" --data "$work/sloshing" --pressure-scale frame --out "$work/scaled.h5" --epochs 6 \
  --batch-frames 4 --quiet
"$isph" model info "$work/scaled.h5" > "$work/scaled_info.txt"
cat "$work/scaled_info.txt"
grep -q "^pressure scale: the frame's" "$work/scaled_info.txt" || { echo "model info should show the frame's pressure scale"; exit 1; }
grep -q "in units of its own pressure scale" "$work/scaled_info.txt" || { echo "the record should say how the loss is taken"; exit 1; }
check_statistics "$work/scaled_info.txt" frame
check_evaluate "$work/scaled.h5" "$work/scaled_info.txt"
for name in dam_break sloshing; do
  "$isph" model predict "$work/scaled.h5" --data "$work/$name" --split test --trajectory 00000 --frame 12 --out "$work/scaled_$name.csv"
  /usr/bin/python3 "$tools/gnn_model.py" "$work/scaled.h5" --data "$work/$name" --trajectory 00000 --frame 12 --compare "$work/scaled_$name.csv"
done
"$isph" run "$cases/sloshing_zhang_s32.toml" --set resolution.dx=0.05 --set time.end=0.1 --set 'solver.pressure="gnn"' \
  --set "solver.model=\"$work/scaled.h5\"" --out "$work/run_scaled" > "$work/run_scaled.log" 2>&1 || { cat "$work/run_scaled.log"; exit 1; }

set +e
"$isph" train --data "$work/sloshing" --data "$work/sloshing" --out "$work/twice.h5" --epochs 1 --quiet 2> "$work/twice.log"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "two datasets of the same name" "$work/twice.log" && [ ! -f "$work/twice.h5" ] ||
  { cat "$work/twice.log"; echo "expected a refusal, exit 2, no model"; exit 1; }
# A dataset whose statistics carry no counts cannot be pooled: refused, exit 2, no model.
cp -r "$work/sloshing" "$work/nocount"
/usr/bin/python3 - "$work/nocount/metadata.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for v in m["normalisation"].values():
    if isinstance(v, dict): v.pop("count", None)
json.dump(m, open(sys.argv[1], "w"))
PY
set +e
"$isph" train --data "$work/dam_break" --data "$work/nocount" --out "$work/nocount.h5" --epochs 1 --quiet 2> "$work/nocount.log"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "no count to pool" "$work/nocount.log" && [ ! -f "$work/nocount.h5" ] ||
  { cat "$work/nocount.log"; echo "expected a refusal of the dataset without counts, exit 2, no model"; exit 1; }
echo "ok"
