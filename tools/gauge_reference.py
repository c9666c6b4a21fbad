"""Reads a gauge reference CSV (tools/sloshing_nonlinear.py --out): a header with a time column
and one column a gauge (and the first mode), in one place for the tools that take --reference."""
import numpy as np


def read_gauge_reference(path, cover=None, columns=()):
    """The CSV as a numpy structured array. Raises ValueError naming the problem when the file
    cannot be read, has no time column or fewer than two rows, lacks one of `columns`, or does not
    cover the times [t0, t1] of `cover`."""
    try:
        ref = np.genfromtxt(path, delimiter=",", names=True)
    except OSError as e:
        raise ValueError(str(e)) from None
    if ref.dtype.names is None or "time" not in ref.dtype.names or ref.size < 2:
        raise ValueError(f"{path}: needs a header with a time column and at least two rows")
    for name in columns:
        if name not in ref.dtype.names:
            raise ValueError(f"{path} has no {name} column (tools/sloshing_nonlinear.py --out writes it)")
    if cover is not None:
        t0, t1 = cover
        if t0 < ref["time"][0] - 1e-9 or t1 > ref["time"][-1] + 1e-9:
            raise ValueError(f"{path} covers t in [{ref['time'][0]:g}, {ref['time'][-1]:g}] s, not the run's [{t0:g}, {t1:g}] s")
    return ref
