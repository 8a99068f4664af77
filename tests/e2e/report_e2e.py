"""End-to-end tests of `inklearn report` (docs/report.md) in headless Chromium.

  report_e2e.py CASE --inklearn BIN --png-check BIN --fixtures BIN --source DIR --work DIR

CASE water: the 水 study (configs/table2.json on tests/data/hanzi); sixty: a 60-character study
(configs/table2-60.json on the installed hanzi-writer-data; skipped when it is absent); lasa_gaps: a LASA
study with a failing item, stopped early and with a run folder deleted. Each checks the page's
embedded numbers against summary.csv (when the study finished), the generation time and size,
and in Chromium: no console errors, the tables and plots drawn where they are (screenshots of
their boxes, not blank), that sorting changes the first row, the run view, and the page with the
network switched off. Prints "E2E-SKIP: ..." when something it needs is absent."""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def skip(msg):
    print("E2E-SKIP: " + msg)
    sys.exit(0)


def run(cmd, ok=True):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600 * int(os.environ.get("INKLEARN_TEST_TIME_SCALE", "1")))
    if ok and p.returncode != 0:
        fail("%s: exit %d\n%s\n%s" % (" ".join(cmd), p.returncode, p.stdout, p.stderr))
    return p


def page_data(html_file):
    text = open(html_file, encoding="utf-8").read()
    m = re.search(r'<script type="application/json" id="inklearn-data">(.*?)</script>', text, re.S)
    if not m:
        fail(html_file + ": no embedded data")
    return json.loads(m.group(1))


def as_number(x):
    if x is None or x == "":
        return None
    if x in ("inf", "-inf"):
        return math.inf if x == "inf" else -math.inf
    return float(x)


