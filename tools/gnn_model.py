#!/usr/bin/python3
"""Rebuilds an isph GNN pressure model (HDF5 model file) as a PyTorch module, and checks it.

    /usr/bin/python3 tools/gnn_model.py MODEL.h5 --data DIR [--split test] [--trajectory 00000]
                                        [--frame 0] [--compare PREDICTION.csv]

Loads the model file (format "isph-gnn-pressure-model" version 1; see src/io/model_file.hpp),
builds the network of src/pressure/gnn/gnn_model.hpp from its weights, runs it on one frame of
a dataset made by `isph generate`, and prints the frame's relative L2 error of p - p_s off the
free surface. With --compare, also the largest difference from the CSV that
`isph model predict` wrote for the same frame (exit code 1 above --tolerance, relative to the
largest prediction). Needs Debian's python3-torch, python3-h5py and python3-numpy.

As a library: `load_model(path)` returns (module, record); `module(inputs, edge_index, weights,
dx, p_s_max)` takes raw inputs (N, 4) and returns raw p - p_s (N); dx and the frame's largest p_s
are needed by models with the frame's pressure scale (architecture pressure_scale = "frame").
"""
import argparse
import csv
import json
import sys

try:
    import h5py
    import numpy as np
    import torch
except ImportError as e:  # pragma: no cover
    sys.exit(f"error: {e}; install python3-torch, python3-h5py and python3-numpy "
             "(scripts/install_deps.sh) and run this script with /usr/bin/python3")

INPUTS = "u_star,v_star,gamma,p_previous_dynamic"
OUTLIER_HEADS = 20.0  # kOutlierHeads
PRESSURE_SCALE_FLOOR = 1e-3  # kGnnPressureScaleFloor


def gelu(x):
    return torch.nn.functional.gelu(x, approximate="tanh")


class MessagePassing(torch.nn.Module):
    def __init__(self, width):
        super().__init__()
        self.norm = torch.nn.LayerNorm(width, eps=1e-5)
        self.self = torch.nn.Linear(width, width)
        self.neighbour = torch.nn.Linear(width, width, bias=False)
        self.out = torch.nn.Linear(width, width)

    def forward(self, h, receivers, senders, weights):
        y = self.norm(h)
        m = torch.zeros_like(y).index_add_(0, receivers, y[senders] * weights[:, None])
        return h + self.out(gelu(self.self(y) + self.neighbour(m)))


class PressureGnn(torch.nn.Module):
    """Raw inputs in, raw p - p_s out: q = network(standardised inputs), raw = q * output_std + output_mean."""

    def __init__(self, width, layers, decoder_width, mean, std, out_mean, out_std, increment, frame_scale=False):
        super().__init__()
        self.increment = increment
        self.frame_scale = frame_scale
        self.encoder = torch.nn.Sequential(torch.nn.Linear(4, width), torch.nn.GELU(approximate="tanh"),
                                           torch.nn.Linear(width, width))
        self.layers = torch.nn.ModuleList(MessagePassing(width) for _ in range(layers))
        self.decoder = torch.nn.Sequential(torch.nn.Linear(width, decoder_width), torch.nn.GELU(approximate="tanh"),
                                           torch.nn.Linear(decoder_width, 1))
        self.register_buffer("mean", torch.as_tensor(mean, dtype=torch.float32))
        self.register_buffer("std", torch.as_tensor(std, dtype=torch.float32))
        self.out_mean, self.out_std = float(out_mean), float(out_std)

    def forward(self, raw_inputs, edge_index, edge_weight, dx=None, p_s_max=None):
        scale = 1.0
        if self.frame_scale:
            # The frame's pressure scale (src/pressure/gnn/gnn_model.hpp): the rms of p_previous - p_s
            # without the outliers, at least 1e-3 of the largest p_s; gamma dx^2 and p_previous - p_s
            # in its units, the output multiplied by it.
            p = raw_inputs[:, 3].double()
            kept = p.abs() <= OUTLIER_HEADS * p_s_max
            rms = float(p[kept].square().mean().sqrt()) if bool(kept.any()) else 0.0
            scale = max(rms, PRESSURE_SCALE_FLOOR * p_s_max) or 1.0
            raw_inputs = raw_inputs.clone()
            raw_inputs[:, 2] = (raw_inputs[:, 2].double() * (dx * dx / scale)).float()
            raw_inputs[:, 3] = (raw_inputs[:, 3].double() / scale).float()
        h = self.encoder((raw_inputs - self.mean) / self.std)
        receivers, senders = edge_index
        for layer in self.layers:
            h = layer(h, receivers, senders, edge_weight)
        p = self.decoder(h).squeeze(1) * self.out_std + self.out_mean
        # "increment" models give the change of p - p_s over the step, added to the input p_previous - p_s.
        p = p + raw_inputs[:, 3] if self.increment else p
        return p * scale if self.frame_scale else p


def text(attr):
    return attr.decode() if isinstance(attr, bytes) else str(attr)


