#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
cd build
# One OpenMP thread per test, as many tests at once as there are cores. Tests run side by side
# with two threads each oversubscribe the cores, and OpenMP's spinning barriers then slow every
# test several times (measured here: the suite took 96 s this way against 359 s with two threads
# per test, and on a loaded CI machine 2195 s with one timeout). The tests that compare thread
# counts set their own.
jobs=$(nproc)  # before the export: nproc honours OMP_NUM_THREADS
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
ctest --output-on-failure -j"$jobs"
