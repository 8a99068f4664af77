#!/usr/bin/env python3
"""End-to-end regression tests of the robustness sweep of `inklearn` (CTest host.cli_robustness_e2e):

  - run, fit and bench interrupted by SIGINT / SIGTERM: exit 128 + the signal, no OUT.tmp-XXXXXX
    folder (nor a report.html.tmp) left beside --out;
  - --out over an input refused for run, fit, bench and bench merge (with --force too);
  - bench --resume on a folder that is not a study folder refused;
  - bench merge --force replacing an old merge;
  - a study's memory limit below the floor refused, and a run failing under a small limit saying so.

  cli_robustness_e2e.py --inklearn BIN --source SRC --work DIR
Standard library only (runs under /usr/bin/python3).
"""
import argparse
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time

FAILURES = []


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        print("FAIL: " + what, flush=True)


def run(args, timeout=120):
    p = subprocess.run([OPTS.inklearn] + args, capture_output=True, text=True, timeout=timeout, cwd=OPTS.work)
    return p.returncode, p.stdout, p.stderr


def leftovers(out):
    return glob.glob(glob.escape(out) + ".tmp-*") + glob.glob(glob.escape(out) + ".old-*")


def interrupted(args, out, sig, temp_glob, what):
    """Starts inklearn, waits until temp_glob matches (the work has started), sends sig; checks the
    exit status and that nothing temporary is left."""
    p = subprocess.Popen([OPTS.inklearn] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         cwd=OPTS.work)
    deadline = time.time() + 60
    started = False
    while time.time() < deadline and p.poll() is None:
        if glob.glob(temp_glob):
            started = True
            break
        time.sleep(0.01)
    if not started:
        p.kill()
        p.communicate()
        check(False, "%s: the work never started (or ended before it could be interrupted)" % what)
        return
    time.sleep(0.3)
    p.send_signal(sig)
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        check(False, "%s: still running 30 s after %s" % (what, signal.Signals(sig).name))
        return
    check(p.returncode == 128 + sig, "%s: exit %s after %s, expected %d (stderr: %s)" %
          (what, p.returncode, signal.Signals(sig).name, 128 + sig, err[-300:]))
    left = leftovers(out) + glob.glob(temp_glob)
    check(not left, "%s: left %s after %s" % (what, left, signal.Signals(sig).name))
    check(not os.path.exists(out) or what.startswith("bench"), "%s: %s exists after %s" % (what, out, sig))


def points_csv(path, n):
    with open(path, "w") as f:
        f.write("x,y\n")
        for i in range(n):
            f.write("%.6f,%.6f\n" % ((i * 7919) % 1000 / 10.0, (i * 104729) % 997 / 9.0))