def check_against_csv(data, csv_file):
    """Every row and field of summary.csv has the same value in the page's data, and back."""
    with open(csv_file, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    key = lambda r: (r["section"], r["metric"], r["variant"], r["versus"] or "")
    page = {key(r): r for r in data["summary"]["rows"]}
    if len(page) != len(rows):
        fail("the page has %d summary rows, summary.csv %d" % (len(page), len(rows)))
    compared = 0
    for r in rows:
        p = page.get(key(r))
        if p is None:
            fail("summary.csv row %s is not in the page" % (key(r),))
        for field, text in r.items():
            if field in ("section", "metric", "variant", "versus"):
                continue
            if field in ("better", "wilcoxon_method"):
                if (text or None) != p[field]:
                    fail("%s %s: csv '%s', page '%s'" % (key(r), field, text, p[field]))
                continue
            a, b = as_number(text), as_number(p[field])
            if (a is None) != (b is None) or (a is not None and not (a == b or abs(a - b) <= 1e-12 * max(abs(a), abs(b)))):
                fail("%s %s: csv %s, page %s" % (key(r), field, text, p[field]))
            compared += a is not None
    print("summary: %d rows, %d numbers of summary.csv equal in the page" % (len(rows), compared))


def png_check(args, file, w, h, colours):
    p = run([args.png_check, file, str(w), str(h), str(colours)], ok=False)
    print(p.stdout.strip())
    if p.returncode != 0:
        fail("%s looks wrong: %s" % (file, p.stderr.strip()))


def box_of(b, selector):
    r = b.evaluate("(() => { const e = document.querySelector(%s); if (!e) return null; e.scrollIntoView(); "
                   "scrollBy(0, -60); "
                   "const r = e.getBoundingClientRect(); return {x: r.left + scrollX, y: r.top + scrollY, "
                   "width: Math.min(r.width, 1400), height: Math.min(r.height, 900)}; })()" % json.dumps(selector))
    if r is None or r["width"] < 10 or r["height"] < 10:
        fail("%s is not on the page (%s)" % (selector, r))
    return {k: round(v) for k, v in r.items()}


def browse(args, html, name, expect_thumbs=True, offline=False):
    binary = cdp.find_chromium()
    if binary is None:
        skip("no chromium on PATH (Debian: apt-get install chromium)")
    b = cdp.Browser(binary)
    try:
        if offline:
            b.call("Network.emulateNetworkConditions",
                   {"offline": True, "latency": 0, "downloadThroughput": -1, "uploadThroughput": -1})
        start = time.time()
        b.navigate("file://" + os.path.abspath(html))
        ready = b.evaluate("new Promise(r => { const t = () => window.inklearnReport ? r(window.inklearnReport) : "
                           "setTimeout(t, 20); t(); })")
        fcp = b.evaluate(cdp.FIRST_CONTENTFUL_PAINT)
        print("%s: loaded in %.2f s; first contentful paint %s ms, tables and plots drawn at %.0f ms (script %.0f ms)" %
              (name, time.time() - start, "%.0f" % fcp if fcp else "n/a", ready["readyAt"], ready["renderMs"]))
        shots = os.path.join(args.work, "screenshots")
        os.makedirs(shots, exist_ok=True)
        b.screenshot(os.path.join(shots, name + "-top.png"))
        png_check(args, os.path.join(shots, name + "-top.png"), 1400, 1000, 0)
        need = ["#variant-table", "#plots svg[data-plot=box]", "#plots svg[data-plot=diff]", "#items-table"]
        if ready["variants"] > 1:
            need.append("#pair-table")
        for sel in need:
            if not b.evaluate("!!document.querySelector(%s)" % json.dumps(sel)):
                fail("%s: no %s on the page" % (name, sel))
        # The plots and the item table are drawn where they are: screenshots of their boxes.
        for sel, tag, colours in (("#plots", "plots", 2), ("#items-table", "items", 0), ("#summary", "summary", 0)):
            file = os.path.join(shots, "%s-%s.png" % (name, tag))
            clip = box_of(b, sel)
            b.screenshot(file, clip)
            png_check(args, file, clip["width"], clip["height"], colours)
        if expect_thumbs:
            loaded = b.evaluate("[...document.querySelectorAll('#items-table img.thumb')].filter(i => i.complete && "
                                "i.naturalWidth > 0).length")
            if not loaded:
                fail("%s: no thumbnail in the item table is drawn" % name)
            print("%s: %d thumbnails drawn on the first page" % (name, loaded))
        # Sorting by a value column, twice (both directions), changes the first row.
        first = "document.querySelector('#items-table tbody tr') && document.querySelector('#items-table tbody tr').dataset.unit"
        units = b.evaluate("document.querySelectorAll('#items-table tbody tr').length")
        if units >= 2:
            before = b.evaluate(first)
            b.evaluate("document.querySelector('#items-table th[data-sort=v0]').click()")
            after1 = b.evaluate(first)
            b.evaluate("document.querySelector('#items-table th[data-sort=v0]').click()")
            after2 = b.evaluate(first)
            if len({before, after1, after2}) < 2:
                fail("%s: sorting did not change the first row (%s, %s, %s)" % (name, before, after1, after2))
            print("%s: first row unit %s, sorted %s, reversed %s" % (name, before, after1, after2))
            b.screenshot(os.path.join(shots, name + "-sorted.png"), box_of(b, "#items-table"))
        # The run view of the first unit's last variant.
        b.evaluate("location.hash = 'run=%d,0'" % (ready["variants"] - 1))
        time.sleep(0.3)
        title = b.evaluate("document.querySelector('#run h2').textContent")
        if not title.startswith("Run: "):
            fail("%s: the run view did not open (%s)" % (name, title))
        file = os.path.join(shots, name + "-run.png")
        clip = box_of(b, "#run")
        b.screenshot(file, clip)
        png_check(args, file, clip["width"], clip["height"], 0)
        errors = b.console_errors()
        if errors:
            fail("%s: console errors:\n  %s" % (name, "\n  ".join(errors)))
        remote = [u for u in b.requests() if not (u.startswith("file:") or u.startswith("data:") or u == "about:blank")]
        if remote:
            fail("%s: the page asked the network for %s" % (name, remote))
        print("%s: no console errors, %d requests, none to the network%s" %
              (name, len(b.requests()), " (network switched off)" if offline else ""))
        return ready, fcp
    finally:
        b.close()


def report(args, study_dir, out, budget_mb):
    """`inklearn report`; the page must stay within its size budget. Its time is printed, not
    checked (timed goals live in bench/report, docs/report.md)."""
    p = run([args.inklearn, "report", study_dir, "--out", out])
    m = re.search(r"\(([0-9]+) KiB, ([0-9.e-]+) s\)", p.stdout)
    size = os.path.getsize(out)
    print("report: %s, %.2f MB, %s s" % (out, size / 1e6, m.group(2) if m else "?"))
    if size > budget_mb * 1e6:
        fail("the page is %.2f MB, over the budget of %.1f MB" % (size / 1e6, budget_mb))
    return p


def case_water(args):
    study = os.path.join(args.work, "table2")
    p = run([args.inklearn, "bench", os.path.join(args.source, "configs/table2.json"), "--out", study,
             "--data", os.path.join(args.source, "tests/data/hanzi"), "--jobs", "2", "-q", "--report"])
    if "report: " not in p.stdout or not os.path.isfile(os.path.join(study, "report.html")):
        fail("bench --report wrote no report:\n" + p.stdout)
    data = page_data(os.path.join(study, "report.html"))
    check_against_csv(data, os.path.join(study, "summary.csv"))
    if data["summary"]["reference"] is None or data["summary"]["ordering"] is None:
        fail("the 水 study's page lacks the paper's figures or the claimed ordering")
    moved = os.path.join(args.work, "elsewhere")
    os.makedirs(moved, exist_ok=True)
    report(args, study, os.path.join(moved, "water.html"), 5)
    if page_data(os.path.join(moved, "water.html"))["link_base"] != "../table2":
        fail("a page written elsewhere must link to the run folders relative to itself")
    browse(args, os.path.join(study, "report.html"), "water")
    browse(args, os.path.join(study, "report.html"), "water-offline", offline=True)


def case_sixty(args):
    # The study's data is the installed hanzi-writer-data package ("@hanzi-writer-data").
    data_dir = os.environ.get("INKLEARN_HANZI_DIR") or os.path.expanduser("~/.cache/inklearn/hanzi-writer-data")
    if not os.path.isdir(data_dir):
        skip("hanzi-writer-data is not installed in %s (scripts/setup-hanzi.sh)" % data_dir)
    study = os.path.join(args.work, "table2-60")
    start = time.time()
    run([args.inklearn, "bench", os.path.join(args.source, "configs/table2-60.json"), "--out", study,
         "--jobs", "2", "-q"])
    print("study: %.1f s" % (time.time() - start))
    out = os.path.join(study, "report.html")
    report(args, study, out, 5)
    data = page_data(out)
    if len(data["units"]["item"]) < 60:
        fail("%s holds %d characters, expected at least 60" % (data_dir, len(data["units"]["item"])))
    check_against_csv(data, os.path.join(study, "summary.csv"))
    browse(args, out, "sixty")


def case_lasa_gaps(args):
    data = os.path.join(args.work, "data")
    run([args.fixtures, data])
    study_file = os.path.join(args.work, "gaps.json")
    with open(study_file, "w") as f:
        json.dump({"schema_version": 1, "name": "gaps",
                   "base": {"schema_version": 1, "pipeline": "lasa",
                            "mixture": {"plugin": "gmm", "params": {"components": 4}}, "regressor": {"plugin": "gmr"},
                            "primitive": {"plugin": "dmp"}, "lasa": {"steps": 200}},
                   "data": "data", "items": ["Synthetic", "NanDemo", "Synthetic2"],
                   "variants": [{"name": "K4"}, {"name": "K3", "base": "K4", "patch": {"mixture": {"params": {"components": 3}}}}],
                   "metrics": ["gmr_rmse_to_demo_mean", "tube_3sigma_fraction"], "ordering": ["K3", "K4"]}, f)
    study = os.path.join(args.work, "gaps")
    p = run([args.inklearn, "bench", study_file, "--out", study, "--jobs", "1", "--stop-after", "5", "-q", "--report"])
    if "stopped before the end" not in p.stdout or "1 run is not in runs.jsonl" not in p.stderr:
        fail("a stopped study's report must say a run is missing:\n" + p.stdout + p.stderr)
    d = page_data(os.path.join(study, "report.html"))
    if d["status"]["not_run"] != 1 or d["status"]["failed"] != 2 or "not finite" not in d["errors"][0]["error"]:
        fail("the stopped study's page must count 1 run not run and 2 failed with their errors: %s" % d["status"])
    # Resumed to the end, the page's numbers are summary.csv's.
    run([args.inklearn, "bench", study_file, "--out", study, "--resume", "-q", "--report"])
    check_against_csv(page_data(os.path.join(study, "report.html")), os.path.join(study, "summary.csv"))
    # Then a run folder is deleted and a row cut off in the middle (a kill while writing it).
    shutil.rmtree(os.path.join(study, "runs", "Synthetic", "K3"))
    with open(os.path.join(study, "runs.jsonl"), "a") as f:
        f.write('{"item": "Synthetic2", "vari')
    out = os.path.join(study, "report.html")
    report(args, study, out, 5)
    d = page_data(out)
    notes = " | ".join(d["status"]["notes"])
    for want in ("no run folder any more", "partly written line"):
        if want not in notes:
            fail("the report's notes lack '%s': %s" % (want, notes))
    if d["status"]["failed"] != 2 or d["status"]["folder_missing"] != 1:
        fail("the page must count 2 failed runs and 1 without its folder: %s" % d["status"])
    print("notes: " + notes)
    browse(args, out, "lasa-gaps")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["water", "sixty", "lasa_gaps"])
    for opt in ("--inklearn", "--png-check", "--fixtures", "--source", "--work"):
        ap.add_argument(opt, required=True)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    {"water": case_water, "sixty": case_sixty, "lasa_gaps": case_lasa_gaps}[args.case](args)
    print("PASS")


if __name__ == "__main__":
    main()
