"""The GIL is released during fits, regressions and rollouts, so Python threads run them in
parallel. Checked without timing thresholds: core measures each fit's own wall time, so two
threads that start together must have overlapping fit intervals. With the GIL held during the
fit they could not overlap at all, however loaded the machine is; with it released they
overlap even on one core (the threads are interleaved). The speed-up itself is a benchmark
(bench/python)."""
import threading
import time

import numpy as np

import inklearn


def data(n=60000, seed=0):
    rng = np.random.RandomState(seed)
    return np.vstack([rng.randn(n // 4, 3) + c for c in ([0, 0, 0], [6, 0, 0], [0, 6, 0], [0, 0, 6])])


def fit_intervals(fit, n_threads=2):
    barrier = threading.Barrier(n_threads)
    intervals = [None] * n_threads

    def work(i):
        barrier.wait()
        seconds = fit(i)
        end = time.perf_counter()
        intervals[i] = (end - seconds, end)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n_threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return intervals


def test_two_fits_overlap_in_time():
    X = [data(seed=0), data(seed=1)]
    # tol 0 and a fixed iteration count: each fit lasts a good fraction of a second
    intervals = fit_intervals(lambda i: inklearn.fit_mixture("gmm", X[i], components=4, tol=0, max_iter=40,
                                                             n_init=1, seed=1 + i).seconds)
    (a0, a1), (b0, b1) = intervals
    overlap = min(a1, b1) - max(a0, b0)
    shorter = min(a1 - a0, b1 - b0)
    assert overlap > 0.5 * shorter, f"fit intervals {intervals} do not overlap: the GIL was held"


def test_python_runs_while_a_fit_runs():
    X = data(seed=2)
    done = threading.Event()
    result = {}

    def fit():
        result["m"] = inklearn.fit_mixture("gmm", X, components=4, tol=0, max_iter=40, n_init=1)
        done.set()

    worker = threading.Thread(target=fit)
    last, gap, ticks = time.perf_counter(), 0.0, 0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        gap, last, ticks = max(gap, now - last), now, ticks + 1
    worker.join()
    seconds = result["m"].seconds
    # held GIL: this loop would stall for the whole fit (gap ~ seconds)
    assert gap < 0.5 * seconds, f"the main thread stalled {gap:.3f} s during a {seconds:.3f} s fit"
    assert ticks > 100


def test_python_runs_while_a_pipeline_runs(tmp_path):
    from test_host import character_config
    cfg = character_config(tmp_path)
    done = threading.Event()

    def work():
        inklearn.run(cfg, tmp_path / "out")
        done.set()

    worker = threading.Thread(target=work)
    start = last = time.perf_counter()
    gap = 0.0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    worker.join()
    wall = time.perf_counter() - start
    assert (tmp_path / "out" / "metrics.json").is_file()
    assert gap < 0.5 * wall, f"the main thread stalled {gap:.3f} s during a {wall:.3f} s run"
