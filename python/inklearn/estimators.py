"""scikit-learn style estimators over inklearn's plugins: GaussianMixture (any mixture-model
plugin: gmm, acagmm, fgmm, fgmm-ceres, ...), GMR (a mixture plus a regressor plugin) and DMP (a
movement-primitive plugin). Pure Python over the compiled core; scikit-learn itself is not
needed, but ``sklearn.base.clone`` and ``GridSearchCV`` work with them."""
import inspect
import json
import os
import tempfile

import numpy as np

from ._inklearn import ConfigError, Mixture, fit_mixture, learn_primitive, regress


class _Estimator:
    """get_params / set_params / repr as scikit-learn's BaseEstimator: the parameters are the
    constructor's keyword arguments, stored unchanged as attributes of the same name."""

    @classmethod
    def _param_names(cls):
        sig = inspect.signature(cls.__init__)
        return sorted(p.name for p in sig.parameters.values() if p.name != "self" and p.kind != p.VAR_KEYWORD)

    def get_params(self, deep=True):
        out = {}
        for name in self._param_names():
            value = getattr(self, name)
            if deep and hasattr(value, "get_params") and not isinstance(value, type):
                out.update({f"{name}__{k}": v for k, v in value.get_params().items()})
            out[name] = value
        return out

    def set_params(self, **params):
        valid = self._param_names()
        nested = {}
        for key, value in params.items():
            name, _, sub = key.partition("__")
            if name not in valid:
                raise ConfigError(f"{type(self).__name__}: unknown parameter '{name}'; known parameters: "
                                  + " ".join(valid))
            if sub:
                nested.setdefault(name, {})[sub] = value
            else:
                setattr(self, name, value)
        for name, sub in nested.items():
            getattr(self, name).set_params(**sub)
        return self

    def __repr__(self):
        defaults = {p.name: p.default for p in inspect.signature(type(self).__init__).parameters.values()}
        changed = [f"{k}={getattr(self, k)!r}" for k in self._param_names()
                   if not _same(getattr(self, k), defaults.get(k))]
        return f"{type(self).__name__}({', '.join(changed)})"

    def _check_fitted(self, attribute):
        if not hasattr(self, attribute):
            raise ConfigError(f"this {type(self).__name__} is not fitted yet; call fit first")


def _same(a, b):
    try:
        return bool(a == b) if not isinstance(a, np.ndarray) and not isinstance(b, np.ndarray) else a is b
    except Exception:
        return a is b


def _seed(random_state):
    """The run seed: an int as given, a numpy RandomState/Generator draws one, None draws from
    numpy's global generator (as scikit-learn, a different fit each time)."""
    if random_state is None:
        return int(np.random.randint(1, 2**31 - 1))
    if isinstance(random_state, (int, np.integer)):
        if random_state < 0:
            raise ConfigError(f"random_state must be >= 0, got {random_state}")
        return int(random_state)
    if isinstance(random_state, np.random.RandomState):
        return int(random_state.randint(1, 2**31 - 1))
    if isinstance(random_state, np.random.Generator):
        return int(random_state.integers(1, 2**31 - 1))
    raise ConfigError(f"random_state must be None, an int or a numpy RandomState/Generator, got {random_state!r}")


def _samples(X, name="X"):
    """X as an array of floats without copying a float64 array (the core copies at most once)."""
    a = np.asarray(X)
    if a.dtype != np.float64:  # converted once, straight into the column-major layout the core reads
        a = np.asfortranarray(a, dtype=np.float64)
    if a.ndim != 2:
        raise ConfigError(f"{name}: expected a 2-D array (n_samples, n_features), got shape {a.shape}")
    return a


