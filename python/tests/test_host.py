"""run, bench, compare and validate from Python: the host's own commands, their results as
Python objects, and their errors as exceptions."""
import json

import numpy as np
import pytest

import inklearn
from conftest import SOURCE_DIR

HANZI = SOURCE_DIR / "tests" / "data" / "hanzi"


def character_config(tmp_path, character="4e00", **extra):
    cfg = {"schema_version": 1, "pipeline": "character", "seed": 1,
           "data": {"hanzi_dir": str(HANZI), "character": character},
           "stroke_extractor": {"plugin": "hanzi-strokes"}, "mixture": {"plugin": "gmm", "params": {"components": 3}},
           "regressor": {"plugin": "gmr"}, "primitive": {"plugin": "dmp"}, "renderer": {"plugin": "brush"},
           "metrics": ["psnr", "ssim"], "outputs": {"figures": False}, **extra}
    path = tmp_path / "config.json"
    path.write_text(json.dumps(cfg))
    return path


def test_run_returns_the_results(tmp_path):
    cfg = character_config(tmp_path)
    assert "valid character config" in inklearn.validate(cfg)
    r = inklearn.run(cfg, tmp_path / "out")
    assert r.path == tmp_path / "out" and "metrics.json" in r.files and "simulated.png" in r.files
    assert r.config["mixture"]["plugin"] == "gmm" and r.config["mixture"]["params"]["components"] == 3
    assert r.metrics["format"] == "inklearn.character-metrics" and r.metrics["image"]["psnr"]["value"] > 10
    rep = r.table("strokes/" + sorted({f.split("/")[1] for f in r.files if f.startswith("strokes/")})[0] +
                  "/reproduction.csv")
    assert set(rep) == {"t", "u", "v"} and np.all(np.diff(rep["t"]) > 0)
    with pytest.raises(inklearn.ConfigError, match="exists"):
        inklearn.run(cfg, tmp_path / "out")  # as the CLI: no overwrite without force


def test_run_errors_are_exceptions(tmp_path):
    cfg = character_config(tmp_path, mixture={"plugin": "gmm", "params": {"bogus": 1}})
    with pytest.raises(inklearn.ConfigError, match="/mixture/params/bogus: unknown parameter 'bogus'"):
        inklearn.run(cfg, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_compare_gives_metric_values():
    png = HANZI / "6c34.png"
    values = inklearn.compare(png, png, metrics=["psnr", "mse", "ssim"])
    assert values["mse"] == 0 and values["psnr"] == float("inf") and values["ssim"] == pytest.approx(1)
    full = inklearn.compare(png, png, metrics="mse", full=True)
    assert full["format"] == "inklearn.compare" and full["metrics"][0]["better"] == "lower"
    with pytest.raises(inklearn.DataError, match="no-such.png"):
        inklearn.compare(png, HANZI / "no-such.png")


def test_bench_runs_a_small_study(tmp_path):
    base = json.loads(character_config(tmp_path).read_text())
    study = {"schema_version": 1, "name": "py-study", "base": base,
             "data": str(HANZI), "items": ["4e00"], "figures": {"box_plots": False},
             "variants": [{"name": "gmm2", "patch": {"mixture": {"params": {"components": 2}}}},
                          {"name": "gmm3", "patch": {}}],
             "metrics": ["psnr"], "seeds": [1]}
    path = tmp_path / "study.json"
    path.write_text(json.dumps(study))
    r = inklearn.bench(path, tmp_path / "study", jobs=2)
    assert len(r.runs) == 2 and {row["variant"] for row in r.runs} == {"gmm2", "gmm3"}
    assert r.summary_md and "summary.csv" in r.files
