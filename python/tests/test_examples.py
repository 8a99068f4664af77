"""The two example scripts run and write their figure: the GMM -> GMR -> DMP figure (LASA when the
data is found, the synthetic shape always) and the 水 pipeline from Python."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "python" / "examples"


def run_example(name, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                       env={**os.environ, "MPLBACKEND": "Agg"}, timeout=240)
    assert r.returncode == 0, r.stderr
    return r


def assert_png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000


def test_lasa_figure_synthetic(tmp_path):
    r = run_example("lasa_figure.py", "--synthetic", "--out", tmp_path / "synthetic.png")
    assert "synthetic shape" in r.stdout
    assert_png(tmp_path / "synthetic.png")


def test_lasa_figure_on_lasa_data(tmp_path):
    import inklearn
    try:
        inklearn.lasa_shape("CShape")
    except inklearn.DataError as e:
        pytest.skip(f"LASA data not found: {str(e).splitlines()[0]}")
    r = run_example("lasa_figure.py", "--out", tmp_path / "cshape.png")
    assert "LASA CShape" in r.stdout
    assert_png(tmp_path / "cshape.png")


def test_water_pipeline(tmp_path):
    r = run_example("water.py", "--out", tmp_path / "water.png", "--keep", tmp_path / "results")
    assert "strokes" in r.stdout
    assert_png(tmp_path / "water.png")
    assert (tmp_path / "results" / "metrics.json").is_file()
