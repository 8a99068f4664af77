#!/usr/bin/env python3
"""Ratio summary of the GMM EM benchmark lines (gmm_em_bench + sklearn_gmm.py) read from stdin."""
import json
import sys


def main():
    rows = [json.loads(line) for line in sys.stdin if line.startswith("{")]
    fixed = {(r["N"], r["impl"]): r for r in rows if r["task"] == "gmm_em_fixed_iters"}
    tol = {(r["N"], r["impl"]): r for r in rows if r["task"] == "gmm_em_tol"}
    sizes = sorted({n for n, _ in fixed})

    print("\nGMM EM, full covariances, D=3, K=8, same start, fixed iterations, one thread")
    print("per-iteration wall and process-CPU seconds (medians over reps); ratio = inklearn / peer from the")
    print("wall medians, the wall minima and the CPU medians (CPU is robust when other jobs share the cores);")
    print("rel dL = (logL inklearn - logL peer) / |logL peer| after the same iterations")
    print(f"{'N':>7} {'impl':>10} {'iters':>5} {'wall/iter':>11} {'cpu/iter':>11} {'ratio med':>9} {'ratio min':>9}"
          f" {'ratio cpu':>9} {'final logL':>17} {'rel dL':>9}")
    for n in sizes:
        ink = fixed.get((n, "inklearn"))
        for impl in ("inklearn", "armadillo", "sklearn"):
            r = fixed.get((n, impl))
            if r is None:
                continue
            if ink is None or r is ink:
                med = low = cpu = rel = "-"
            else:
                med = f"{ink['per_iter_median_s'] / r['per_iter_median_s']:.3f}"
                low = f"{(ink['min_s'] / ink['iterations']) / (r['min_s'] / r['iterations']):.3f}"
                cpu = f"{ink['cpu_per_iter_median_s'] / r['cpu_per_iter_median_s']:.3f}"
                rel = f"{(ink['final_loglik'] - r['final_loglik']) / abs(r['final_loglik']):.1e}"
            print(f"{n:>7} {impl:>10} {r['iterations']:>5} {r['per_iter_median_s'] * 1e3:>9.3f}ms"
                  f" {r['cpu_per_iter_median_s'] * 1e3:>9.3f}ms {med:>9} {low:>9} {cpu:>9}"
                  f" {r['final_loglik']:>17.6f} {rel:>9}")

    print("\nTo convergence from the same start at tol 1e-6 (inklearn: relative change of the total logL;")
    print("sklearn: absolute change of the mean logL; sklearn_matched: sklearn with tol = 1e-6 |mean logL|)")
    print(f"{'N':>7} {'impl':>16} {'iterations':>10} {'converged':>9} {'final logL':>17} {'rel diff to inklearn':>21}")
    for n in sizes:
        ink = tol.get((n, "inklearn"))
        for impl in ("inklearn", "sklearn", "sklearn_matched"):
            r = tol.get((n, impl))
            if r is None:
                continue
            diff = f"{(r['final_loglik'] - ink['final_loglik']) / abs(ink['final_loglik']):.2e}" if ink else "-"
            print(f"{n:>7} {impl:>16} {r['iterations']:>10} {str(r['converged']):>9} {r['final_loglik']:>17.6f}"
                  f" {diff:>21}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
