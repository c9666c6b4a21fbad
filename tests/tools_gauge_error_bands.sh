#!/usr/bin/env bash
# tools/gauge_error_bands.py on a constructed gauge record: a 0.7 Hz analytical wave of 50 mm, and
# a numerical one that adds 4 mm at 3 Hz and 2 mm at 6 Hz (whole periods over the 20 s record).
# The Eq. (23) error is then sqrt(4^2/2 + 2^2/2) / 50 = 6.32 %, all of it in the [2, 4) and
# [4, 10) Hz bands: 4/sqrt(2)/50 = 5.66 % and 2/sqrt(2)/50 = 2.83 %, none in [0.5, 1).
# A right-wall gauge whose error repeats the 3 Hz part and reverses the 6 Hz part correlates
# +1 and -1 with the left wall's in those bands (--correlate).
# By symmetry (--symmetry right_wall) the common 3 Hz part is the even part, 5.66 %, and the
# reversed 6 Hz part the odd part's error, 2.83 %, each in its own band of the table's last two
# columns (odd, even): [2, 4) Hz 0 and 5.66 %, [4, 10) Hz 2.83 and 0 %.
# Against a --reference that carries the common 3 Hz part (as a nonlinear solution carries the even
# harmonics), the [2, 4) band's difference and the even part's error vanish; a reference that ends
# before the run is refused.
# Also: a run directory without probes.csv and bad band edges each give one message and exit 1.
set -euo pipefail
tools=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/run"
/usr/bin/python3 - "$work/run/probes.csv" <<'PY'
import sys, numpy as np
t = np.arange(0, 2001) * 0.01
ana = 0.05 * np.sin(2 * np.pi * 0.7 * t)
num = ana + 0.004 * np.sin(2 * np.pi * 3 * t) + 0.002 * np.sin(2 * np.pi * 6 * t)
right_ana = -ana
right = right_ana + 0.004 * np.sin(2 * np.pi * 3 * t) - 0.002 * np.sin(2 * np.pi * 6 * t)
with open(sys.argv[1], "w") as f:
    f.write("time,left_wall,left_wall_analytical,right_wall,right_wall_analytical,left_wall_pressure\n")
    for row in zip(t, num, ana, right, right_ana, num):
        f.write(",".join(f"{v:.12g}" for v in row) + "\n")
PY
# The 2001st sample closes the 20th second; leave it out so that every wave has whole periods.
/usr/bin/python3 "$tools/gauge_error_bands.py" "$work/run" --gauge left_wall --t1 19.995 --correlate right_wall --symmetry right_wall > "$work/out.txt"
cat "$work/out.txt"
check() {  # label expected column
  got=$(awk -v l="$1" -v c="$3" 'index($0, l) == 3 {print $(c)}' "$work/out.txt")
  [ -n "$got" ] || { echo "no band $1 in the output"; exit 1; }
  awk -v g="$got" -v e="$2" 'BEGIN { exit !(g - e < 0.05 && e - g < 0.05) }' ||
    { echo "band $1: difference $got %, expected $2 %"; exit 1; }
}
grep -q 'Eq. (23) error 6.3[12] %' "$work/out.txt" || { echo "Eq. (23) error is not 6.32 %"; exit 1; }
check '[0.5, 1)' 0.00 5
check '[2, 4)' 5.66 5
check '[4, 10)' 2.83 5
check '[0.5, 1)' 70.71 3   # the analytical wave's rms, 50/sqrt(2) mm
check '[2, 4)' 1.00 6
check '[4, 10)' -1.00 6
check '[2, 4)' 0.00 7
check '[2, 4)' 5.66 8
check '[4, 10)' 2.83 7
check '[4, 10)' 0.00 8
grep -q "odd part's error 2.83 %, even part 5.66 %" "$work/out.txt" || { echo "the symmetry split is not 2.83 / 5.66 %"; exit 1; }
if /usr/bin/python3 "$tools/gauge_error_bands.py" "$work/run" --gauge left_wall --symmetry left_wall 2> "$work/err.txt"; then echo "a gauge that is not its mirror was accepted"; exit 1; fi
grep -q 'not opposite' "$work/err.txt"
awk 'index($0, "[0.5, 1)") == 3 { exit !($6 == "-") }' "$work/out.txt" || { echo "a band without error shows a correlation"; exit 1; }
/usr/bin/python3 - "$work/reference.csv" "$work/short.csv" <<'PY'
import sys, numpy as np
t = np.arange(0, 2001) * 0.01
even = 0.004 * np.sin(2 * np.pi * 3 * t)
ana = 0.05 * np.sin(2 * np.pi * 0.7 * t)
for path, n in ((sys.argv[1], len(t)), (sys.argv[2], 1000)):
    with open(path, "w") as f:
        f.write("time,left_wall,right_wall,centre\n")
        for row in zip(t[:n], ana[:n] + even[:n], -ana[:n] + even[:n], even[:n]):
            f.write(",".join(f"{v:.12g}" for v in row) + "\n")
PY
/usr/bin/python3 "$tools/gauge_error_bands.py" "$work/run" --gauge left_wall --t1 19.995 --symmetry right_wall --reference "$work/reference.csv" > "$work/out.txt"
cat "$work/out.txt"
check '[2, 4)' 0.00 5
grep -q "even part's error 0.00 %" "$work/out.txt" || { echo "the even part's error against the reference is not 0"; exit 1; }
if /usr/bin/python3 "$tools/gauge_error_bands.py" "$work/run" --reference "$work/short.csv" 2> "$work/err.txt"; then echo "a reference shorter than the run was accepted"; exit 1; fi
grep -q 'covers t in' "$work/err.txt"
mkdir -p "$work/empty"
if /usr/bin/python3 "$tools/gauge_error_bands.py" "$work/empty" 2> "$work/err.txt"; then echo "a run without probes.csv was accepted"; exit 1; fi
grep -q 'probes.csv does not exist' "$work/err.txt"
if /usr/bin/python3 "$tools/gauge_error_bands.py" "$work/run" --edges-hz 2,1 2> "$work/err.txt"; then echo "decreasing edges were accepted"; exit 1; fi
grep -q 'increasing' "$work/err.txt"
echo "gauge_error_bands: ok"
