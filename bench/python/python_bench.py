#!/usr/bin/env python3
"""Benchmarks of the Python module (bench/python/README.md). One JSON line per measurement, in
the format of bench/common/bench_util.hpp (task, impl, sizes, reps, min_s, median_s, max_s, plus
task-specific fields):

- fit_overhead: fit_mixture("gmm") on 100 2-D points, K = 2; the overhead is the wall time of
  the Python call minus the fit's own wall time measured inside core (Mixture.seconds), i.e.
  argument conversion, plugin creation and parameter checks, GIL release and result wrapping.
- gmm_fit_1e5: inklearn.GaussianMixture.fit vs sklearn.mixture.GaussianMixture.fit on the same
  1e5 3-D points, K = 8, in this process, (a) exactly --iters EM iterations from the same start
  (tol = 0), (b) to convergence from the same start (inklearn tol 1e-6 relative on the total
  log-likelihood, sklearn tol 1e-6 |mean log-likelihood| absolute: the same rule, see
  bench/gmm/README.md). One thread for both (threadpool_limits, OMP_NUM_THREADS=1).
- threads: two GaussianMixture fits in two Python threads vs the same two one after the other
  (wall and process CPU), showing the released GIL.

Usage: python_bench.py [--reps-scale 1] [--iters 100] [--skip-sklearn] [--tasks overhead,gmm,threads]
"""
import argparse
import json
import statistics
import threading
import time
import warnings

import numpy as np

import inklearn


def emit(fields):
    print(json.dumps(fields), flush=True)


def timing(times):
    return {"reps": len(times), "min_s": min(times), "median_s": statistics.median(times), "max_s": max(times)}


