"""Noise measures of a probe signal sampled every step (the clean-pressure issue's definitions).

noise_index(t, p, width, t0, t1): rms(p - p_bar) / std(p_bar), p_bar the centred moving average of
p over `width` (0.05 s in a sloshing tank, 0.1 in t sqrt(g/H) for a dam break); only the samples
whose averaging window lies inside [t0, t1] count.
hf_rms(t, p, width, t0, t1): rms(p - p_bar) over the same samples, in the signal's own units.
"""
from plotting import np


def _moving_average(t, p, width, t0, t1):
    """The centred moving average of p over `width` at the samples whose window lies in [t0, t1]."""
    t = np.asarray(t, dtype=float)
    p = np.asarray(p, dtype=float)
    if len(t) < 3:
        raise ValueError("a noise measure needs a signal of at least three samples")
    dt = float(np.median(np.diff(t)))
    half = max(1, int(round(0.5 * width / dt)))
    c = np.concatenate([[0.0], np.cumsum(p)])
    idx = np.arange(half, len(p) - half)
    mean = (c[idx + half + 1] - c[idx - half]) / (2 * half + 1)
    keep = (t[idx] - half * dt >= t0 - 1e-9) & (t[idx] + half * dt <= t1 + 1e-9)
    if keep.sum() < 3:
        raise ValueError(f"no samples whose {width:g}-wide window lies inside [{t0:g}, {t1:g}]")
    return p[idx][keep], mean[keep]


def hf_rms(t, p, width, t0, t1):
    raw, mean = _moving_average(t, p, width, t0, t1)
    return float(np.sqrt(np.mean((raw - mean) ** 2)))


def noise_index(t, p, width, t0, t1):
    raw, mean = _moving_average(t, p, width, t0, t1)
    return float(np.sqrt(np.mean((raw - mean) ** 2)) / np.std(mean))

