#!/usr/bin/env bash
# The data-to-model chain on a few coarse dam breaks:
#  1. `isph generate` killed after its first trajectory and rerun gives the same train.h5, test.h5
#     and metadata.json, byte for byte, as an uninterrupted run; a folder of another sweep is refused;
#  2. `isph train` for a few epochs gives a model whose test error on p - p_s is below both trivial
#     baselines, predicting zero (relative error 1) and the previous step's p - p_s;
#  3. a training run killed after a checkpoint and resumed ends with the same metrics;
#  4. `isph model info` prints the record, `isph model evaluate` scores the test set as the training
#     log did, and the Python rebuild of the network (tools/gnn_model.py, PyTorch) reproduces the
#     C++ inference engine on a test frame; tools/dataset_persistence.py gives model evaluate's
#     persistence;
#  5. the solver runs with that model in every pressure mode (tests/gnn_modes.sh), and refuses model
#     files that are not one or were trained for other inputs.
set -eu
isph=$1; cases=$2; tools=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cat > "$work/spec.toml" <<SPEC
[sweep]
base_case = "$cases/dam_break_zhang_s31.toml"
train_cases = 5
test_cases = 2
seed = 11
frames = 30
frame_interval = 0.012
dx = 0.04
[sweep.set]
"geometry.tank_length" = 1.7
[sweep.vary]
"geometry.column_height" = { range = [0.25, 0.5], times = "geometry.tank_length" }
"geometry.column_width" = { range = [0.2, 0.4], times = "geometry.tank_length" }
SPEC

"$isph" generate "$work/spec.toml" --out "$work/full" --quiet
"$isph" generate "$work/spec.toml" --out "$work/killed" --quiet &
pid=$!
for _ in $(seq 1 1200); do
  if ls "$work/killed/trajectories/"*.h5 >/dev/null 2>&1; then break; fi
  sleep 0.02
done
kill -KILL $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
if [ -f "$work/killed/metadata.json" ]; then echo "generate finished before it could be killed"; exit 1; fi
test ! -f "$work/killed/train.h5"
"$isph" generate "$work/spec.toml" --out "$work/killed" 2> "$work/resume.log"
grep -q "finished earlier" "$work/resume.log" || { cat "$work/resume.log"; echo "the rerun did not skip the finished trajectory"; exit 1; }
for f in train.h5 test.h5 metadata.json; do cmp "$work/full/$f" "$work/killed/$f"; done
test ! -d "$work/killed/trajectories"
echo "resumed generate identical to the uninterrupted one"

# Another sweep into the same folder is refused, and nothing there changes.
set +e
"$isph" generate "$work/spec.toml" --out "$work/full" --set sweep.seed=12 --quiet 2> "$work/other.log"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "holds another sweep" "$work/other.log" || { cat "$work/other.log"; echo "expected a refusal, exit 2"; exit 1; }
cmp "$work/full/train.h5" "$work/killed/train.h5"

# 60 epochs: the pressure of the current solver changes less from step to step, so the
# previous-step baseline is stronger (0.077 on this test set, 0.090 before the density error was
# measured against the rest density under the surface) and 30 epochs only tie with it.
train=(--data "$work/full" --epochs 60 --lr-step 24 --batch-frames 4 --target increment --quiet)
"$isph" train "${train[@]}" --out "$work/model/full.h5"
"$isph" model info "$work/model/full.h5" > "$work/info.txt"
cat "$work/info.txt"
metric() { grep "^  $1: " "$work/info.txt" | head -n1 | awk '{print $2}'; }
err=$(metric test_rel_l2); persistence=$(metric test_persistence_rel_l2)
echo "test relative L2 error of p - p_s: model $err, previous-step baseline $persistence, zero baseline 1"
awk -v e="$err" -v p="$persistence" 'BEGIN { exit !(e < p && e < 1.0) }' || { echo "the model does not beat both baselines"; exit 1; }
head -n1 "$work/model/full.training.csv" | grep -q "^epoch,train_loss,test_loss,test_rel_l2"
# `isph model evaluate` scores with the inference engine what the trainer scored with libtorch: the
# same figures up to float32 rounding in two different orders of summation (1e-3 relative).
"$isph" model evaluate "$work/model/full.h5" --data "$work/full" > "$work/evaluate.txt"
cat "$work/evaluate.txt"
awk -v e="$err" -v p="$persistence" '{ for (i = 1; i <= NF; ++i) { if ($i == "surface") m = $(i + 1); if ($i == "persistence") q = $(i + 1) } }
  END { m += 0; q += 0; exit !(m > 0 && q > 0 && (m - e) ^ 2 <= (1e-3 * e) ^ 2 && (q - p) ^ 2 <= (1e-3 * p) ^ 2) }' "$work/evaluate.txt" ||
  { echo "model evaluate disagrees with the training record ($err, $persistence)"; exit 1; }
