"""The low-level functions: plugins, describe, schema, fit_mixture, Mixture, regress, the
movement primitives, and the errors they raise."""
import math

import numpy as np
import pytest

import inklearn
from conftest import blobs


def test_plugins_lists_the_builds_plugins():
    ids = {p["id"]: p for p in inklearn.plugins()}
    for pid, kind in [("gmm", "mixture-model"), ("fgmm", "mixture-model"), ("acagmm", "mixture-model"),
                      ("fgmm-ceres", "mixture-model"), ("gmr", "regressor"), ("fgmr", "regressor"),
                      ("dmp", "movement-primitive")]:
        assert ids[pid]["kind"] == kind
        assert ids[pid]["file"].endswith(".so")


def test_describe_and_schema():
    d = inklearn.describe("gmm")
    assert d["id"] == "gmm" and d["kind"] == "mixture-model"
    names = [p["name"] for p in d["params"]]
    for shared in ["components", "max_iter", "tol", "seed", "reg_covar"]:
        assert shared in names
    s = inklearn.schema("gmm")
    assert s["additionalProperties"] is False and "components" in s["properties"]
    assert inklearn.schema("config")["type"] == "object"
    with pytest.raises(inklearn.ConfigError, match="neither a document schema"):
        inklearn.schema("no-such-thing")


def test_fit_mixture_finds_the_blobs():
    X, labels, centres = blobs()
    m = inklearn.fit_mixture("gmm", X, components=3, seed=2)
    assert isinstance(m, inklearn.Mixture) and m.fitted and m.plugin.startswith("gmm@")
    assert m.n_components == 3 and m.dim == 2 and m.n_iter >= 1 and m.converged
    assert m.weights.shape == (3,) and m.means.shape == (3, 2) and m.covariances.shape == (3, 2, 2)
    assert abs(m.weights.sum() - 1) < 1e-12
    found = sorted(map(tuple, np.round(m.means)))
    assert found == sorted(map(tuple, np.round(centres)))
    assert m.params["components"] == 3 and m.params["max_iter"] == 300  # resolved, defaults filled
    r = m.responsibilities(X)
    assert r.shape == (600, 3) and np.allclose(r.sum(axis=1), 1)
    assert math.isclose(m.log_likelihood(X), m.score_samples(X).sum(), rel_tol=1e-12)
    assert math.isclose(m.bic(X), -2 * m.log_likelihood(X) + m.free_parameters * math.log(600), rel_tol=1e-12)
    comp, l1, l2 = m.axes(X)
    assert comp.shape == (600,) and np.all(l2 >= 0) and np.array_equal(comp, np.argmax(r, axis=1))
    tcomp, _, _ = m.training_axes
    assert np.array_equal(tcomp, comp)
    assert len(m.log_likelihood_trace) >= 1 and m.seconds > 0


def test_mixture_from_arrays_known_density():
    m = inklearn.Mixture([1.0], [[0.0, 0.0, 0.0]], [np.eye(3)])
    assert math.isclose(m.score_samples(np.zeros((1, 3)))[0], -1.5 * math.log(2 * math.pi), rel_tol=1e-14)
    two = inklearn.Mixture([0.25, 0.75], [[0.0], [10.0]], [[[1.0]], [[4.0]]])
    x = np.array([[10.0]])
    want = math.log(0.25 * math.exp(-50) / math.sqrt(2 * math.pi) + 0.75 / math.sqrt(2 * math.pi * 4))
    assert math.isclose(two.score_samples(x)[0], want, rel_tol=1e-12)
    again = inklearn.Mixture.from_json(two.to_json())
    assert np.allclose(again.means, two.means) and np.allclose(again.covariances, two.covariances)


def test_sample_matches_the_mixture():
    m = inklearn.Mixture([0.3, 0.7], [[0.0, 0.0], [10.0, -5.0]], [np.eye(2), np.diag([4.0, 0.25])])
    X, labels = m.sample(20000, seed=4)
    assert X.shape == (20000, 2) and np.all(np.diff(labels) >= 0)
    assert abs(np.mean(labels == 1) - 0.7) < 0.02
    second = X[labels == 1]
    assert np.allclose(second.mean(axis=0), [10, -5], atol=0.05)
    assert np.allclose(np.cov(second, rowvar=False), np.diag([4.0, 0.25]), atol=0.1)


