#!/usr/bin/python3
"""Where the step-to-step change of the pressure comes from, in a dataset recorded every step.

For each trajectory of a split: the persistence baseline (relative L2 of p^{n+1} - p^n against
p^{n+1} - p_s^{n+1}, fluid particles off the free surface, summed over the steps as the training
log does), the share of that change carried by the steps in which some fluid particle's
free-surface flag changed, how many such steps there are, where the particles that changed lie
(the fraction within 2 dx of a wall), and the field-wide shift (the mean change) at those steps
against the others.

The dataset must hold consecutive steps (sweep.frame_interval equal to the case's time step),
for example the sloshing sweep (dt = 0.002 s):

  build/isph generate sweeps/sloshing_s32.toml --out data/sloshing_every_step --jobs 2 \\
      --set sweep.train_cases=4 --set sweep.test_cases=2 --set sweep.frames=1500 --set sweep.frame_interval=0.002
  /usr/bin/python3 tools/persistence_events.py data/sloshing_every_step [--split train] [--skip 50]
"""
import argparse

from dataset_access import fail, np, open_split, read_metadata


def trajectory_events(g, dx, skip):
    kind = g["particle_type"][:]
    nf = int((kind == 0).sum())
    pd = g["p_dynamic"][:, :nf].astype(float)
    pp = g["p_previous_dynamic"][:, :nf].astype(float)
    ps = g["p_s"][:, :nf].astype(float)
    fs = g["free_surface"][:, :nf]
    wd = g["wall_distance"][:, :nf]
    frames = pd.shape[0]
    if frames < skip + 2:
        raise ValueError(f"{frames} frames: fewer than --skip {skip} + 2")
    # p_previous of frame f is p of frame f - 1 when the frames are consecutive steps.
    p = pd + ps
    gap = np.abs((pp[1:] + ps[1:]) - p[:-1]).max()
    if gap > 1e-3 * max(np.abs(p).max(), 1.0):
        raise ValueError("its frames are not consecutive time steps (the previous pressure of a frame is not the pressure "
                         "of the frame before); generate it with sweep.frame_interval equal to the case's time step")
    change = dynamic = flip_change = 0.0
    flip_steps = 0
    near_wall = flipped = 0
    shift_flip, shift_other = [], []
    for f in range(skip, frames):
        interior = fs[f] == 0
        d = (pd[f] - pp[f])[interior]
        e = float(np.sum(d * d))
        change += e
        dynamic += float(np.sum(pd[f][interior] ** 2))
        changed = np.nonzero(fs[f] != fs[f - 1])[0]
        if len(changed):
            flip_change += e
            flip_steps += 1
            flipped += len(changed)
            near_wall += int(np.sum(wd[f, changed] < 2 * dx))
            shift_flip.append(abs(float(d.mean())))
        else:
            shift_other.append(abs(float(d.mean())))
    steps = frames - skip
    return {
        "steps": steps,
        "persistence": np.sqrt(change / dynamic) if dynamic > 0 else 0.0,
        "share in flag-change steps": flip_change / change if change > 0 else 0.0,
        "flag-change steps": flip_steps,
        "changed particles within 2 dx of a wall": near_wall / flipped if flipped else float("nan"),
        "mean |field shift| at those steps [Pa]": float(np.mean(shift_flip)) if shift_flip else float("nan"),
        "mean |field shift| at the others [Pa]": float(np.mean(shift_other)) if shift_other else float("nan"),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("data", help="dataset folder (isph generate) recorded every step")
    ap.add_argument("--split", default="test", choices=["train", "test"])
    ap.add_argument("--skip", type=int, default=50, help="frames left out at the start (default 50)")
    a = ap.parse_args()
    meta = read_metadata(a.data)
    f = open_split(a.data, a.split)
    dx = float(meta["dx"])
    parameters = {t["group"]: t.get("parameters", {}) for t in meta.get("trajectories", {}).get(a.split, [])}
    print(f"{a.data} {a.split}: dt = {meta['dt']:g} s, frame interval {meta['frame_interval']:g} s, dx = {dx:g} m")
    for name in sorted(f.keys()):
        try:
            r = trajectory_events(f[name], dx, a.skip)
        except ValueError as e:
            fail(f"{a.data} {a.split} {name}: {e}")
        params = parameters.get(name, {})
        print(f"{name} ({', '.join(f'{k} = {v:.4g}' for k, v in params.items())}): " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()))


if __name__ == "__main__":
    main()
