#!/usr/bin/env bash
# The coarse (CI) version of the validation report: every case of the paper with ISPH, ISPH_CQ,
# ISPH_GNN (the shipped models) and the truncated-PPE baseline for a fraction of its duration, and
# the convergence studies at two spacings. The report and its figures must be written, every case
# must appear in the error table, and no full-PPE run may diverge.
set -eu
tools=$1; isph=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$tools/validation_report.py" --quick --isph "$isph" --out "$work/report" --threads 1 --convergence
report="$work/report/report.md"
test -f "$report"
for c in lobovsky_h300 sloshing_s32 solitary_s33 semicircle sloshing_baffle solitary_slope solitary_baffle; do
  grep -q "^| $c |" "$report" || { echo "case $c missing from the error table"; cat "$report"; exit 1; }
  for s in ISPH ISPH_CQ; do
    grep -q "^| $c | $s | ok |" "$report" || { echo "$c with $s did not finish"; cat "$report"; exit 1; }
  done
  ls "$work/report/$c/"*.png > /dev/null
done
grep "^| [a-z_0-9]* | ISPH_GNN |" "$report"
grep "^| [a-z_0-9]* | TRUNCATED_PPE |" "$report"
for study in sloshing_s32 solitary_s33; do
  grep -q "^| $study | [Ld]/dx = " "$report" && test -f "$work/report/convergence/convergence_$study.png" ||
    { echo "convergence study $study missing"; cat "$report"; exit 1; }
done
echo "ok"