def test_regress_gmr_single_gaussian_is_the_conditional_mean():
    # One joint Gaussian over (t, y): E[y | t] = mu_y + S_yt / S_tt (t - mu_t), var = S_yy - S_yt^2 / S_tt.
    cov = np.array([[2.0, 1.0], [1.0, 3.0]])
    m = inklearn.Mixture([1.0], [[1.0, -2.0]], [cov])
    t = np.array([0.0, 1.0, 3.0])
    mean, var = inklearn.regress("gmr", m, t, reg=0.0)
    assert mean.shape == (3, 1) and var.shape == (3, 1, 1)
    assert np.allclose(mean[:, 0], -2.0 + 0.5 * (t - 1.0), atol=1e-12)
    assert np.allclose(var[:, 0, 0], 3.0 - 0.5, atol=1e-9)


def test_primitive_reproduces_and_generalises():
    t = np.linspace(0, 1, 101)
    pos = np.column_stack([np.sin(np.pi * t), t ** 2])
    p = inklearn.learn_primitive(t, pos, n_basis=30)
    assert p.plugin.startswith("dmp@") and p.dim == 2 and p.params["n_basis"] == 30
    time, x = p.rollout()
    assert x.shape[1] == 2 and np.allclose(x[0], pos[0]) and np.linalg.norm(x[-1] - pos[-1]) < 0.02
    assert np.max(np.abs(x - np.column_stack([np.interp(time, t, pos[:, 0]), np.interp(time, t, pos[:, 1])]))) < 0.05
    t2, x2 = p.generalise([1.0, 1.0], [2.0, 3.0], time_scale=2.0)
    assert np.allclose(x2[0], [1, 1]) and np.linalg.norm(x2[-1] - [2, 3]) < 0.05
    assert math.isclose(t2[-1] - t2[0], 2.0 * (t[-1] - t[0]), rel_tol=0.02)
    assert "weights" in str(p.parameters)


def test_nan_input_is_a_value_error():
    X, _, _ = blobs()
    X[5, 1] = np.nan
    with pytest.raises(ValueError) as e:
        inklearn.fit_mixture("gmm", X, components=2)
    assert isinstance(e.value, inklearn.DataError)
    with pytest.raises(inklearn.DataError):
        inklearn.GaussianMixture(2).fit(X)


def test_unknown_parameter_names_the_known_ones():
    X, _, _ = blobs()
    with pytest.raises(inklearn.ConfigError, match=r"/bogus: unknown parameter 'bogus'; known parameters: components"):
        inklearn.fit_mixture("gmm", X, bogus=1)
    with pytest.raises(ValueError, match="/tol"):
        inklearn.fit_mixture("gmm", X, tol=-1.0)


def test_unknown_plugin_and_wrong_kind_are_plugin_load_errors():
    X, _, _ = blobs()
    with pytest.raises(inklearn.PluginLoadError, match="unknown plugin 'nope'"):
        inklearn.fit_mixture("nope", X)
    with pytest.raises(inklearn.PluginLoadError, match="is a regressor"):
        inklearn.fit_mixture("gmr", X)
    assert issubclass(inklearn.PluginLoadError, inklearn.Error)


def test_shape_errors():
    with pytest.raises(inklearn.DataError, match="2-D"):
        inklearn.fit_mixture("gmm", np.zeros(10))
    m = inklearn.Mixture([1.0], [[0.0, 0.0]], [np.eye(2)])
    with pytest.raises(inklearn.DataError, match="3 features but the mixture is 2-D"):
        m.log_likelihood(np.zeros((4, 3)))


def test_any_memory_layout_gives_the_same_fit():
    X, _, _ = blobs()
    ref = inklearn.fit_mixture("gmm", np.asfortranarray(X), components=3, seed=9)
    for variant in (np.ascontiguousarray(X), X[::-1][::-1], X.astype(np.float32).astype(np.float64),
                    np.asfortranarray(X.astype(np.float32))):
        m = inklearn.fit_mixture("gmm", variant, components=3, seed=9)
        assert np.allclose(m.means, ref.means, atol=1e-5)
