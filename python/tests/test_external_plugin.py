"""A plugin built outside the tree (tests/external_plugin/kmeans, against the build's exported
core) is usable from Python without rebuilding the module: put its folder on
$INKLEARN_PLUGIN_PATH and reload."""
import shutil
import subprocess
from pathlib import Path

import numpy as np

import inklearn
from conftest import SOURCE_DIR, blobs


def test_out_of_tree_plugin_from_python(tmp_path, monkeypatch):
    from inklearn import _build
    build_dir = Path(_build.PLUGIN_DIR).parents[2]  # <build>/lib/inklearn/plugins
    source = SOURCE_DIR / "tests" / "external_plugin" / "kmeans"
    subprocess.run(["cmake", "-S", str(source), "-B", str(tmp_path / "build"), "-DCMAKE_BUILD_TYPE=Release",
                    f"-Dinklearn_DIR={build_dir / 'core'}"], check=True, capture_output=True)
    subprocess.run(["cmake", "--build", str(tmp_path / "build"), "-j2"], check=True, capture_output=True)
    (tmp_path / "plugins").mkdir()
    shutil.copy(tmp_path / "build" / "inklearn_plugin_kmeans.so", tmp_path / "plugins")
    monkeypatch.setenv("INKLEARN_PLUGIN_PATH", str(tmp_path / "plugins"))
    inklearn.reload_plugins()
    try:
        assert str(tmp_path / "plugins") in inklearn.search_path()
        assert "kmeans" in [p["id"] for p in inklearn.plugins()]
        X, _, centres = blobs()
        m = inklearn.fit_mixture("kmeans", X, components=3)
        assert sorted(map(tuple, np.round(m.means))) == sorted(map(tuple, np.round(centres)))
        gm = inklearn.GaussianMixture(3, plugin="kmeans", random_state=1).fit(X)
        assert gm.means_.shape == (3, 2)
    finally:
        monkeypatch.delenv("INKLEARN_PLUGIN_PATH")
        inklearn.reload_plugins()
    assert "kmeans" not in [p["id"] for p in inklearn.plugins()]
