#!/usr/bin/python3
"""The persistence baseline of a generated dataset, as the clean-pressure issue defines it.

Per frame: ||p^{n+1} - p^n|| / ||p^{n+1} - p_s^{n+1}|| over the fluid particles off the free surface
(in the dataset: p_dynamic - p_previous_dynamic against p_dynamic), leaving out the pressure
outliers the trainer leaves out (either value above 20 times the frame's largest p_s,
src/dataset/dataset_file.hpp). Printed per split:
- the mean of that ratio over the frames (the issue's "averaged over a run's steps"; the frames
  sample the steps), its median and 90th percentile;
- the ratio of the sums over the frames (what the training log and `isph model evaluate` call
  persistence; large-change frames dominate it);
- the mean by quarter of the frame range;
- where the change lies: the share of |p^{n+1} - p^n|^2 on particles within 2 dx of a
  free-surface particle, within 2 dx of a wall (and not of the surface), and in the rest (the
  bulk), averaged over the frames and over the sums;
- the draws whose mean ratio is largest.

  /usr/bin/python3 tools/dataset_persistence.py data/dam_break_s31 [--split test|train|both]
"""
import argparse
import sys

from dataset_access import fail, np, open_split, read_metadata


OUTLIER_HEADS = 20.0  # kOutlierHeads in src/dataset/dataset_file.hpp


def near_surface(pos, surface, interior, radius):
    """Per interior particle, whether a free-surface particle lies within radius (exact, in blocks)."""
    out = np.zeros(len(pos), dtype=bool)
    s = pos[surface]
    if len(s) == 0:
        return out
    idx = np.nonzero(interior)[0]
    r2 = radius * radius
    for b in range(0, len(idx), 2048):
        q = pos[idx[b:b + 2048]]
        d2 = ((q[:, None, :] - s[None, :, :]) ** 2).sum(axis=2)
        out[idx[b:b + 2048]] = d2.min(axis=1) <= r2
    return out


def trajectory(g, dx):
    """Per frame: (ratio, change^2, dynamic^2, change^2 near surface, near walls); None for empty frames."""
    kind = g["particle_type"][:]
    nf = int((kind == 0).sum())
    pd = g["p_dynamic"][:, :nf].astype(float)
    pp = g["p_previous_dynamic"][:, :nf].astype(float)
    fs = g["free_surface"][:, :nf]
    wd = g["wall_distance"][:, :nf]
    pos = g["position"][:, :nf, :].astype(float)
    ps = g["p_s"][:, :nf].astype(float)
    rows = []
    outliers = 0
    for f in range(pd.shape[0]):
        limit = OUTLIER_HEADS * ps[f].max()
        outlier = (np.abs(pd[f]) > limit) | (np.abs(pp[f]) > limit)
        outliers += int(outlier.sum())
        interior = (fs[f] == 0) & ~outlier
        d2 = np.where(interior, (pd[f] - pp[f]) ** 2, 0.0)
        dyn = float(np.sum(pd[f][interior] ** 2))
        if dyn <= 0.0:
            continue
        change = float(d2.sum())
        surf = near_surface(pos[f], fs[f] != 0, interior, 2.0 * dx)
        wall = (wd[f] < 2.0 * dx) & ~surf
        rows.append((np.sqrt(change / dyn), change, dyn, float(d2[surf].sum()), float(d2[wall].sum())))
    return np.array(rows), outliers


def report(data, split, meta):
    f = open_split(data, split)
    dx = float(meta["dx"])
    per_draw, quarters, pooled, shares, outliers = [], [[], [], [], []], np.zeros(4), [], 0
    names = sorted(f.keys())
    if not names:
        fail(f"{data}/{split}.h5 holds no trajectories")
    for k, name in enumerate(names):
        r, n_out = trajectory(f[name], dx)
        outliers += n_out
        if len(r) == 0:
            continue
        per_draw.append((float(r[:, 0].mean()), name))
        for i, ratio in enumerate(r[:, 0]):
            quarters[min(3, 4 * i // len(r))].append(ratio)
        pooled += r[:, 1:].sum(axis=0)
        moving = r[:, 1] > 0
        shares.append(r[moving][:, 3:5] / r[moving][:, 1:2])
        if (k + 1) % 10 == 0 or k + 1 == len(names):
            print(f"  {split}: {k + 1}/{len(names)} trajectories", file=sys.stderr)
    ratios = np.concatenate([np.array(q) for q in quarters])
    change, dyn, surf, wall = pooled
    s_surf, s_wall = np.concatenate(shares).mean(axis=0)
    print(f"{split} ({len(per_draw)} trajectories, {len(ratios)} frames, {outliers} outlier values left out): persistence "
          f"mean {ratios.mean():.3f}, median {np.median(ratios):.3f}, 90th percentile {np.percentile(ratios, 90):.3f}; "
          f"summed {np.sqrt(change / dyn):.4f}")
    print(f"  mean by quarter of the frame range: " + ", ".join(f"{np.mean(q):.3f}" for q in quarters))
    print(f"  share of the change (frame mean; of the sums): within 2 dx of the free surface {s_surf:.0%}; {surf / change:.0%}, "
          f"within 2 dx of a wall {s_wall:.0%}; {wall / change:.0%}, bulk {1 - s_surf - s_wall:.0%}; "
          f"{(change - surf - wall) / change:.0%}")
    worst = sorted(per_draw, reverse=True)[:3]
    print("  largest draws: " + ", ".join(f"{n} {v:.3f}" for v, n in worst))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("data", help="dataset folder (isph generate)")
    ap.add_argument("--split", default="both", choices=["train", "test", "both"])
    a = ap.parse_args()
    meta = read_metadata(a.data)
    print(f"{a.data}: {meta.get('description', '')}; dt = {meta['dt']:g} s, frame interval {meta['frame_interval']:g} s, "
          f"dx = {float(meta['dx']):g} m; diverged: {len(meta.get('diverged', []))}")
    for split in (["train", "test"] if a.split == "both" else [a.split]):
        report(a.data, split, meta)


if __name__ == "__main__":
    main()