def load_model(path):
    with h5py.File(path, "r") as f:
        if text(f.attrs.get("format", "")) != "isph-gnn-pressure-model" or int(f.attrs["format_version"]) != 1:
            sys.exit(f"error: {path}: not an isph GNN pressure-model file of format version 1")
        if text(f.attrs["inputs"]) != INPUTS:
            sys.exit(f"error: {path}: the model's inputs are ({text(f.attrs['inputs'])}), this tool provides ({INPUTS})")
        a = f["architecture"].attrs
        n = f["normalisation"]
        target = text(a["target"])
        if target not in ("pressure", "increment"):
            sys.exit(f"error: {path}: architecture target {target} is not supported")
        scale = text(a["pressure_scale"]) if "pressure_scale" in a else "none"
        if scale not in ("none", "frame"):
            sys.exit(f"error: {path}: architecture pressure_scale {scale} is not supported")
        module = PressureGnn(int(a["width"]), int(a["layers"]), int(a["decoder_width"]), n["input_mean"][()],
                             n["input_std"][()], n["output_mean"][0], n["output_std"][0], target == "increment",
                             scale == "frame")
        state = {name: torch.from_numpy(np.asarray(f["weights"][name][()], dtype=np.float32))
                 for name in f["weights"]}
        missing, unexpected = module.load_state_dict(state, strict=False)
        missing = [m for m in missing if m not in ("mean", "std")]
        if missing or unexpected:
            sys.exit(f"error: {path}: weights do not fit the architecture (missing {missing}, unexpected {unexpected})")
        record = {"r0_over_dx": float(a["r0_over_dx"]), "normalised": bool(a["normalised_aggregation"]),
                  "dx": float(a["dx"]), "metrics": json.loads(text(f["training"].attrs["metrics"]))}
    return module.eval(), record


def graph(xy, r0, normalised):
    """Edges i <- j for 0 < |x_i - x_j| < r0 with weight r0 / r - 1 (divided by the row sum if normalised)."""
    receivers, senders, weights = [], [], []
    for start in range(0, len(xy), 2048):
        d = np.linalg.norm(xy[start:start + 2048, None, :] - xy[None, :, :], axis=2)
        i, j = np.nonzero((d < r0) & (d > 0))
        receivers.append(i + start), senders.append(j), weights.append(r0 / d[i, j] - 1.0)
    i, j, w = (np.concatenate(v) for v in (receivers, senders, weights))
    if normalised:
        w = w / np.bincount(i, weights=w, minlength=len(xy))[i]
    return torch.from_numpy(np.stack([i, j]).astype(np.int64)), torch.from_numpy(w.astype(np.float32))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("model")
    ap.add_argument("--data", required=True, help="dataset directory (isph generate)")
    ap.add_argument("--split", default="test")
    ap.add_argument("--trajectory", default="00000")
    ap.add_argument("--frame", type=int, default=0)
    ap.add_argument("--compare", help="CSV from isph model predict for the same frame")
    ap.add_argument("--tolerance", type=float, default=1e-4)
    args = ap.parse_args()

    module, record = load_model(args.model)
    with h5py.File(f"{args.data}/{args.split}.h5", "r") as f:
        g = f[args.trajectory]
        n = int(g.attrs["n_fluid"])
        fr = args.frame
        xy = g["position"][fr, :n].astype(np.float64)
        u = g["u_star"][fr, :n]
        raw = np.column_stack([u[:, 0], u[:, 1], g["gamma"][fr, :n], g["p_previous_dynamic"][fr, :n]]).astype(np.float32)
        target = g["p_dynamic"][fr, :n].astype(np.float64)
        p_s_max = float(np.max(g["p_s"][fr, :n]))
        interior = g["free_surface"][fr, :n] == 0
    # The graph radius is given in dx: the dataset's, which a model trained on several spacings
    # (dx 0 in its file) takes from the case it runs in.
    with open(f"{args.data}/metadata.json") as fh:
        dx = float(json.load(fh)["dx"])
    edges, weights = graph(xy, record["r0_over_dx"] * dx, record["normalised"])
    with torch.no_grad():
        p = module(torch.from_numpy(raw), edges, weights, dx, p_s_max).numpy().astype(np.float64)
    err = np.linalg.norm((p - target)[interior]) / max(np.linalg.norm(target[interior]), 1e-300)
    print(f"{args.split} {args.trajectory} frame {fr}: {n} fluid particles, {edges.shape[1]} edges, "
          f"relative L2 error of p - p_s off the free surface {err:.4f}")
    if args.compare:
        with open(args.compare) as fh:
            rows = list(csv.DictReader(fh))
        if len(rows) != n:
            sys.exit(f"error: {args.compare} has {len(rows)} rows, the frame has {n} fluid particles")
        cpp = np.array([float(r["prediction"]) for r in rows])
        diff = np.max(np.abs(cpp - p)) / max(np.max(np.abs(p)), 1e-30)
        print(f"largest difference from {args.compare}: {diff:.2e} of the largest prediction (tolerance {args.tolerance:g})")
        if not diff <= args.tolerance:
            sys.exit(1)


if __name__ == "__main__":
    main()