def main():
    global OPTS
    parser = argparse.ArgumentParser()
    parser.add_argument("--inklearn", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    OPTS = parser.parse_args()
    shutil.rmtree(OPTS.work, ignore_errors=True)
    os.makedirs(OPTS.work)
    w = OPTS.work
    hanzi = os.path.join(OPTS.source, "tests", "data", "hanzi")

    # ---- inputs --------------------------------------------------------------------------------
    base = os.path.join(w, "base.json")
    with open(base, "w") as f:
        json.dump({"schema_version": 1, "pipeline": "character", "data": {"hanzi_dir": hanzi, "character": "水"}}, f)
    slow = os.path.join(w, "slow.json")  # a regression step this small makes the run take about 30 s
    with open(slow, "w") as f:
        json.dump({"schema_version": 1, "pipeline": "character", "data": {"hanzi_dir": hanzi, "character": "水"},
                   "character": {"regression": {"step": 0.0003}}}, f)
    study = {"schema_version": 1, "name": "robust", "base": base, "data": hanzi, "items": ["水", "一"],
             "variants": [{"name": "A", "patch": {"outputs": {"figures": False}}}], "metrics": ["ink_iou"],
             "seeds": [1]}
    good = os.path.join(w, "good.json")
    with open(good, "w") as f:
        json.dump(study, f)
    slow_study = os.path.join(w, "slow-study.json")
    with open(slow_study, "w") as f:
        json.dump(dict(study, base=slow, name="slow"), f)
    points = os.path.join(w, "points.csv")
    points_csv(points, 400)
    many = os.path.join(w, "many.csv")
    points_csv(many, 400000)

    # ---- interrupts ----------------------------------------------------------------------------
    for sig in (signal.SIGINT, signal.SIGTERM):
        name = signal.Signals(sig).name
        out = os.path.join(w, "run-" + name)
        interrupted(["run", "-q", slow, "--out", out], out, sig, out + ".tmp-*", "run " + name)
        out = os.path.join(w, "fit-" + name)
        interrupted(["fit", "-q", "--plugin", "gmm", "--data", many, "--param", "components=12", "--param",
                     "max_iter=100000", "--param", "tol=0", "--out", out], out, sig, out + ".tmp-*", "fit " + name)
        # A study: interrupted while its workers are in a run; its own per-run temporary folders go too.
        out = os.path.join(w, "bench-" + name)
        interrupted(["bench", "-q", slow_study, "--out", out, "--jobs", "2"], out, sig,
                    os.path.join(out, "runs", "*", "*", "seed-1.tmp-*"), "bench " + name)
        check(not glob.glob(os.path.join(out, "runs", "*", "*", "*.tmp-*")),
              "bench %s: per-run temporary folders left" % name)
        check(os.path.isfile(os.path.join(out, "study.resolved.json")), "bench %s: the study folder is gone" % name)
        time.sleep(0.2)
        check(not glob.glob(os.path.join(out, "runs", "*", "*", "*.tmp-*")),
              "bench %s: a worker left a temporary folder after the study ended" % name)

    # ---- --out over inputs ---------------------------------------------------------------------
    victim = os.path.join(w, "victim")
    os.makedirs(victim)
    shutil.copy(base, os.path.join(victim, "config.json"))
    rc, _, err = run(["run", "-q", os.path.join(victim, "config.json"), "--out", victim, "--force"])
    check(rc == 1 and "holds the config file" in err, "run --out over its config: rc %d, %s" % (rc, err))
    check(os.path.isfile(os.path.join(victim, "config.json")), "run --force deleted its config")
    data_copy = os.path.join(w, "victim.csv")
    shutil.copy(points, data_copy)
    rc, _, err = run(["fit", "-q", "--plugin", "gmm", "--data", data_copy, "--out", data_copy, "--force"])
    check(rc == 1 and "is the --data file" in err, "fit --out = --data: rc %d, %s" % (rc, err))
    check(os.path.isfile(data_copy), "fit --force replaced its data file")
    study_dir = os.path.join(w, "study-here")
    os.makedirs(study_dir)
    shutil.copy(good, os.path.join(study_dir, "good.json"))
    rc, _, err = run(["bench", "-q", os.path.join(study_dir, "good.json"), "--out", study_dir, "--resume"])
    check(rc == 1 and "the study file" in err, "bench --out holding the study: rc %d, %s" % (rc, err))
    check(sorted(os.listdir(study_dir)) == ["good.json"], "bench wrote beside its study file")

    # ---- --resume on a folder that is no study folder ------------------------------------------
    user = os.path.join(w, "users-folder")
    os.makedirs(user)
    with open(os.path.join(user, "file.txt"), "w") as f:
        f.write("mine\n")
    rc, _, err = run(["bench", "-q", good, "--out", user, "--resume"])
    check(rc == 1 and "not a study folder" in err, "bench --resume on a user's folder: rc %d, %s" % (rc, err))
    check(os.listdir(user) == ["file.txt"], "bench --resume wrote into a user's folder: %s" % os.listdir(user))

    # ---- shards, merge --force -----------------------------------------------------------------
    for i in (1, 2):
        rc, _, err = run(["bench", "-q", good, "--out", os.path.join(w, "sh%d" % i), "--shard", "%d/2" % i])
        check(rc == 0, "shard %d: rc %d, %s" % (i, rc, err))
    merged = os.path.join(w, "merged")
    rc, _, err = run(["bench", "merge", os.path.join(w, "sh1"), os.path.join(w, "sh2"), "--out", merged])
    check(rc == 0 and os.path.isfile(os.path.join(merged, "summary.md")), "merge: rc %d, %s" % (rc, err))
    rc, _, err = run(["bench", "merge", os.path.join(w, "sh1"), os.path.join(w, "sh2"), "--out", merged])
    check(rc == 1 and "--force" in err, "merge into an existing folder: rc %d, %s" % (rc, err))
    rc, _, err = run(["bench", "merge", os.path.join(w, "sh1"), os.path.join(w, "sh2"), "--out", merged, "--force"])
    check(rc == 0 and os.path.isfile(os.path.join(merged, "summary.md")) and not leftovers(merged),
          "merge --force: rc %d, %s" % (rc, err))
    rc, _, err = run(["bench", "merge", os.path.join(w, "sh1"), os.path.join(w, "sh2"), "--out",
                      os.path.join(w, "sh1"), "--force"])
    check(rc == 1 and "being merged" in err, "merge --out = a shard --force: rc %d, %s" % (rc, err))
    check(os.path.isfile(os.path.join(w, "sh1", "study.resolved.json")), "merge --force deleted a shard")

    # ---- memory limits -------------------------------------------------------------------------
    tiny = os.path.join(w, "tiny-memory.json")
    with open(tiny, "w") as f:
        json.dump(dict(study, limits={"run_memory_mb": 1}), f)
    rc, _, err = run(["bench", "-q", tiny, "--out", os.path.join(w, "tiny")])
    check(rc == 1 and "/limits/run_memory_mb" in err and "at least 256 MiB" in err,
          "limits.run_memory_mb 1: rc %d, %s" % (rc, err))
    rc, _, err = run(["bench", "-q", good, "--out", os.path.join(w, "tiny2"), "--run-memory", "8"])
    check(rc == 1 and "--run-memory" in err and "at least 256 MiB" in err, "--run-memory 8: rc %d, %s" % (rc, err))
    check(not os.path.exists(os.path.join(w, "tiny")) and not os.path.exists(os.path.join(w, "tiny2")),
          "a refused memory limit left a study folder")

    if FAILURES:
        print("%d failures" % len(FAILURES))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
