#!/usr/bin/env python3
"""scikit-learn GaussianMixture on the files written by gmm_em_bench (data_<N>.csv, init_<N>.json).

Prints one JSON line per measurement, in the format of bench/common/bench_util.hpp:
- task gmm_em_fixed_iters: exactly --iters EM iterations (tol = 0, n_init = 1) from the same
  initial mixture (weights_init, means_init, precisions_init), one thread;
- task gmm_em_tol: to convergence from the same start, twice: with sklearn's own tol = 1e-6
  (absolute change of the per-sample mean log-likelihood) and with the tolerance matched to
  inklearn's rule (|L_t - L_{t-1}| < 1e-6 |L_{t-1}| on the total L, i.e. an absolute tol of
  1e-6 |L/N| on the mean, with |L/N| taken from the first run).

Usage: sklearn_gmm.py --data DIR [--sizes 1000,10000,100000] [--iters 100] [--reps-scale 1]
"""
import argparse
import json
import statistics
import sys
import time
import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import GaussianMixture
from threadpoolctl import threadpool_info, threadpool_limits

REG_COVAR = 1e-6


def load_start(path):
    """Weights, means and precision matrices of an inklearn mixture JSON."""
    with open(path) as f:
        doc = json.load(f)
    comps = doc["components"]
    weights = np.array([c["weight"] for c in comps])
    means = np.array([c["mean"] for c in comps])
    covs = np.array([c["covariance"] for c in comps])
    return weights / weights.sum(), means, np.linalg.inv(covs)


def reps_for(n, scale):
    base = 15 if n <= 1000 else 7 if n <= 10000 else 5
    return max(1, round(base * scale))


def timed(make, x, reps, warmup=1):
    """min/median/max wall seconds and median process CPU seconds of make().fit(x), and the last
    fitted model."""
    for _ in range(warmup):
        make().fit(x)
    times, cpu = [], []
    model = None
    for _ in range(reps):
        model = make()
        t0, c0 = time.perf_counter(), time.process_time()
        model.fit(x)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return model, {"reps": reps, "min_s": min(times), "median_s": statistics.median(times), "max_s": max(times),
                   "cpu_median_s": statistics.median(cpu)}


def emit(fields):
    print(json.dumps(fields), flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True)
    ap.add_argument("--sizes", default="1000,10000,100000")
    ap.add_argument("--iters", type=int, default=100)
    ap.add_argument("--reps-scale", type=float, default=1.0)
    args = ap.parse_args()
    warnings.simplefilter("ignore", ConvergenceWarning)  # tol = 0 never "converges", by design

    with threadpool_limits(limits=1):
        # threadpoolctl does not know every BLAS (Debian's ATLAS, say): also name the libraries mapped.
        blas = {"pools": [{k: p.get(k) for k in ("internal_api", "num_threads", "version")} for p in threadpool_info()],
                "libraries": sorted({line.split()[-1] for line in open("/proc/self/maps")
                                     if any(s in line for s in ("blas", "atlas", "lapack", "mkl"))})}
        for n in (int(float(s)) for s in args.sizes.split(",")):
            x = np.loadtxt(f"{args.data}/data_{n}.csv", delimiter=",")
            w0, m0, p0 = load_start(f"{args.data}/init_{n}.json")
            k = len(w0)

            def make(max_iter, tol):
                return lambda: GaussianMixture(
                    n_components=k, covariance_type="full", tol=tol, reg_covar=REG_COVAR, max_iter=max_iter,
                    n_init=1, init_params="random_from_data", weights_init=w0, means_init=m0,
                    precisions_init=p0, random_state=0)

            common = {"N": n, "D": x.shape[1], "K": k, "threads": 1}
            model, t = timed(make(args.iters, 0.0), x, reps_for(n, args.reps_scale))
            emit({**common, "task": "gmm_em_fixed_iters", "impl": "sklearn", "iterations": int(model.n_iter_),
                  "per_iter_median_s": t["median_s"] / model.n_iter_,
                  "cpu_per_iter_median_s": t["cpu_median_s"] / model.n_iter_,
                  "final_loglik": float(model.score(x) * n), "blas": blas, **t})

            own, t = timed(make(100000, 1e-6), x, max(1, reps_for(n, args.reps_scale) // 2), warmup=0)
            own_mean = float(own.score(x))
            emit({**common, "task": "gmm_em_tol", "impl": "sklearn", "tol": 1e-6,
                  "tol_rule": "sklearn: |l_t - l_{t-1}| < tol, l = mean log-likelihood",
                  "iterations": int(own.n_iter_), "converged": bool(own.converged_),
                  "final_loglik": own_mean * n, "mean_loglik": own_mean, **t})

            matched_tol = 1e-6 * abs(own_mean)
            matched, t = timed(make(100000, matched_tol), x, max(1, reps_for(n, args.reps_scale) // 2), warmup=0)
            mean = float(matched.score(x))
            emit({**common, "task": "gmm_em_tol", "impl": "sklearn_matched", "tol": matched_tol,
                  "tol_rule": "sklearn with tol = 1e-6 |l|: inklearn's relative rule on the total",
                  "iterations": int(matched.n_iter_), "converged": bool(matched.converged_),
                  "final_loglik": mean * n, "mean_loglik": mean, **t})
    return 0


if __name__ == "__main__":
    sys.exit(main())