# tools/dataset_persistence.py, a second implementation of the persistence baseline (numpy, the
# same outlier rule), gives model evaluate's figure as its ratio of sums over the test frames.
/usr/bin/python3 "$tools/dataset_persistence.py" "$work/full" --split test > "$work/persistence.txt"
cat "$work/persistence.txt"
summed=$(sed -n 's/.*; summed \([0-9.]*\)$/\1/p' "$work/persistence.txt")
q=$(awk '{ for (i = 1; i <= NF; ++i) if ($i == "persistence") print $(i + 1) }' "$work/evaluate.txt")
awk -v s="$summed" -v q="$q" 'BEGIN { exit !(s > 0 && (s - q) ^ 2 <= (1e-3 * q + 5e-5) ^ 2) }' ||
  { echo "dataset_persistence.py's summed persistence $summed disagrees with model evaluate's $q"; exit 1; }
set +e
"$isph" model evaluate "$work/model/full.h5" --data "$work/full" --split validation 2> "$work/split.log"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "split must be train or test" "$work/split.log" || { cat "$work/split.log"; echo "expected a refusal of the split, exit 2"; exit 1; }
test "$(wc -l < "$work/model/full.training.csv")" -eq 61

# Kill a training run once it has checkpointed, resume it: the same final metrics.
"$isph" train "${train[@]}" --out "$work/model/killed.h5" &
pid=$!
for _ in $(seq 1 3000); do
  if [ -f "$work/model/killed.checkpoint" ] && [ "$(wc -l < "$work/model/killed.training.csv" 2>/dev/null || echo 0)" -ge 4 ]; then break; fi
  sleep 0.02
done
kill -KILL $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
test ! -f "$work/model/killed.h5" || { echo "training finished before it could be killed"; exit 1; }
"$isph" train "${train[@]}" --out "$work/model/killed.h5" --resume
"$isph" model info "$work/model/killed.h5" | sed -n '/^metrics:/,/^command:/p' | grep -v "^command" > "$work/m2.txt"
sed -n '/^metrics:/,/^command:/p' "$work/info.txt" | grep -v "^command" > "$work/m1.txt"
diff "$work/m1.txt" "$work/m2.txt"
cmp "$work/model/full.training.csv" "$work/model/killed.training.csv" || {
  # Only the seconds column may differ.
  diff <(cut -d, -f1-6 "$work/model/full.training.csv") <(cut -d, -f1-6 "$work/model/killed.training.csv"); }
echo "resumed training identical to the uninterrupted one"

# The Python rebuild agrees with the C++ inference engine.
"$isph" model predict "$work/model/full.h5" --data "$work/full" --trajectory 00001 --frame 20 --out "$work/predict.csv"
/usr/bin/python3 "$tools/gnn_model.py" "$work/model/full.h5" --data "$work/full" --trajectory 00001 --frame 20 \
  --compare "$work/predict.csv" --tolerance 1e-5

bash "$(dirname "$0")/gnn_modes.sh" "$isph" "$cases" "$work/model/full.h5" "$work/modes"

# A model file that is not one is refused with exit 2, naming the file.
echo "not a model" > "$work/bad.h5"
set +e
"$isph" model info "$work/bad.h5" 2> "$work/bad.log"; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "bad.h5" "$work/bad.log" || { cat "$work/bad.log"; exit 1; }
echo "ok"
