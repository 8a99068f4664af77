"""Bad arguments from Python are exceptions naming the argument and the bad value: never a hang,
a crash, a silent NaN or a results folder named 'None' (the robustness sweep's findings)."""
import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import inklearn
from conftest import blobs

NAN, INF = float("nan"), float("inf")


# -- Mixture.sample: n_samples within what memory allows ---------------------------------------

def test_sample_refuses_a_huge_or_negative_n():
    m = inklearn.Mixture([0.5, 0.5], [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]], [np.eye(3)] * 2)
    for n in (10**12, 10**9, 2**70):  # 10**12 used to run for hours; 2**70 was a bare TypeError
        with pytest.raises(inklearn.ConfigError, match=r"n_samples: \d+.* is out of range; expected an integer in \[1, "):
            m.sample(n)
    for n in (0, -1):
        with pytest.raises(ValueError, match=f"n_samples.*{n}"):
            m.sample(n)
    with pytest.raises(TypeError, match="n_samples: expected an integer, got float"):
        m.sample(1.5)
    with pytest.raises(inklearn.ConfigError, match=r"seed: -1 is out of range"):
        m.sample(3, seed=-1)
    X, labels = m.sample(np.int64(5), seed=np.uint64(2**64 - 1))
    assert X.shape == (5, 3) and labels.shape == (5,)
    gm = inklearn.GaussianMixture(1, random_state=0).fit(blobs()[0])
    with pytest.raises(inklearn.ConfigError, match="n_samples"):
        gm.sample(1e12)


# -- run / bench / compare: paths are str or os.PathLike ---------------------------------------

