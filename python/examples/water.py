#!/usr/bin/env python3
"""The 水 pipeline from Python: inklearn.run on a character config (the committed stroke data of
tests/data/hanzi: hanzi-strokes, FGMM, FGMR, DMP, brush), then a figure (a PNG) drawn with
matplotlib from the results the run returns: the demonstration, every stroke's ink samples with
its fitted curved axes (Mixture.from_json of the stroke's mixture.json), the DMP reproductions,
and the brush rendering with its metrics.

Usage: water.py --out figure.png [--character 6c34] [--hanzi-dir DIR] [--keep RESULTS_DIR]
"""
import argparse
import json
import shutil
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import inklearn  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def config(hanzi_dir, character):
    return {"schema_version": 1, "name": f"python-{character}", "pipeline": "character", "seed": 1,
            "data": {"hanzi_dir": str(hanzi_dir), "character": character},
            "stroke_extractor": {"plugin": "hanzi-strokes"},
            "mixture": {"plugin": "fgmm", "params": {"init": "fcm", "tol": 1e-5}},
            "regressor": {"plugin": "fgmr", "params": {"covariance": "width"}},
            "primitive": {"plugin": "dmp", "params": {"n_basis": 150, "substeps": 2}},
            "renderer": {"plugin": "brush", "params": {"scale": 3, "antialias": 4}},
            "metrics": ["psnr", "ssim"],
            "character": {"components": {"rule": "length", "length_per_component": 20},
                          "deviation": {"enabled": True}},
            "outputs": {"figures": False}}


def axis_curve(mixture, k, n=40):
    """Points of component k's axis, 2 sd of arc length either side of its vertex (local frame
    y2 = c y1^2 + b, x = T + Q^T y)."""
    c, b = mixture.curvatures[k], mixture.offsets[k]
    half = 2 * np.sqrt(mixture.sigma1[k])
    z = np.linspace(-half, half, n)  # abscissa; close to arc length for the gentle curvatures of strokes
    y = np.column_stack([z, c * z * z + b])
    return mixture.translations[k] + y @ mixture.rotations[k]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--character", default="6c34")
    ap.add_argument("--hanzi-dir", default=str(REPO / "tests" / "data" / "hanzi"))
    ap.add_argument("--keep", help="write the run's results folder here (default: a temporary folder)")
    args = ap.parse_args()

    work = Path(tempfile.mkdtemp(prefix="inklearn-water-"))
    try:
        cfg = work / "config.json"
        cfg.write_text(json.dumps(config(Path(args.hanzi_dir).resolve(), args.character), indent=2))
        out = Path(args.keep) if args.keep else work / "results"
        result = inklearn.run(cfg, out, force=bool(args.keep))
        draw(result, args.out)
        print(f"water: results {result.path}" if args.keep else "water: results in a temporary folder (removed; --keep DIR keeps them)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


def draw(result, png):
    strokes = sorted({f.split("/")[1] for f in result.files if f.startswith("strokes/")})
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.4))
    axes[0].imshow(mpimg.imread(result.path / "demonstration.png"), cmap="gray")
    axes[0].set_title("demonstration")
    ax = axes[1]
    colours = plt.cm.tab10(np.linspace(0, 1, 10))
    for i, s in enumerate(strokes):
        samples = result.table(f"strokes/{s}/samples.csv")
        rep = result.table(f"strokes/{s}/reproduction.csv")
        mixture = inklearn.Mixture.from_json(result.json(f"strokes/{s}/mixture.json"))
        ax.scatter(samples["u"], samples["v"], s=1, color=colours[i % 10], alpha=0.25)
        for k in range(mixture.n_components):
            curve = axis_curve(mixture, k)
            ax.plot(curve[:, 0], curve[:, 1], color="k", lw=0.8)
        ax.plot(rep["u"], rep["v"], color=colours[i % 10], lw=2, label=f"stroke {i + 1}")
    ax.invert_yaxis()
    ax.set_aspect("equal")
    ax.set_title("ink samples, FGMM axes (black), DMP reproductions")
    ax.legend(fontsize=7, loc="lower right")
    axes[2].imshow(mpimg.imread(result.path / "simulated.png"), cmap="gray")
    image = result.metrics["image"]
    values = "  ".join(f"{m['name']} {m['value']:.3g}" for m in image.values() if m["available"])
    axes[2].set_title(f"brush rendering: {values}  ink IoU {result.metrics['ink_iou']:.3f}")
    for a in (axes[0], axes[2]):
        a.axis("off")
    fig.suptitle(f"{result.config['data']['character']} from Python: inklearn.run -> {len(strokes)} strokes")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    print(f"water: {len(strokes)} strokes; figure: {png}")


if __name__ == "__main__":
    main()