def _init_array(value, name, shape, meaning):
    """A start array of GaussianMixture (means_init, ...) as floats of the expected shape."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise ConfigError(f"{name}: expected an array of numbers of shape {shape} {meaning}: {e}") from None
    if a.shape != tuple(shape):
        raise ConfigError(f"{name}: expected shape {tuple(shape)} {meaning}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{name}: contains NaN or infinity")
    return a


class GaussianMixture(_Estimator):
    """A mixture model fitted by an inklearn mixture plugin, with scikit-learn's GaussianMixture
    interface.

    plugin: "gmm" (full-covariance GMM), "acagmm", "fgmm", "fgmm-ceres" (curved-axis, 2-D) or any
    other mixture-model plugin loaded. ``n_components``, ``max_iter``, ``tol`` and ``reg_covar``
    are the plugins' shared parameters; note that ``tol`` is inklearn's rule, a relative change
    of the total log-likelihood (|L_t - L_{t-1}| < tol |L_{t-1}|), not scikit-learn's absolute
    change of the mean. ``init_params`` is the plugin's ``init`` (None: the plugin's default);
    ``weights_init``/``means_init``/``precisions_init`` start EM from a given mixture (gmm only;
    without precisions_init every component starts with the covariance of X). ``plugin_params``
    holds any other parameter of the plugin (see ``inklearn.describe(plugin)``).

    Fitted: ``mixture_`` (an inklearn.Mixture), ``weights_``, ``means_``, ``covariances_``,
    ``precisions_``, ``converged_``, ``n_iter_``, ``lower_bound_`` (mean log-likelihood of the
    training data), ``n_features_in_``, and the axis fields of every component: ``axis_types_``,
    ``translations_``, ``rotations_``, ``curvatures_``, ``offsets_``, ``sigma1_``, ``sigma2_``.
    """

    def __init__(self, n_components=1, *, plugin="gmm", max_iter=100, tol=1e-6, reg_covar=1e-6, random_state=None,
                 init_params=None, weights_init=None, means_init=None, precisions_init=None, plugin_params=None):
        self.n_components = n_components
        self.plugin = plugin
        self.max_iter = max_iter
        self.tol = tol
        self.reg_covar = reg_covar
        self.random_state = random_state
        self.init_params = init_params
        self.weights_init = weights_init
        self.means_init = means_init
        self.precisions_init = precisions_init
        self.plugin_params = plugin_params

    def _params(self):
        p = {"components": self.n_components, "max_iter": self.max_iter, "tol": self.tol, "reg_covar": self.reg_covar}
        if self.init_params is not None:
            p["init"] = self.init_params
        p.update(self.plugin_params or {})
        return p

    def _start_file(self, X):
        """The given start as a mixture document in a temporary file (the gmm plugin's init_mixture)."""
        k, d = self.n_components, X.shape[1]
        means = _init_array(self.means_init, "means_init", (k, d), "(n_components, n_features)")
        weights = (np.full(k, 1.0 / k) if self.weights_init is None
                   else _init_array(self.weights_init, "weights_init", (k,), "(n_components,)"))
        if self.precisions_init is None:
            covariances = np.repeat(np.atleast_2d(np.cov(X, rowvar=False))[None], k, axis=0)
        else:
            precisions = _init_array(self.precisions_init, "precisions_init", (k, d, d),
                                     "(n_components, n_features, n_features)")
            try:
                covariances = np.linalg.inv(precisions)
            except np.linalg.LinAlgError:
                raise ConfigError("precisions_init: a precision matrix is singular") from None
        doc = Mixture(weights / weights.sum(), means, covariances).to_json()
        fd, path = tempfile.mkstemp(prefix="inklearn-start-", suffix=".json")
        with os.fdopen(fd, "w") as f:
            json.dump(doc, f)
        return path

    def fit(self, X, y=None):
        """Fits the mixture to the rows of X; returns self."""
        X = _samples(X)
        params = self._params()
        start = None
        if self.means_init is not None:
            start = self._start_file(X)
            params.update({"init": "mixture", "init_mixture": start})
        try:
            self.mixture_ = fit_mixture(self.plugin, X, seed=_seed(self.random_state), params=params)
        finally:
            if start is not None:
                os.unlink(start)
        self._set_fitted(X)
        return self

    def _set_fitted(self, X):
        m = self.mixture_
        self.weights_, self.means_, self.covariances_ = m.weights, m.means, m.covariances
        self.precisions_ = np.linalg.inv(self.covariances_)
        self.converged_, self.n_iter_ = m.converged, m.n_iter
        self.lower_bound_ = m.log_likelihood(X) / X.shape[0]
        self.n_features_in_ = X.shape[1]
        self.axis_types_ = m.types
        self.translations_, self.rotations_ = m.translations, m.rotations
        self.curvatures_, self.offsets_ = m.curvatures, m.offsets
        self.sigma1_, self.sigma2_ = m.sigma1, m.sigma2

    def fit_predict(self, X, y=None):
        return self.fit(X).predict(X)

    def predict(self, X):
        """The most probable component of each row."""
        return np.argmax(self.predict_proba(X), axis=1)

    def predict_proba(self, X):
        """(N, K) posterior probabilities."""
        self._check_fitted("mixture_")
        return self.mixture_.responsibilities(_samples(X))

    def score_samples(self, X):
        """log p(x) of each row."""
        self._check_fitted("mixture_")
        return self.mixture_.score_samples(_samples(X))

    def score(self, X, y=None):
        """Mean log-likelihood of the rows of X (higher is better, as GridSearchCV expects)."""
        return float(np.mean(self.score_samples(X)))

    def bic(self, X):
        """Bayesian information criterion on X (lower is better)."""
        self._check_fitted("mixture_")
        return self.mixture_.bic(_samples(X))

    def aic(self, X):
        """Akaike information criterion on X (lower is better)."""
        self._check_fitted("mixture_")
        return -2.0 * self.mixture_.log_likelihood(_samples(X)) + 2.0 * self.mixture_.free_parameters

    def sample(self, n_samples=1):
        """(X, labels): n_samples drawn from the mixture, sorted by component."""
        self._check_fitted("mixture_")
        return self.mixture_.sample(int(n_samples), seed=_seed(self.random_state))

    def axes(self, X):
        """(component, L1, L2) of each row: its component, position along and distance to that axis."""
        self._check_fitted("mixture_")
        return self.mixture_.axes(_samples(X))


class GMR(_Estimator):
    """Gaussian mixture regression: a mixture (a GaussianMixture, default 5 components of gmm) over
    the joint rows [X, y], conditioned on the X dimensions by regressor plugin ``plugin`` (gmr).

    Fitted: ``mixture_`` (the fitted GaussianMixture), ``n_features_in_``, ``n_outputs_``.
    """

    def __init__(self, mixture=None, *, plugin="gmr", regressor_params=None):
        self.mixture = mixture
        self.plugin = plugin
        self.regressor_params = regressor_params

    def fit(self, X, y):
        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float)
        X2 = X.reshape(-1, 1) if X.ndim == 1 else X
        y2 = y.reshape(-1, 1) if y.ndim == 1 else y
        if X2.shape[0] != y2.shape[0]:
            raise ConfigError(f"X has {X2.shape[0]} rows but y has {y2.shape[0]}")
        model = GaussianMixture(5) if self.mixture is None else self.mixture
        self.mixture_ = type(model)(**model.get_params(deep=False)).fit(np.hstack([X2, y2]))
        self.n_features_in_, self.n_outputs_ = X2.shape[1], y2.shape[1]
        self._y_1d = y.ndim == 1
        return self

    def predict(self, X, return_cov=False):
        """Conditional mean (Q, outputs) at the rows of X; with return_cov also the covariances
        (Q, outputs, outputs)."""
        self._check_fitted("mixture_")
        X = np.asarray(X, dtype=float)
        X2 = X.reshape(-1, 1) if X.ndim == 1 else X
        d = self.n_features_in_
        mean, cov = regress(self.plugin, self.mixture_.mixture_, X2, input_dims=list(range(d)),
                            output_dims=list(range(d, d + self.n_outputs_)), **(self.regressor_params or {}))
        if self._y_1d:
            mean, cov = mean[:, 0], cov[:, 0, 0]
        return (mean, cov) if return_cov else mean

    def score(self, X, y):
        """R^2 of the conditional mean (as scikit-learn regressors)."""
        y = np.asarray(y, dtype=float)
        pred = self.predict(X)
        ss_res = float(np.sum((y - pred) ** 2))
        ss_tot = float(np.sum((y - np.mean(y, axis=0)) ** 2))
        return 1.0 - ss_res / ss_tot if ss_tot > 0 else 0.0