def test_path_arguments_must_be_paths(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cfg = tmp_path / "config.json"
    cfg.write_text(json.dumps({"schema_version": 1}))
    png = Path(__file__).resolve().parents[2] / "tests" / "data" / "hanzi" / "6c34.png"
    with pytest.raises(TypeError, match=r"^out: expected a path \(str or os.PathLike\), got NoneType None"):
        inklearn.run(cfg, None)
    with pytest.raises(TypeError, match="^config: expected a path .*got NoneType"):
        inklearn.run(None, tmp_path / "out")
    with pytest.raises(TypeError, match="^config: expected a path .*got dict"):
        inklearn.run({"schema_version": 1}, tmp_path / "out")
    with pytest.raises(TypeError, match="^out: expected a path"):
        inklearn.bench(cfg, None)
    with pytest.raises(TypeError, match="^study: expected a path"):
        inklearn.bench(42, tmp_path / "study")
    with pytest.raises(TypeError, match="^data: expected a path"):
        inklearn.bench(cfg, tmp_path / "study", data=1)
    with pytest.raises(TypeError, match="^reference: expected a path"):
        inklearn.compare(None, png)
    with pytest.raises(TypeError, match="^plugin_path: expected a list of paths"):
        inklearn.run(cfg, tmp_path / "out", plugin_path="/some/folder")
    with pytest.raises(TypeError, match=r"^plugin_path\[0\]: expected a path"):
        inklearn.run(cfg, tmp_path / "out", plugin_path=[None])
    with pytest.raises(TypeError, match="^jobs: expected an integer, got float"):
        inklearn.bench(cfg, tmp_path / "study", jobs=1.5)
    with pytest.raises(inklearn.ConfigError, match=r"^jobs: 0 is out of range"):
        inklearn.bench(cfg, tmp_path / "study", jobs=0)
    with pytest.raises(inklearn.ConfigError, match=r"^stop_after: -1 is out of range"):
        inklearn.bench(cfg, tmp_path / "study", stop_after=-1)
    with pytest.raises(TypeError, match="^path: expected a path"):
        inklearn.add_plugin_dir(None)
    assert not (tmp_path / "None").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["config.json"]
    with pytest.raises(TypeError, match="^config: expected a path .*got bytes"):
        inklearn.run(os.fsencode(str(cfg)), tmp_path / "out")
    # str and os.PathLike still work: the config itself is what is refused here.
    for config in (str(cfg), cfg):
        with pytest.raises(inklearn.ConfigError):
            inklearn.run(config, tmp_path / "out")


# -- numeric parameters: finite, and integers within their range -------------------------------

@pytest.mark.parametrize("name", ["tol", "reg_covar"])
@pytest.mark.parametrize("value", [NAN, INF, -INF, np.float64(NAN), np.float32(INF)])
def test_non_finite_parameters_are_refused(name, value):
    X, _, _ = blobs()
    text = "nan" if np.isnan(value) else "inf" if value > 0 else "-inf"
    with pytest.raises(inklearn.ConfigError, match=f"^/{name}: {text} is not a finite number"):
        inklearn.fit_mixture("gmm", X, components=3, **{name: value})
    with pytest.raises(inklearn.ConfigError, match=f"^params/{name}: {text} is not a finite number"):
        inklearn.fit_mixture("gmm", X, components=3, params={name: value})
    with pytest.raises(inklearn.ConfigError, match=f"/{name}: {text} is not a finite number"):
        inklearn.GaussianMixture(2, random_state=0, **{name: value}).fit(X)


def test_non_finite_parameters_of_regressors_and_primitives_are_refused():
    m = inklearn.Mixture([1.0], [[0.0, 0.0]], [np.eye(2)])
    with pytest.raises(inklearn.ConfigError, match="^/reg: nan is not a finite number"):
        inklearn.regress("gmr", m, np.zeros(3), reg=NAN)
    t = np.linspace(0, 1, 50)
    pos = np.column_stack([t, t ** 2])
    with pytest.raises(inklearn.ConfigError, match="^/alpha_z: inf is not a finite number"):
        inklearn.learn_primitive(t, pos, alpha_z=INF)
    with pytest.raises(inklearn.ConfigError, match="alpha_z: nan is not a finite number"):
        inklearn.DMP(n_basis=10, alpha_z=NAN).fit(t, pos)
    p = inklearn.learn_primitive(t, pos, n_basis=10)
    with pytest.raises(inklearn.ConfigError, match="dt: nan is not a finite number"):
        p.rollout(dt=NAN)
    with pytest.raises(inklearn.ConfigError, match="time_scale"):
        p.rollout(time_scale=NAN)


def test_huge_integer_parameters_name_the_parameter_and_its_range():
    X, _, _ = blobs()
    for value in (10**30, 2**64, -10**30):  # 10**30 was "Unable to cast Python instance to C++ type"
        with pytest.raises(inklearn.ConfigError, match=r"/components: Expected number (less|greater) than or equal to"):
            inklearn.fit_mixture("gmm", X, components=value)
    with pytest.raises(inklearn.ConfigError, match=r"^/components: .* is too large for any parameter"):
        inklearn.fit_mixture("gmm", X, components=10**400)
    for seed in (-1, 2**64):  # were "incompatible function arguments" TypeErrors
        with pytest.raises(inklearn.ConfigError, match=r"^seed: -?\d+ is out of range; expected an integer in "
                                                       r"\[0, 18446744073709551615\]"):
            inklearn.fit_mixture("gmm", X, seed=seed)
    with pytest.raises(TypeError, match="^seed: expected an integer, got float"):
        inklearn.fit_mixture("gmm", X, seed=1.5)
    assert inklearn.fit_mixture("gmm", X, components=np.int64(2), seed=np.uint64(2**64 - 1)).n_components == 2


# -- GaussianMixture's start arrays ------------------------------------------------------------

def test_start_arrays_of_the_wrong_shape_name_the_argument():
    X, _, _ = blobs()
    with pytest.raises(inklearn.ConfigError, match=r"^means_init: expected shape \(2, 2\) \(n_components, "
                                                   r"n_features\), got \(3, 2\)"):
        inklearn.GaussianMixture(2, means_init=np.zeros((3, 2))).fit(X)
    with pytest.raises(inklearn.ConfigError, match=r"^means_init: expected shape \(2, 2\)"):
        inklearn.GaussianMixture(2, means_init=np.zeros((2, 3))).fit(X)
    with pytest.raises(inklearn.ConfigError, match=r"^weights_init: expected shape \(2,\) \(n_components,\), got \(3,\)"):
        inklearn.GaussianMixture(2, means_init=np.zeros((2, 2)), weights_init=np.ones(3)).fit(X)
    with pytest.raises(inklearn.ConfigError, match=r"^precisions_init: expected shape \(2, 2, 2\)"):
        inklearn.GaussianMixture(2, means_init=np.zeros((2, 2)), precisions_init=np.eye(2)).fit(X)
    with pytest.raises(inklearn.ConfigError, match="^means_init: contains NaN"):
        inklearn.GaussianMixture(2, means_init=np.full((2, 2), np.nan)).fit(X)
    gm = inklearn.GaussianMixture(3, means_init=[[0, 0], [8, 1], [3, 7]], random_state=0).fit(X)
    assert gm.converged_ and np.allclose(gm.means_, [[0, 0], [8, 1], [3, 7]], atol=0.3)


# -- Mixture.from_json and validate ------------------------------------------------------------

def test_from_json_of_a_non_document_is_a_clear_error():
    for doc in (None, 5, [1, 2], b"{}"):
        with pytest.raises(TypeError, match=r"^Mixture.from_json: document must be a dict .* or a str"):
            inklearn.Mixture.from_json(doc)
    for text, kind in (("null", "null"), ("[1]", "array"), ('"x"', "string")):
        with pytest.raises(inklearn.DataError, match=f"^Mixture.from_json: expected a JSON object .*got {kind}"):
            inklearn.Mixture.from_json(text)
    with pytest.raises(inklearn.DataError, match="the mixture to be a JSON object, got null"):
        inklearn.Mixture.from_json({"format": "inklearn.fit-result", "mixture": None})


def test_validate_a_folder_is_a_config_error(tmp_path):
    with pytest.raises(inklearn.ConfigError, match=f"^{re.escape(str(tmp_path))}: is a folder, not a JSON file$"):
        inklearn.validate(tmp_path)
    with pytest.raises(inklearn.ConfigError, match="is a folder, not a JSON file"):
        inklearn.validate(str(tmp_path))


# -- zero dimensions: the module's error, not a crash (each case in its own interpreter) ---------

ZERO_DIMENSION_CASES = {
    "mixture_1_component_0_dims": "inklearn.Mixture(np.ones(1), np.zeros((1, 0)), np.zeros((1, 0, 0)))",
    "mixture_2_components_0_dims": "inklearn.Mixture(np.ones(2) / 2, np.zeros((2, 0)), np.zeros((2, 0, 0)))",
    "learn_primitive_0_columns": "inklearn.learn_primitive(np.linspace(0, 1, 10), np.zeros((10, 0))).rollout()",
    "dmp_estimator_0_columns": "inklearn.DMP(n_basis=10).fit(np.linspace(0, 1, 10), np.zeros((10, 0)))",
}


@pytest.mark.parametrize("case", sorted(ZERO_DIMENSION_CASES))
def test_zero_dimensions_raise_the_modules_error(case):
    code = textwrap.dedent(f"""
        import numpy as np, inklearn
        try:
            {ZERO_DIMENSION_CASES[case]}
        except inklearn.Error as e:
            print("ERROR", type(e).__name__, e)
        else:
            print("NO ERROR")
    """)
    env = dict(os.environ, PYTHONPATH=str(Path(inklearn.__file__).resolve().parents[1]))
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"the interpreter died (exit {r.returncode}): {r.stderr[-2000:]}"
    assert r.stdout.startswith("ERROR DataError"), r.stdout + r.stderr
    assert "0" in r.stdout
