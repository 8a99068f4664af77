"""The report of a large study: how big the page is, how long `inklearn report` takes and how
soon Chromium paints it (docs/report.md, "Budget").

  /usr/bin/python3 bench/report/scale.py BUILD_DIR STUDY_DIR [ITEMS]

STUDY_DIR is a finished study folder (e.g. configs/table2-60.json run by `inklearn bench`). The
script makes a larger study folder from it in a temporary folder: its items repeated until there
are ITEMS (default 9574, the hanzi-writer-data set; with 3 variants 28 722 runs), the copies
named <key>-<n>, their rows copied in runs.jsonl and their run folders symbolic links to the
original ones. The numbers in that page are the small study's, repeated: the folder measures the
report's scaling, not a result. Prints one JSON line per measurement."""
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "e2e"))
import cdp  # noqa: E402


def scaled_folder(src, dst, items):
    resolved = json.load(open(os.path.join(src, "study.resolved.json")))
    base_items = resolved["items"]
    rows = [json.loads(l) for l in open(os.path.join(src, "runs.jsonl")) if l.strip()]
    new_items, new_rows = [], []
    os.makedirs(os.path.join(dst, "runs"))
    for n in range(items):
        it = base_items[n % len(base_items)]
        key = it["key"] if n < len(base_items) else "%s-%d" % (it["key"], n // len(base_items))
        new_items.append(dict(it, key=key))
        os.symlink(os.path.join(os.path.abspath(src), "runs", it["key"]), os.path.join(dst, "runs", key))
        for r in rows:
            if r["item"] == it["key"]:
                new_rows.append(dict(r, item=key, run_dir=r["run_dir"].replace(it["key"], key, 1)))
    resolved["items"] = new_items
    json.dump(resolved, open(os.path.join(dst, "study.resolved.json"), "w"))
    with open(os.path.join(dst, "runs.jsonl"), "w") as f:
        for r in new_rows:
            f.write(json.dumps(r, ensure_ascii=False) + "\n")
    return len(new_rows)


def main():
    build, src = sys.argv[1], sys.argv[2]
    items = int(sys.argv[3]) if len(sys.argv) > 3 else 9574
    work = tempfile.mkdtemp(prefix="inklearn-report-bench-")
    try:
        dst = os.path.join(work, "study")
        os.makedirs(dst)
        runs = scaled_folder(src, dst, items)
        out = os.path.join(dst, "report.html")
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.time()
        subprocess.run([os.path.join(build, "bin", "inklearn"), "report", dst], check=True, capture_output=True)
        seconds = time.time() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        load = os.getloadavg()[0]
        size = os.path.getsize(out)
        binary = cdp.find_chromium()
        paint = render = sort_ms = ready_at = None
        if binary:
            b = cdp.Browser(binary)
            try:
                b.navigate("file://" + out, timeout=120)
                ready = b.evaluate("new Promise(r => { const t = () => window.inklearnReport ? "
                                   "r(window.inklearnReport) : setTimeout(t, 20); t(); })")
                render = ready["renderMs"]
                paint = b.evaluate(cdp.FIRST_CONTENTFUL_PAINT)
                ready_at = ready["readyAt"]
                sort_ms = b.evaluate("(() => { const t = performance.now(); document.querySelector("
                                     "'#items-table th[data-sort=v0]').click(); return performance.now() - t; })()")
            finally:
                b.close()
        print(json.dumps({"bench": "report", "items": items, "runs": runs, "generate_s": round(seconds, 3), "generate_cpu_s": round(cpu, 3),
                          "load": round(load, 1),
                          "page_mb": round(size / 1e6, 2), "first_contentful_paint_ms": paint and round(paint),
                          "drawn_ms": ready_at and round(ready_at), "script_ms": render and round(render), "sort_ms": sort_ms and round(sort_ms)}))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