def fit_overhead(reps):
    rng = np.random.RandomState(1)
    X = np.vstack([rng.randn(50, 2), rng.randn(50, 2) + 5])
    params = dict(components=2, n_init=1, max_iter=20)
    for _ in range(50):
        inklearn.fit_mixture("gmm", X, **params)
    wall, inner, over = [], [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        m = inklearn.fit_mixture("gmm", X, **params)
        w = time.perf_counter() - t0
        wall.append(w)
        inner.append(m.seconds)
        over.append(w - m.seconds)
    # Mixture.params resolves the parameters once more (core's Params::resolve, a JSON Schema check, as
    # PluginRegistry::create does inside every fit): the share of the overhead that is core's validation.
    resolve = []
    for _ in range(reps):
        t0 = time.perf_counter()
        m.params
        resolve.append(time.perf_counter() - t0)
    emit({"task": "fit_overhead", "impl": "inklearn.fit_mixture", "N": 100, "D": 2, "K": 2, **timing(wall),
          "core_fit_median_s": statistics.median(inner), "overhead_median_us": 1e6 * statistics.median(over),
          "overhead_min_us": 1e6 * min(over), "param_validation_median_us": 1e6 * statistics.median(resolve),
          "goal_us": 50})


def mixture_data(n, seed=11):
    """8 overlapping 3-D Gaussians (means uniform in [-6, 6]^3, covariances A A^T / 3 + 0.3 I)."""
    rng = np.random.RandomState(seed)
    means = rng.uniform(-6, 6, (8, 3))
    covs = []
    for _ in range(8):
        a = rng.randn(3, 3)
        covs.append(a @ a.T / 3 + 0.3 * np.eye(3))
    w = rng.uniform(0.5, 1.5, 8)
    labels = rng.choice(8, size=n, p=w / w.sum())
    return np.vstack([rng.multivariate_normal(means[k], covs[k]) for k in labels])


def timed_fit(make, X, reps):
    make().fit(X)  # warm-up
    wall, cpu, model = [], [], None
    for _ in range(reps):
        model = make()
        t0, c0 = time.perf_counter(), time.process_time()
        model.fit(X)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return model, {**timing(wall), "cpu_median_s": statistics.median(cpu)}


def gmm_fit(reps, iters, skip_sklearn):
    from threadpoolctl import threadpool_limits
    X = mixture_data(100000)
    start = inklearn.fit_mixture("gmm", X, components=8, max_iter=0, seed=7)  # k-means++ start, no EM
    w, mu, prec = start.weights, start.means, np.linalg.inv(start.covariances)
    init = dict(weights_init=w, means_init=mu, precisions_init=prec)
    base = {"task": "gmm_fit_1e5", "N": X.shape[0], "D": 3, "K": 8}
    ours, mean_ll = {}, None
    for mode, kw in (("fixed_iters", dict(tol=0, max_iter=iters)), ("tol", dict(tol=1e-6, max_iter=1000))):
        m, t = timed_fit(lambda: inklearn.GaussianMixture(8, reg_covar=1e-6, **init, **kw), X, reps)
        ours[mode] = t
        mean_ll = abs(m.score(X))  # of the converged fit (the last mode): sklearn's matched tol
        emit({**base, "mode": mode, "impl": "inklearn.GaussianMixture", "iterations": int(m.n_iter_),
              "mean_loglik": m.score(X), **t})
    if skip_sklearn:
        return
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.mixture import GaussianMixture
    warnings.simplefilter("ignore", ConvergenceWarning)
    with threadpool_limits(limits=1):
        for mode, kw in (("fixed_iters", dict(tol=0, max_iter=iters)), ("tol", dict(tol=1e-6 * mean_ll, max_iter=1000))):
            m, t = timed_fit(lambda: GaussianMixture(8, covariance_type="full", reg_covar=1e-6, n_init=1,
                                                     init_params="random_from_data", **init, **kw), X, reps)
            emit({**base, "mode": mode, "impl": "sklearn.GaussianMixture", "iterations": int(m.n_iter_),
                  "mean_loglik": m.score(X), **t,
                  "ratio_sklearn_over_inklearn_median": t["median_s"] / ours[mode]["median_s"],
                  "ratio_sklearn_over_inklearn_min": t["min_s"] / ours[mode]["min_s"],
                  "ratio_sklearn_over_inklearn_cpu": t["cpu_median_s"] / ours[mode]["cpu_median_s"], "goal": 5})


def threads(reps):
    X = [mixture_data(50000, seed=s) for s in (1, 2)]
    make = [lambda i=i: inklearn.GaussianMixture(8, tol=0, max_iter=60, random_state=1 + i) for i in range(2)]
    serial, parallel, cpu_s, cpu_p = [], [], [], []
    for _ in range(reps):
        t0, c0 = time.perf_counter(), time.process_time()
        for i in range(2):
            make[i]().fit(X[i])
        serial.append(time.perf_counter() - t0)
        cpu_s.append(time.process_time() - c0)
        workers = [threading.Thread(target=lambda i=i: make[i]().fit(X[i])) for i in range(2)]
        t0, c0 = time.perf_counter(), time.process_time()
        for t in workers:
            t.start()
        for t in workers:
            t.join()
        parallel.append(time.perf_counter() - t0)
        cpu_p.append(time.process_time() - c0)
    emit({"task": "threads", "impl": "two fits one after the other", "N": 50000, "K": 8, **timing(serial),
          "cpu_median_s": statistics.median(cpu_s)})
    emit({"task": "threads", "impl": "two fits in two threads", "N": 50000, "K": 8, **timing(parallel),
          "cpu_median_s": statistics.median(cpu_p),
          "speedup_median": statistics.median(serial) / statistics.median(parallel),
          "cpu_over_wall_median": statistics.median(cpu_p) / statistics.median(parallel)})


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps-scale", type=float, default=1.0)
    ap.add_argument("--iters", type=int, default=100)
    ap.add_argument("--skip-sklearn", action="store_true")
    ap.add_argument("--tasks", default="overhead,gmm,threads")
    args = ap.parse_args()
    tasks = args.tasks.split(",")
    scale = lambda n: max(1, round(n * args.reps_scale))  # noqa: E731
    if "overhead" in tasks:
        fit_overhead(scale(2000))
    if "gmm" in tasks:
        gmm_fit(scale(5), args.iters, args.skip_sklearn)
    if "threads" in tasks:
        threads(scale(5))


if __name__ == "__main__":
    main()
