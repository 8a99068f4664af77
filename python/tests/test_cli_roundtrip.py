"""Python and the inklearn program give the same fit: `inklearn fit` on a CSV and fit_mixture on
the same points with the same seed and parameters, for a linear and a curved-axis plugin; and
the same error messages."""
import json
import subprocess

import numpy as np
import pytest

import inklearn
from conftest import arc, blobs


def write_csv(path, X):
    with open(path, "w") as f:
        f.write("x,y\n")
        for row in X:
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def cli_fit(program, tmp_path, X, plugin, seed, params):
    data = tmp_path / "points.csv"
    write_csv(data, X)
    cmd = [str(program), "fit", "--plugin", plugin, "--data", str(data), "--seed", str(seed), "--out",
           str(tmp_path / "fit"), "-q"] + [a for k, v in params.items() for a in ("--param", f"{k}={v}")]
    subprocess.run(cmd, check=True, capture_output=True)
    with open(tmp_path / "fit" / "mixture.json") as f:
        return json.load(f)


@pytest.mark.parametrize("plugin,data,params", [
    ("gmm", blobs()[0], {"components": 3}),
    ("fgmm", arc(), {"components": 3, "tol": 1e-5}),
])
def test_same_mixture_as_the_cli(program, tmp_path, plugin, data, params):
    doc = cli_fit(program, tmp_path, data, plugin, 7, params)
    m = inklearn.fit_mixture(plugin, data, seed=7, **params)
    assert m.params == doc["params"]
    assert m.n_iter == doc["iterations"] and m.converged == doc["converged"]
    cli = inklearn.Mixture.from_json(doc)  # a fit-result document is accepted as is
    assert cli.types == m.types
    for field in ("weights", "means", "covariances", "translations", "rotations", "curvatures", "offsets",
                  "sigma1", "sigma2"):
        assert np.allclose(getattr(m, field), getattr(cli, field), rtol=1e-12, atol=1e-12), field
    assert m.log_likelihood(data) == pytest.approx(doc["log_likelihood"], rel=1e-12)
    assert np.allclose(m.log_likelihood_trace, doc["log_likelihood_trace"], rtol=1e-12)


def test_same_error_message_as_the_cli(program, tmp_path):
    X = blobs()[0]
    write_csv(tmp_path / "p.csv", X)
    r = subprocess.run([str(program), "fit", "--plugin", "gmm", "--data", str(tmp_path / "p.csv"), "--param",
                        "bogus=1", "--out", str(tmp_path / "o"), "-q"], capture_output=True, text=True)
    assert r.returncode == 1
    with pytest.raises(inklearn.ConfigError) as e:
        inklearn.fit_mixture("gmm", X, bogus=1)
    # The CLI's pointer is "--param/bogus", Python's "/bogus"; the rest is the same sentence.
    assert str(e.value).lstrip("/") in r.stderr
