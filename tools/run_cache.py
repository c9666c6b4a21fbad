"""The key under which a report keeps a finished run for reuse: the run's options, and the bytes of
the program, of the case file and of every file an option names (a model). A rebuilt solver or an
edited case file therefore reruns the case instead of reporting a stale run; run_or_reuse() runs a
case unless its folder holds a finished run under the same key."""
import hashlib
import json
import os
import subprocess
import sys


def run_key(program, case_file, options):
    digest = hashlib.sha256()
    files = [program, case_file] + [v.split("=", 1)[1] for v in options if isinstance(v, str) and "=" in v]
    for path in files:
        if os.path.isfile(path):
            digest.update(path.encode())
            with open(path, "rb") as f:
                digest.update(hashlib.sha256(f.read()).digest())
    return f"{options!r}\n{digest.hexdigest()}"


def run_or_reuse(program, case_file, run_dir, options, env, marker):
    """Runs `program run case_file --out run_dir --quiet options` unless run_dir holds a run that
    finished (summary.json: "ok" or "diverged") under the same run_key, kept in run_dir/marker.
    Returns None for a reused run, else the exit code (0 finished, 3 diverged); any other exit code
    stops the report with the command and its error output."""
    summary = os.path.join(run_dir, "summary.json")
    marker_file = os.path.join(run_dir, marker)
    key = run_key(program, case_file, options)
    if os.path.isfile(summary) and os.path.isfile(marker_file) and open(marker_file).read() == key \
            and json.load(open(summary)).get("status") in ("ok", "diverged"):
        return None
    args = [program, "run", case_file, "--out", run_dir, "--quiet"] + options
    r = subprocess.run(args, env=env, stderr=subprocess.PIPE, text=True)
    if r.returncode not in (0, 3):
        sys.exit(f"error: {' '.join(args)} failed (exit {r.returncode}):\n{r.stderr}")
    with open(marker_file, "w") as f:
        f.write(key)
    return r.returncode