class DMP(_Estimator):
    """A dynamic movement primitive (plugin ``plugin``, default dmp) learnt from one
    demonstration: fit(time, position), then predict() reproduces it and predict(start, goal,
    time_scale) generalises it. ``plugin_params`` holds the plugin's other parameters.

    Fitted: ``primitive_`` (an inklearn.MovementPrimitive), ``parameters_`` (the learnt weights,
    gains, start, goal, duration).
    """

    def __init__(self, n_basis=80, *, alpha_z=25.0, plugin="dmp", plugin_params=None, random_state=1):
        self.n_basis = n_basis
        self.alpha_z = alpha_z
        self.plugin = plugin
        self.plugin_params = plugin_params
        self.random_state = random_state

    def fit(self, time, position):
        params = {"n_basis": self.n_basis, "alpha_z": self.alpha_z, **(self.plugin_params or {})}
        self.primitive_ = learn_primitive(time, position, plugin=self.plugin, seed=_seed(self.random_state), **params)
        self.parameters_ = self.primitive_.parameters
        return self

    def predict(self, start=None, goal=None, time_scale=1.0, dt=0.0):
        """(time, position) of a rollout: the demonstration's start and goal unless given."""
        self._check_fitted("primitive_")
        return self.primitive_.rollout(start=None if start is None else np.asarray(start, dtype=float),
                                       goal=None if goal is None else np.asarray(goal, dtype=float),
                                       time_scale=float(time_scale), dt=float(dt))
