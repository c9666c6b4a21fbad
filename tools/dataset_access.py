"""Shared by the tools that read a generated dataset (isph generate): Debian's h5py and numpy,
the error exit, and a split's file with the dataset's metadata."""
import json
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # Debian's python3-h5py and python3-numpy (scripts/install_deps.sh)
    print(f"error: {e.name} is missing; run this with /usr/bin/python3 after scripts/install_deps.sh", file=sys.stderr)
    sys.exit(2)


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def read_metadata(data):
    try:
        with open(os.path.join(data, "metadata.json")) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{data}: {e}")


def open_split(data, split):
    path = os.path.join(data, split + ".h5")
    try:
        return h5py.File(path, "r")
    except OSError as e:
        fail(f"{path}: {e}")
