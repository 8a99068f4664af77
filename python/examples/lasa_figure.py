#!/usr/bin/env python3
"""GMM -> GMR -> DMP on a LASA handwriting shape, from Python, into one figure (a PNG).

The demonstrations of one shape (default CShape) are read with inklearn.lasa_shape (from
$INKLEARN_LASA_DIR or ../shared/data/lasa/mat); without the data set (it may not be
redistributed) the script uses a synthetic shape instead and says so. Then:
  1. a GaussianMixture over the joint (t, x, y) samples of every demonstration,
  2. GMR: the mean trajectory and its covariance at every time step,
  3. a DMP learnt from the GMR mean, reproduced and generalised to a new start.

Usage: lasa_figure.py --out figure.png [--shape CShape] [--components 8] [--synthetic]
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402
import numpy as np  # noqa: E402

import inklearn  # noqa: E402


def synthetic_shape(n_demos=7, steps=200, seed=4):
    """An S-like stroke, demonstrated n_demos times with different starts and timing noise."""
    rng = np.random.RandomState(seed)
    demos = []
    for _ in range(n_demos):
        t = np.linspace(0, 4.0, steps)
        s = (t / 4.0) ** (1 + 0.1 * rng.randn())
        x = -30 * np.cos(np.pi * s) * (1 - s) + rng.randn() * 2 * (1 - s)
        y = 40 * (1 - s) + 8 * np.sin(2 * np.pi * s) + rng.randn() * 2 * (1 - s)
        demos.append((t, np.column_stack([x, y])))
    return {"name": "synthetic S", "demos": demos}


def load(shape_name, synthetic):
    if synthetic:
        return synthetic_shape(), "synthetic shape (--synthetic)"
    try:
        shape = inklearn.lasa_shape(shape_name)
        return shape, f"LASA {shape['name']} ({shape['file']})"
    except inklearn.DataError as e:
        print(f"lasa_figure: LASA data not found, using a synthetic shape ({str(e).splitlines()[0]})", file=sys.stderr)
        return synthetic_shape(), "synthetic shape (no LASA data found)"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--shape", default="CShape")
    ap.add_argument("--components", type=int, default=8)
    ap.add_argument("--synthetic", action="store_true")
    args = ap.parse_args()

    shape, source = load(args.shape, args.synthetic)
    joint = np.vstack([np.column_stack([t, pos]) for t, pos in shape["demos"]])

    gmm = inklearn.GaussianMixture(args.components, random_state=1).fit(joint)       # 1. GMM over (t, x, y)
    gmr = inklearn.GMR(gmm).fit(joint[:, :1], joint[:, 1:])                           # 2. GMR x, y | t
    t = np.linspace(joint[:, 0].min(), joint[:, 0].max(), 300)
    mean, cov = gmr.predict(t, return_cov=True)
    dmp = inklearn.DMP(n_basis=60).fit(t, mean)                                      # 3. DMP on the GMR mean
    _, reproduced = dmp.predict()
    new_start = mean[0] + np.array([0.25, -0.2]) * np.ptp(mean, axis=0)
    _, generalised = dmp.predict(start=new_start)

    fig, ax = plt.subplots(figsize=(7, 6))
    for i, (_, pos) in enumerate(shape["demos"]):
        ax.plot(pos[:, 0], pos[:, 1], color="0.7", lw=1, label="demonstrations" if i == 0 else None)
    for i in range(0, len(t), 12):  # the GMR covariance: 2-sd ellipses along the mean
        vals, vecs = np.linalg.eigh(cov[i])
        angle = np.degrees(np.arctan2(vecs[1, 1], vecs[0, 1]))
        ax.add_patch(Ellipse(mean[i], 4 * np.sqrt(vals[1]), 4 * np.sqrt(vals[0]), angle=angle, color="tab:blue",
                             alpha=0.12, label="GMR 2-sd ellipses" if i == 0 else None))
    ax.plot(mean[:, 0], mean[:, 1], color="tab:blue", lw=2, label=f"GMR mean (K = {args.components})")
    ax.plot(reproduced[:, 0], reproduced[:, 1], "--", color="tab:orange", lw=2, label="DMP reproduction")
    ax.plot(generalised[:, 0], generalised[:, 1], color="tab:green", lw=2, label="DMP from a new start")
    ax.plot(*new_start, "o", color="tab:green")
    ax.plot(*mean[-1], "k*", ms=12, label="goal")
    ax.set_title(f"GMM -> GMR -> DMP from Python: {source}", fontsize=9)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    rmse = float(np.sqrt(np.mean(np.sum((reproduced[-1] - mean[-1]) ** 2))))
    print(f"lasa_figure: {source}; {len(shape['demos'])} demos, mean log-likelihood {gmm.score(joint):.3f}, "
          f"DMP end error {rmse:.3g}; figure: {args.out}")


if __name__ == "__main__":
    main()
