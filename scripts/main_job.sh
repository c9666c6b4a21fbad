#!/usr/bin/env bash
# The main job: builds, runs the Lobovsky H = 300 mm dam break at H/dx = 60 to t sqrt(g/H) = 8,
# and plots sensor-1 pressure against the experiment (out/dam_break_lobovsky_h300/sensor1.png).
set -uo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh || exit 1
out=out/dam_break_lobovsky_h300
./build/isph run cases/dam_break_lobovsky_h300.toml --out "$out" "$@"
rc=$?
if [ -f "$out/probes.csv" ]; then
  /usr/bin/python3 tools/plot_lobovsky.py "$out" ../shared/reference "$out/sensor1.png" || rc=${rc:-1}
fi
exit $rc
