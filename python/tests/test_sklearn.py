"""The scikit-learn style estimators: agreement with scikit-learn's GaussianMixture, clone and
GridSearchCV, the curved-axis plugins through the same estimator, GMR and DMP."""
import numpy as np
import pytest

import inklearn
from conftest import arc, blobs

sklearn = pytest.importorskip("sklearn")
from sklearn.base import clone  # noqa: E402
from sklearn.mixture import GaussianMixture as SkGaussianMixture  # noqa: E402
from sklearn.model_selection import GridSearchCV, KFold  # noqa: E402


def start(X):
    """A common, deliberately rough start: the blobs' centres moved by 1, equal weights, unit precisions."""
    means = np.array([[1.0, 1.0], [7.0, 0.0], [2.0, 6.0]])
    return np.full(3, 1 / 3), means, np.repeat(np.eye(2)[None], 3, axis=0)


def test_same_mean_log_likelihood_as_sklearn_from_the_same_start():
    X, _, _ = blobs()
    w, mu, prec = start(X)
    ours = inklearn.GaussianMixture(3, tol=1e-12, max_iter=2000, reg_covar=1e-6, weights_init=w, means_init=mu,
                                    precisions_init=prec).fit(X)
    theirs = SkGaussianMixture(3, covariance_type="full", tol=1e-12, max_iter=2000, reg_covar=1e-6, weights_init=w,
                               means_init=mu, precisions_init=prec).fit(X)
    assert ours.converged_ and theirs.converged_
    assert abs(ours.score(X) - theirs.score(X)) <= 1e-4 * abs(theirs.score(X))
    assert abs(ours.lower_bound_ - theirs.score(X)) <= 1e-4 * abs(theirs.score(X))
    order = np.lexsort(ours.means_.T), np.lexsort(theirs.means_.T)
    assert np.allclose(ours.means_[order[0]], theirs.means_[order[1]], atol=1e-4)
    assert np.allclose(ours.covariances_[order[0]], theirs.covariances_[order[1]], atol=1e-4)
    assert np.allclose(ours.score_samples(X[:50]), theirs.score_samples(X[:50]), rtol=1e-4)
    assert ours.bic(X) == pytest.approx(theirs.bic(X), rel=1e-4)
    assert ours.aic(X) == pytest.approx(theirs.aic(X), rel=1e-4)


def test_estimator_interface():
    X, labels, _ = blobs()
    gm = inklearn.GaussianMixture(3, random_state=0).fit(X)
    assert gm.n_features_in_ == 2 and gm.n_iter_ >= 1 and gm.converged_
    pred = gm.predict(X)
    # the components are the blobs: every blob maps to one component
    assert all(len(set(pred[labels == k])) == 1 for k in range(3))
    assert np.allclose(gm.predict_proba(X).sum(axis=1), 1)
    S, y = gm.sample(3000)
    assert S.shape == (3000, 2) and set(y) == {0, 1, 2}
    assert np.allclose(gm.precisions_[0] @ gm.covariances_[0], np.eye(2))
    again = inklearn.GaussianMixture(3, random_state=0).fit(X)
    assert np.array_equal(again.means_, gm.means_)  # same random_state, same fit


def test_clone_and_grid_search_over_n_components():
    X, _, _ = blobs()
    gm = inklearn.GaussianMixture(2, random_state=1, plugin_params={"n_init": 3})
    c = clone(gm)
    assert c is not gm and c.get_params() == gm.get_params()
    search = GridSearchCV(inklearn.GaussianMixture(random_state=1), {"n_components": [1, 2, 3, 4]},
                          cv=KFold(3, shuffle=True, random_state=0))
    search.fit(X)
    scores = search.cv_results_["mean_test_score"]
    assert scores[0] < scores[1] < scores[2]
    assert search.best_params_["n_components"] in (3, 4)
    assert isinstance(search.best_estimator_, inklearn.GaussianMixture)


def test_set_params_rejects_unknown_names():
    gm = inklearn.GaussianMixture()
    assert gm.set_params(n_components=4).n_components == 4
    with pytest.raises(ValueError, match="unknown parameter 'n_comp'"):
        gm.set_params(n_comp=3)
    with pytest.raises(inklearn.ConfigError, match="unknown parameter 'bogus'"):
        inklearn.GaussianMixture(2, plugin_params={"bogus": 1}).fit(blobs()[0])


@pytest.mark.parametrize("plugin", ["fgmm", "acagmm"])
def test_curved_plugins_through_the_same_estimator(plugin):
    X = arc()
    gm = inklearn.GaussianMixture(2, plugin=plugin, random_state=3, tol=1e-5, max_iter=300).fit(X)
    assert gm.means_.shape == (2, 2) and len(gm.axis_types_) == 2
    assert "curved" in gm.axis_types_
    assert gm.curvatures_.shape == (2,) and gm.rotations_.shape == (2, 2, 2)
    # a curved model of a curved stroke beats a Gaussian one with as many components
    gauss = inklearn.GaussianMixture(2, random_state=3).fit(X)
    assert gm.score(X) > gauss.score(X)
    S, _ = gm.sample(2000)
    r = np.hypot(S[:, 0], S[:, 1])
    assert abs(np.median(r) - 40) < 2.0  # samples follow the arc


def test_gmr_recovers_a_function():
    rng = np.random.RandomState(0)
    t = rng.uniform(0, 2 * np.pi, 1500)
    y = np.sin(t) + 0.05 * rng.randn(t.size)
    model = inklearn.GMR(inklearn.GaussianMixture(10, random_state=2)).fit(t, y)
    q = np.linspace(0.5, 5.5, 20)
    mean, var = model.predict(q, return_cov=True)
    assert mean.shape == (20,) and var.shape == (20,)
    assert np.max(np.abs(mean - np.sin(q))) < 0.1
    assert np.all(var > 0) and np.all(var < 0.05)
    assert model.score(t, y) > 0.95
    assert clone(model).get_params()["mixture__n_components"] == 10


def test_dmp_estimator():
    t = np.linspace(0, 2, 201)
    pos = np.column_stack([t, np.sin(t)])
    dmp = inklearn.DMP(n_basis=40).fit(t, pos)
    time, x = dmp.predict()
    assert np.linalg.norm(x[-1] - pos[-1]) < 0.02
    _, g = dmp.predict(start=[0, 1], goal=[3, 0])
    assert np.allclose(g[0], [0, 1]) and np.linalg.norm(g[-1] - [3, 0]) < 0.05
    assert dmp.parameters_ and clone(dmp).n_basis == 40
