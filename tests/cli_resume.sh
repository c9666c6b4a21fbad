#!/usr/bin/env bash
# A run killed with SIGKILL and resumed with --resume ends with the same probes.csv,
# diagnostics.csv, particles.pvd and last frame, to the last bit, as an uninterrupted run:
#  1. with no checkpoint key (the default: a checkpoint every 300 s of wall clock), killed at about
#     60 % of its steps, before its first checkpoint: the resume starts from the beginning;
#  2. with the wall-clock interval shortened so that checkpoints are written, at steps that differ
#     from run to run: the resume continues from the last one;
#  3. with checkpoints every time.checkpoint_interval of simulated time;
#  4. with the AMG linear solver, whose hierarchy is kept over several steps: its checkpoints wait
#     for a rebuild, so that the resume matches too.
# And --resume of a finished run says so, exits 0 and leaves its outputs as they were.
set -eu
isph=$1; cases=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
base=("$cases/dam_break_martin_moyce.toml" --quiet --set time.end=0.2 --set resolution.dx=0.005)

now() { date +%s.%N; }
calc() { awk "BEGIN { print $1 }"; }
same_outputs() {  # the two run folders hold the same outputs, to the last bit
  cmp "$1/probes.csv" "$2/probes.csv"
  cmp "$1/diagnostics.csv" "$2/diagnostics.csv"
  cmp "$1/particles.pvd" "$2/particles.pvd"
  local last; last=$(ls "$1/frames" | tail -n1)
  cmp "$1/frames/$last" "$2/frames/$last"
  grep -q '"status": "ok"' "$2/summary.json"
}

# The uninterrupted run, timed: the kills below aim at 60 % of its wall time.
t0=$(now)
"$isph" run "${base[@]}" --out "$work/full"
kill_after=$(calc "0.6 * ($(now) - $t0)")

reference="$work/full"  # the uninterrupted run the resumed ones must match

# kill_and_resume NAME NEEDS_CHECKPOINT ARGS...: runs, kills it with SIGKILL at 60 % of the full
# run's time (later, if a checkpoint is needed and none is there yet), resumes, compares.
kill_and_resume() {
  local name=$1 needs=$2; shift 2
  local out="$work/$name"
  "$isph" run "$@" --out "$out" &
  local pid=$!
  sleep "$kill_after"
  if [ "$needs" = yes ]; then
    for _ in $(seq 1 600); do [ -f "$out/checkpoint.bin" ] && break; sleep 0.02; done
  fi
  kill -KILL $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  if [ -f "$out/summary.json" ]; then
    echo "$name: the run finished before it could be killed: this test needs a longer run"; exit 1
  fi
  "$isph" run "$@" --out "$out" --resume 2> "$work/$name.log" || { cat "$work/$name.log"; exit 1; }
  cat "$work/$name.log"
  if [ "$needs" = yes ]; then
    grep -q "resuming" "$work/$name.log" || { echo "$name: did not resume from a checkpoint"; exit 1; }
  fi
  same_outputs "$reference" "$out"
  echo "$name: resumed run identical to the uninterrupted one"
}

# 1. The defaults.
kill_and_resume default no "${base[@]}"
grep -q "no checkpoint yet" "$work/default.log" || { echo "default: expected a resume from the beginning"; exit 1; }
# 2. Checkpoints by wall clock, every 0.2 s.
kill_and_resume wall_clock yes "${base[@]}" --set time.checkpoint_wall_interval=0.2
# 3. Checkpoints by simulated time.
kill_and_resume simulated_time yes "${base[@]}" --set time.checkpoint_interval=0.02
# 4. AMG, checkpoints by simulated time at steps that fall between two rebuilds of its hierarchy
#    (every 7 solves; 0.0115 s is 23 steps).
amg=(--set 'solver.linear_solver="amg"' --set solver.amg_setup_interval=7)
"$isph" run "${base[@]}" "${amg[@]}" --out "$work/full_amg"
reference="$work/full_amg"
kill_and_resume amg yes "${base[@]}" "${amg[@]}" --set time.checkpoint_interval=0.0115
reference="$work/full"

# A finished run: --resume says so, exits 0, and touches nothing.
before=$(cd "$work/full" && find . -type f -exec sha256sum {} + | sort)
"$isph" run "${base[@]}" --out "$work/full" --resume 2> "$work/finished.log"
cat "$work/finished.log"
grep -q "finished already" "$work/finished.log"
after=$(cd "$work/full" && find . -type f -exec sha256sum {} + | sort)
[ "$before" = "$after" ] || { echo "resume of a finished run changed its outputs"; exit 1; }
test ! -f "$work/full/checkpoint.bin"
echo "resume of a finished run: nothing to do, outputs untouched"
