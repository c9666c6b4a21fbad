#!/usr/bin/env bash
# A run killed with SIGKILL and resumed from its last checkpoint ends with the same probes.csv
# and diagnostics.csv, to the last bit, as an uninterrupted run.
set -eu
isph=$1; cases=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
args=("$cases/dam_break_martin_moyce.toml" --quiet --set time.end=0.12 --set time.checkpoint_interval=0.02
      --set resolution.dx=0.005)
"$isph" run "${args[@]}" --out "$work/full"
"$isph" run "${args[@]}" --out "$work/killed" &
pid=$!
# Kill it once a checkpoint exists and it has gone on past it.
for _ in $(seq 1 600); do
  if [ -f "$work/killed/checkpoint.bin" ] && [ "$(wc -l < "$work/killed/probes.csv")" -gt 70 ]; then break; fi
  sleep 0.05
done
kill -KILL $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
if [ -f "$work/killed/summary.json" ] && grep -q '"ok"' "$work/killed/summary.json"; then
  echo "the run finished before it could be killed: this test needs a longer run"; exit 1
fi
test -f "$work/killed/checkpoint.bin"
"$isph" run "${args[@]}" --out "$work/killed" --resume
cmp "$work/full/probes.csv" "$work/killed/probes.csv"
cmp "$work/full/diagnostics.csv" "$work/killed/diagnostics.csv"
cmp "$work/full/particles.pvd" "$work/killed/particles.pvd"
last=$(ls "$work/full/frames" | tail -n1)
cmp "$work/full/frames/$last" "$work/killed/frames/$last"
grep -q '"status": "ok"' "$work/killed/summary.json"
echo "resumed run identical to the uninterrupted one"
