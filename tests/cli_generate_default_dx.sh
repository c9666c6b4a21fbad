#!/usr/bin/env bash
# A sweep spec without `dx` generates its data at the base case's resolution.dx, metadata.json
# says so (and where the value came from), and an explicit sweep.dx still overrides it.
set -eu
isph=$1; cases=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
base="$cases/sloshing_zhang_s32.toml"
base_dx=$(sed -n '/^\[resolution\]/,/^\[/s/^dx *= *\([0-9.eE+-]*\).*/\1/p' "$base")
[ -n "$base_dx" ] || { echo "no resolution.dx in $base"; exit 1; }
cat > "$work/spec.toml" <<SPEC
[sweep]
base_case = "$base"
train_cases = 1
test_cases = 1
seed = 3
frames = 2
frame_interval = 0.01
[sweep.vary]
"motion.amplitude" = [0.005, 0.015]
SPEC
# check DIR DX SOURCE: metadata.json and every trajectory of DIR were made at spacing DX.
check() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import json, sys, h5py
d, dx, source = sys.argv[1], float(sys.argv[2]), sys.argv[3]
m = json.load(open(f"{d}/metadata.json"))
assert m["dx"] == dx and m["dx_source"] == source, (m["dx"], m["dx_source"], dx, source)
for split in ("train", "test"):
    with h5py.File(f"{d}/{split}.h5", "r") as f:
        def visit(name, obj):
            if "dx" in obj.attrs:
                assert obj.attrs["dx"] == dx, (split, name, obj.attrs["dx"], dx)
                visit.count += 1
        visit.count = 0
        f.visititems(visit)
        assert visit.count > 0, f"{split}.h5 records no trajectory's dx"
print(f"{d}: dx = {dx} from {source}")
PY
}
"$isph" generate "$work/spec.toml" --out "$work/default" --quiet
check "$work/default" "$base_dx" "base case resolution.dx"
"$isph" generate "$work/spec.toml" --out "$work/explicit" --set sweep.dx=0.025 --quiet
check "$work/explicit" 0.025 "sweep.dx"
