"""The key under which a report keeps a finished run for reuse: the run's options, and the bytes of
the program, of the case file and of every file an option names (a model). A rebuilt solver or an
edited case file therefore reruns the case instead of reporting a stale run."""
import hashlib
import os


def run_key(program, case_file, options):
    digest = hashlib.sha256()
    files = [program, case_file] + [v.split("=", 1)[1] for v in options if isinstance(v, str) and "=" in v]
    for path in files:
        if os.path.isfile(path):
            digest.update(path.encode())
            with open(path, "rb") as f:
                digest.update(hashlib.sha256(f.read()).digest())
    return f"{options!r}\n{digest.hexdigest()}"
