#!/usr/bin/env python3
"""The catalogue of bad inputs (docs/bad-inputs.md): one table of cases, each a bad image, config,
study, character document, point file, parameter, plugin or output folder given to the real
`inklearn` program. Every case must end with a non-zero exit and an "inklearn: error:" paragraph
holding the case's needle (the message names the problem), within the time limit (no hang),
without a signal or a sanitizer report (no crash) and without a results folder or its temporary
sibling (no partial results).

  bad_inputs.py --inklearn BIN --source SRC --fixtures TEST_PLUGINS --work DIR --doc docs/bad-inputs.md
      runs every case, writes DIR/bad-inputs.md and compares it with the committed --doc file
  ... --write-doc      writes the table into --doc instead (after a deliberate change)
Standard library only (runs under /usr/bin/python3).
"""
import argparse
import difflib
import json
import os
import re
import resource
import shutil
import struct
import subprocess
import sys
import time
import zlib

# Seconds per case: longer is a hang. The table states TIME_LIMIT; sanitizer builds allow
# $INKLEARN_TEST_TIME_SCALE times as long (docs/reliability.md).
TIME_LIMIT = 60
CASE_SECONDS = TIME_LIMIT * int(os.environ.get("INKLEARN_TEST_TIME_SCALE", "1"))

# ---- inputs ------------------------------------------------------------------------------------


def png(width, height, colour_type=0, depth=8, fill=255, rows=None):
    """A PNG file's bytes: colour_type 0 gray, 2 RGB, 4 gray+alpha, 6 RGBA; every sample `fill`."""
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour_type]
    if rows is None:
        row = bytes([fill]) * (width * channels * depth // 8)
        rows = [row] * height
    raw = b"".join(b"\0" + r for r in rows)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) +
            chunk(b"IEND", b""))


def huge_png_header():
    """A valid PNG signature and header declaring 100000 x 100000 gray pixels, with one tiny IDAT."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    header = struct.pack(">IIBBBBB", 100000, 100000, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\0" * 64)) +
            chunk(b"IEND", b""))


class Case:
    def __init__(self, category, name, what, needle, args, setup=None, limit_file_size=None):
        self.category = category
        self.name = name
        self.what = what          # the input, in words, for the table
        self.needle = needle      # text the error paragraph must hold
        self.args = args          # function(ctx) -> argument list of inklearn
        self.setup = setup        # function(ctx) -> None, writes the case's inputs
        self.limit_file_size = limit_file_size  # bytes (ulimit -f) or None


class Context:
    def __init__(self, opts, case):
        self.opts = opts
        self.dir = os.path.join(opts.work, case.category + "-" + case.name)
        self.out = os.path.join(self.dir, "out")
        self.hanzi = os.path.join(opts.source, "tests", "data", "hanzi")
        self.fixtures = opts.fixtures

    def path(self, name):
        return os.path.join(self.dir, name)

    def write(self, name, content):
        p = self.path(name)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, "wb") as f:
            f.write(content.encode() if isinstance(content, str) else content)
        return p

    def write_json(self, name, document):
        return self.write(name, json.dumps(document))


# ---- documents the cases start from ------------------------------------------------------------

def character_config(ctx, data=None, **overrides):
    """A quick character run (水, hanzi-strokes, one metric, no figures), with `overrides` merged."""
    doc = {"schema_version": 1, "pipeline": "character",
           "data": data if data is not None else {"hanzi_dir": ctx.hanzi, "character": "6c34"},
           "stroke_extractor": {"plugin": "hanzi-strokes"}, "metrics": ["psnr"], "outputs": {"figures": False}}
    doc.update(overrides)
    return doc


def study(ctx, **overrides):
    doc = {"schema_version": 1, "name": "bad", "base": character_config(ctx), "items": ["6c34"],
           "variants": [{"name": "gmm", "patch": {"mixture": {"plugin": "gmm"}, "regressor": {"plugin": "gmr"}}}],
           "metrics": ["psnr"], "seeds": [1]}
    doc.update(overrides)
    return doc


def points_csv(rows=40):
    return "x,y\n" + "".join("%g,%g\n" % (i * 0.1, (i % 7) * 0.3 + 0.01 * i) for i in range(rows))


WATER = None  # the committed 水 document, read once


def water():
    return json.loads(json.dumps(WATER))


# ---- the catalogue -----------------------------------------------------------------------------

def image_cases():
    cases = []
    images = [
        ("empty", "an empty file", lambda c: c.write("img.png", b""), "not a readable image"),
        ("truncated_png", "a PNG cut after 60 bytes",
         lambda c: c.write("img.png", open(os.path.join(c.hanzi, "6c34.png"), "rb").read()[:60]), "not a readable image"),
        ("huge_header", "a PNG header declaring 100000 x 100000 pixels", lambda c: c.write("img.png", huge_png_header()),
         "100000 x 100000"),
        ("directory", "a folder named img.png", lambda c: os.makedirs(c.path("img.png")), "no such image file"),
        ("text", "a text file named img.png", lambda c: c.write("img.png", "hello\n"), "not a readable image"),
    ]
    for name, what, make, needle in images:
        def setup(c, make=make):
            make(c)
            c.write("ok.png", png(64, 64, fill=200))
        cases.append(Case("image", "compare_" + name, what + " as the reference of `compare`", needle,
                          lambda c: ["compare", c.path("img.png"), c.path("ok.png"), "--metrics", "psnr"], setup))
    cases.append(Case("image", "compare_one_by_one", "two 1 x 1 images given to `compare --metrics ssim`",
                      "SSIM needs images of at least",
                      lambda c: ["compare", c.path("img.png"), c.path("img.png"), "--metrics", "ssim"],
                      lambda c: c.write("img.png", png(1, 1))))
    cases.append(Case("image", "compare_size", "images of 64 x 64 and 32 x 32 given to `compare`", "size",
                      lambda c: ["compare", c.path("a.png"), c.path("b.png"), "--metrics", "psnr"],
                      lambda c: (c.write("a.png", png(64, 64)), c.write("b.png", png(32, 32)))))
    character = [
        ("empty", "an empty file", lambda c: c.write("img.png", b""), "cannot read the image"),
        ("truncated_png", "a PNG cut after 60 bytes",
         lambda c: c.write("img.png", open(os.path.join(c.hanzi, "6c34.png"), "rb").read()[:60]), "cannot read the image"),
        ("huge_header", "a PNG header declaring 100000 x 100000 pixels", lambda c: c.write("img.png", huge_png_header()),
         "100000 x 100000"),
        ("directory", "a folder named img.png", lambda c: os.makedirs(c.path("img.png")), "/data/image"),
        ("one_by_one", "a 1 x 1 black image", lambda c: c.write("img.png", png(1, 1, fill=0)), "no ink"),
        ("all_ink", "a 256 x 256 image that is all ink", lambda c: c.write("img.png", png(256, 256, fill=0)), "all ink"),
        ("too_large_to_learn", "a white 4100 x 4100 image (over the 4096 x 4096 the pipeline learns)",
         lambda c: c.write("img.png", png(4100, 4100, fill=255)), "learns at most 16777216 pixels"),
        ("inverted", "a negative: a white square on black, 128 x 128",
         lambda c: c.write("img.png", png(128, 128, rows=[bytes([255 if 32 <= x < 96 and 32 <= y < 96 else 0
                                                                 for x in range(128)]) for y in range(128)])),
         "is the image inverted"),
        ("stripes", "a texture of 200 thin vertical lines on white paper, 400 x 64 (not a character)",
         lambda c: c.write("img.png", png(400, 64, rows=[bytes([255 if y in (0, 63) or x % 2 else 0
                                                               for x in range(400)]) for y in range(64)])),
         "a character has at most 128"),
    ]
    for name, what, make, needle in character:
        def setup(c, make=make):
            make(c)
            c.write_json("config.json", character_config(c, {"image": "img.png"}, stroke_extractor={"plugin": "skeleton"}))
        cases.append(Case("image", "character_" + name, what + " as the demonstration (skeleton extractor)", needle,
                          lambda c: ["run", c.path("config.json"), "--out", c.out, "-q"], setup))
    return cases


def config_cases():
    def run_with(name, what, needle, document):
        return Case("config", name, what, needle, lambda c: ["run", c.path("config.json"), "--out", c.out, "-q"],
                    lambda c: c.write("config.json", document(c) if callable(document) else document))

    def patched(name, what, needle, patch):
        def document(c):
            doc = character_config(c)
            patch(doc)
            return json.dumps(doc)
        return run_with(name, what, needle, document)

    def set_at(path, value):
        def patch(doc):
            node = doc
            for key in path[:-1]:
                node = node.setdefault(key, {})
            node[path[-1]] = value
        return patch

    deep = "[" * 100000 + "]" * 100000
    cases = [
        run_with("empty_file", "an empty config file", "not valid JSON", ""),
        run_with("not_json", "a config with a trailing comma", "not valid JSON", '{"schema_version": 1,}'),
        run_with("deep_nesting", "a config that is 100000 nested arrays", "Value type not permitted", deep),
        run_with("deep_nesting_value", "100000 nested arrays as the value of \"description\"", "/description",
                 lambda c: json.dumps(character_config(c))[:-1] + ', "description": ' + deep + "}"),
        run_with("huge_number", "\"seed\": 1e999 (beyond double)", "number overflow parsing '1e999'",
                 lambda c: json.dumps(character_config(c))[:-1] + ', "seed": 1e999}'),
        run_with("huge_integer", "\"seed\": 2^64 (beyond 64 bits)", "/seed",
                 lambda c: json.dumps(character_config(c))[:-1] + ', "seed": 18446744073709551616}'),
        run_with("duplicate_key", "\"seed\" given twice", "\"seed\" appears twice",
                 lambda c: json.dumps(character_config(c))[:-1] + ', "seed": 1, "seed": 2}'),
        run_with("duplicate_nested_key", "\"character\" given twice inside \"data\"", "at /data",
                 lambda c: json.dumps(character_config(c)).replace('"character": "6c34"',
                                                                    '"character": "6c34", "character": "4e00"')),
        run_with("invalid_utf8", "a config with an invalid UTF-8 byte in a string", "not valid JSON",
                 lambda c: json.dumps(character_config(c)).replace('"character"', '"charac\udcfeter"', 1)
                 .encode("utf-8", "surrogateescape")),
        run_with("root_array", "a config that is a JSON array", "Value type not permitted", "[1, 2]"),
        patched("schema_version_string", "\"schema_version\": \"1\"", "/schema_version",
                set_at(["schema_version"], "1")),
        patched("schema_version_2", "\"schema_version\": 2 (a future format)", "/schema_version",
                set_at(["schema_version"], 2)),
        patched("pipeline_number", "\"pipeline\": 3", "/pipeline", set_at(["pipeline"], 3)),
        patched("data_string", "\"data\": \"6c34\"", "/data", set_at(["data"], "6c34")),
        patched("mixture_number", "\"mixture\": 5", "/mixture", set_at(["mixture"], 5)),
        patched("params_array", "\"mixture\": {\"params\": [1, 2]}", "/mixture/params",
                set_at(["mixture"], {"plugin": "gmm", "params": [1, 2]})),
        patched("param_string", "\"tol\": \"small\" in the mixture's params", "/mixture/params/tol",
                set_at(["mixture"], {"plugin": "gmm", "params": {"tol": "small"}})),
        patched("metrics_object", "\"metrics\": {}", "/metrics", set_at(["metrics"], {})),
        patched("nested_bool", "\"character\": {\"generalise\": {\"scale\": true}}", "/character/generalise/scale",
                set_at(["character", "generalise", "scale"], True)),
        patched("outputs_string", "\"outputs\": {\"figures\": \"yes\"}", "/outputs/figures",
                set_at(["outputs", "figures"], "yes")),
        patched("unknown_key", "an unknown top-level key \"mixtures\"", "/mixtures", set_at(["mixtures"], {})),
        patched("regression_step_tiny", "\"regression\": {\"step\": 1e-05} (millions of query times per stroke)",
                "/character/regression/step", set_at(["character", "regression", "step"], 1e-5)),
        patched("duration_tiny", "\"time_encoding\": {\"duration\": 1e-300}", "'duration' must be 0",
                set_at(["character", "time_encoding", "duration"], 1e-300)),
        patched("duration_huge", "\"time_encoding\": {\"duration\": 1e300}", "/character/time_encoding/duration",
                set_at(["character", "time_encoding", "duration"], 1e300)),
        patched("time_scale_tiny", "\"generalise\": {\"time_scale\": 1e-09} (a rollout of 2.5e-7 time units)",
                "time scale 1e-09", set_at(["character", "generalise", "time_scale"], 1e-9)),
        patched("character_surrogate", "\"character\": \"d800\" (a UTF-16 surrogate, not a character)",
                "is not a character's code point", set_at(["data", "character"], "d800")),
        patched("character_beyond_unicode", "\"character\": \"110000\" (beyond U+10FFFF)",
                "is not a character's code point", set_at(["data", "character"], "110000")),
        Case("config", "labels_white", "a white 256 x 256 PNG given as the ground-truth stroke labels",
             "a white image is not a label image", lambda c: ["run", c.path("config.json"), "--out", c.out, "-q"],
             lambda c: (c.write("white.png", png(256, 256, fill=255)),
                        c.write_json("config.json", character_config(
                            c, {"hanzi_dir": c.hanzi, "character": "6c34", "ground_truth": {"labels": "white.png"}},
                            metrics=["psnr"])))),
        patched("centre_off_canvas", "\"generalise\": {\"centre\": [1000, 1000]} (the half-size character off the 256 px canvas)",
                "/character/generalise/centre", set_at(["character", "generalise", "centre"], [1000, 1000])),
        Case("config", "missing_file", "a config file that does not exist", "cannot open",
             lambda c: ["run", c.path("nope.json"), "--out", c.out, "-q"]),
        Case("config", "directory", "a folder given as the config", "is a folder",
             lambda c: ["run", c.path("config.json"), "--out", c.out, "-q"], lambda c: os.makedirs(c.path("config.json"))),
    ]
    return cases


def study_cases():
    def bench(name, what, needle, document):
        return Case("study", name, what, needle, lambda c: ["bench", c.path("study.json"), "--out", c.out, "-q"],
                    lambda c: c.write_json("study.json", document(c)))
    return [
        bench("zero_items", "a study of 0 items", "/items", lambda c: study(c, items=[])),
        bench("zero_variants", "a study of 0 variants", "/variants", lambda c: study(c, variants=[])),
        bench("same_variant_names", "two variants named \"gmm\"", "gmm",
              lambda c: study(c, variants=study(c)["variants"] * 2)),
        bench("variant_cycle", "variants whose bases form a cycle", "cycle",
              lambda c: study(c, variants=[{"name": "a", "base": "b"}, {"name": "b", "base": "a"}])),
        bench("unknown_base", "a variant based on a variant that does not exist", "unknown variant",
              lambda c: study(c, variants=[{"name": "a", "base": "zzz"}])),
        bench("unknown_metric", "a metric no plugin provides", "psnx", lambda c: study(c, metrics=["psnx"])),
        bench("zero_seeds", "an empty list of seeds", "/seeds", lambda c: study(c, seeds=[])),
        bench("missing_item", "an item with no character document", "6c35", lambda c: study(c, items=["6c35"])),
        bench("bad_patch", "a variant's patch giving \"mixture\" a number", "/mixture",
              lambda c: study(c, variants=[{"name": "a", "patch": {"mixture": 3}}])),
    ]


def hanzi_cases():
    def glyph(name, what, needle, change):
        def setup(c):
            doc = water()
            change(doc)
            text = doc["__raw__"] if "__raw__" in doc else json.dumps(doc).replace("Infinity", "1e999")
            c.write("hanzi/6c34.json", text)
            c.write_json("config.json", character_config(c, {"hanzi_dir": c.path("hanzi"), "character": "6c34"}))
        return Case("hanzi", name, what, needle, lambda c: ["run", c.path("config.json"), "--out", c.out, "-q"], setup)

    def stroke(index, text):
        return lambda d: d["strokes"].__setitem__(index, text)

    def raw(text):
        def change(doc):
            doc.clear()
            doc["__raw__"] = text
        return change

    def many_strokes(doc):
        doc["strokes"] = ["M 10 10 L 20 10 L 20 20 Z"] * 10000
        doc["medians"] = [[[10, 10], [20, 20]]] * 10000

    cases = [
        glyph("unknown_command", "a stroke path with the command X", "unsupported path command 'X'",
              stroke(0, "M 10 10 X 20 20 Z")),
        glyph("relative_command", "a stroke path with a relative l", "unsupported path command 'l'",
              stroke(0, "M 10 10 l 20 20 Z")),
        glyph("no_move", "a stroke path not starting with M", "must start with 'M'", stroke(0, "L 10 10 Z")),
        glyph("missing_number", "a stroke path whose L lacks its y", "expected a finite number", stroke(0, "M 1 2 L 5")),
        glyph("nan_coordinate", "NaN as a path coordinate", "expected a finite number", stroke(0, "M nan 10 L 5 5 Z")),
        glyph("inf_coordinate", "inf as a path coordinate", "expected a finite number", stroke(0, "M 10 inf L 5 5 Z")),
        glyph("huge_coordinate", "1e300 as a path coordinate", "outside the 1024-unit em box",
              stroke(0, "M 1e300 10 Q 5 5 9 9 Z")),
        glyph("empty_path", "an empty stroke path", "the path is empty", stroke(0, "")),
        glyph("empty_medians", "\"medians\": []", "medians", lambda d: d.__setitem__("medians", [])),
        glyph("one_point_median", "a median of one point", "at least 2", lambda d: d["medians"].__setitem__(0, [[1, 2]])),
        glyph("inf_median", "1e999 (beyond double) in a median", "number overflow",
              lambda d: d["medians"][0].__setitem__(0, [1e999, 0])),
        glyph("text_median", "a median point [\"a\", 1]", "expected [x, y] numbers",
              lambda d: d["medians"][0].__setitem__(0, ["a", 1])),
        glyph("ten_thousand_strokes", "10000 strokes", "at most 128", many_strokes),
        glyph("no_strokes_key", "a document without \"strokes\"", "\"strokes\" is missing", lambda d: d.pop("strokes")),
        glyph("rad_strokes", "\"radStrokes\": [99]", "radStrokes", lambda d: d.__setitem__("radStrokes", [99])),
        glyph("glyph_not_json", "a character document that is not JSON", "not valid JSON", raw("{strokes")),
    ]
    return cases


def csv_cases():
    def fit(name, what, needle, content, extra=(), plugin="gmm"):
        return Case("points", name, what, needle,
                    lambda c: ["fit", "--plugin", plugin, "--data", c.path("points.csv"), "--out", c.out, "-q",
                               "--param", "components=2"] + list(extra),
                    lambda c: c.write("points.csv", content) if content is not None else os.makedirs(c.path("points.csv")))
    return [
        fit("ragged", "a row with 3 fields after rows of 2", "ragged row", "1,2\n3,4\n5,6,7\n"),
        fit("nan", "NaN as a value", "must be finite", "1,2\nnan,4\n5,6\n"),
        fit("inf", "inf as a value", "must be finite", "1,2\ninf,4\n5,6\n"),
        fit("huge", "1e999 as a value (beyond double)", "'1e999'", "1,2\n1e999,4\n5,6\n"),
        fit("text", "a word in a data row", "is not a number", "1,2\n3,four\n5,6\n"),
        fit("header_only", "a header and 0 rows", "no data rows", "x,y\n"),
        fit("empty", "an empty file", "no data rows", ""),
        fit("directory", "a folder named points.csv", "is a folder", None),
        fit("too_few_points", "3 points for 2 components... of a 5-component fit", "components", "1,2\n3,4\n5,6\n",
            ["--param", "components=5"]),
        fit("binary", "binary bytes (read as a header line)", "no data rows", b"\x00\x01\x02,\xff\xfe\n"),
        fit("huge_coordinates_fgmm", "coordinates of 1e300 for fgmm (their squares overflow)",
            "coordinates must lie within", "1e300,0\n0,1e300\n-1e300,5\n3,4\n", plugin="fgmm"),
        fit("huge_coordinates_acagmm", "coordinates of 1e160 for acagmm", "coordinates must lie within",
            "".join("%g,%g\n" % (1e160 * i, 2e159 * (i % 3)) for i in range(20)), plugin="acagmm"),
    ]


def param_cases():
    def fit(name, what, needle, *params, plugin="gmm"):
        args = []
        for p in params:
            args += ["--param", p]
        return Case("parameters", name, what, needle,
                    lambda c: ["fit", "--plugin", plugin, "--data", c.path("points.csv"), "--out", c.out, "-q"] + args,
                    lambda c: c.write("points.csv", points_csv()))
    return [
        fit("components_0", "components=0", "components", "components=0"),
        fit("components_negative", "components=-1", "components", "components=-1"),
        fit("components_1e9", "components=1000000000", "components", "components=1000000000"),
        fit("components_text", "components=many", "components", "components=many"),
        fit("tol_nan", "tol=NaN", "tol", "tol=NaN"),
        fit("tol_negative", "tol=-1", "tol", "tol=-1"),
        fit("max_iter_0", "max_iter=0 for fgmm (gmm takes 0 on purpose: it only evaluates its start)", "max_iter",
            "max_iter=0", plugin="fgmm"),
        fit("unknown", "a parameter the plugin does not have (n_components=3)", "unknown parameter", "n_components=3"),
        fit("no_equals", "--param components", "key=value", "components"),
    ]


def plugin_cases():
    def fit(name, what, needle, plugin, folder, *params):
        args = []
        for p in params:
            args += ["--param", p]
        return Case("plugins", name, what, needle,
                    lambda c: ["fit", "--plugin", plugin, "--plugin-path", os.path.join(c.fixtures, folder), "--data",
                               c.path("points.csv"), "--out", c.out, "-q"] + args,
                    lambda c: c.write("points.csv", points_csv()))
    return [
        fit("crash_on_load", "a library that crashes (SIGSEGV) in a static constructor", "crashed while loading",
            "crash-on-load", "crash-on-load"),
        fit("nan_means", "a mixture plugin returning NaN means", "non-finite parameter", "single-gaussian", "good",
            "fault=nan_means"),
        fit("bad_weights", "a mixture plugin whose weights sum to 0.5", "weights sum to 0.5", "single-gaussian", "good",
            "fault=bad_weights"),
        fit("throw_int", "a mixture plugin that throws an int (not a std::exception)", "non-standard exception",
            "single-gaussian", "good", "fault=throw_int"),
        fit("garbage", "a file named like a plugin that is not a library", "cannot load the library", "garbage", "garbage"),
        fit("not_a_plugin", "a shared library without the manifest", "not an inklearn plugin", "x", "notplugin"),
        fit("abi", "a plugin of another ABI version", "ABI version 999", "single-gaussian", "abi"),
        fit("toolchain", "a plugin built by another toolchain", "another toolchain", "single-gaussian", "build"),
        fit("unknown_id", "a plugin id nobody provides", "unknown plugin 'nope'", "nope", "good"),
        fit("missing_folder", "a plugin folder that does not exist", "does not exist", "nope", "no-such-folder"),
    ]


def output_cases(can_mount):
    def fit_to(name, what, needle, out, setup=None, limit=None, extra=()):
        def full_setup(c):
            c.write("points.csv", points_csv(400))
            if setup:
                setup(c)
        return Case("output", name, what, needle,
                    lambda c: ["fit", "--plugin", "gmm", "--data", c.path("points.csv"), "--out", out(c), "-q",
                               "--figures"] + list(extra), full_setup, limit)

    def read_only(c):
        os.makedirs(c.path("ro"))
        if can_mount:
            subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=1m", "tmpfs", c.path("ro")], check=True)
        else:
            os.chmod(c.path("ro"), 0o555)

    def tiny_disk(c):
        os.makedirs(c.path("tiny"))
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", c.path("tiny")], check=True)

    cases = [
        fit_to("read_only", "--out inside a read-only folder", "ro/out", lambda c: c.path("ro/out"), read_only),
        fit_to("file_in_the_way", "--out naming an existing file", "already exists", lambda c: c.path("file"),
               lambda c: c.write("file", "x")),
        fit_to("file_as_parent", "--out below an existing file", "cannot create the folder",
               lambda c: c.path("file/out"), lambda c: c.write("file", "x")),
        fit_to("exists", "--out naming an existing results folder, without --force", "already exists",
               lambda c: c.path("prev"), lambda c: os.makedirs(c.path("prev"))),
        fit_to("empty_name", "--out \"\"", "must not be empty", lambda c: ""),
        fit_to("file_size_limit", "a 64 KiB file-size limit (ulimit -f 64)", "cannot write", lambda c: c.out,
               limit=64 * 1024),
    ]
    if can_mount:
        cases.append(fit_to("full_disk", "--out on a full 64 KiB tmpfs", "cannot write", lambda c: c.path("tiny/out"),
                            tiny_disk))
    return cases


def catalogue(can_mount):
    return (image_cases() + config_cases() + study_cases() + hanzi_cases() + csv_cases() + param_cases() +
            plugin_cases() + output_cases(can_mount))


# ---- running -----------------------------------------------------------------------------------

def can_mount_tmpfs(work):
    if os.geteuid() != 0 or shutil.which("mount") is None:
        return False
    probe = os.path.join(work, "mount-probe")
    os.makedirs(probe, exist_ok=True)
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", probe],
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode == 0
    if ok:
        subprocess.run(["umount", probe])
    os.rmdir(probe)
    return ok


def unmount_all(folder):
    with open("/proc/mounts") as f:
        points = [line.split()[1] for line in f if line.split()[1].startswith(folder + "/")]
    for p in sorted(points, reverse=True):
        subprocess.run(["umount", p])


def leftovers(out):
    parent = os.path.dirname(out) or "."
    base = os.path.basename(out)
    if not os.path.isdir(parent):
        return []
    return [n for n in os.listdir(parent) if n.startswith(base + ".tmp-")] + (
        [base] if os.path.isdir(out) and base == "out" else [])


def run_case(opts, case):
    ctx = Context(opts, case)
    os.makedirs(ctx.dir)
    if case.setup:
        case.setup(ctx)
    args = [opts.inklearn] + case.args(ctx)
    limit = case.limit_file_size

    def preexec():
        if limit:
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    start = time.monotonic()
    problems = []
    try:
        p = subprocess.run(args, capture_output=True, timeout=CASE_SECONDS, preexec_fn=preexec, cwd=ctx.dir)
        rc, err = p.returncode, p.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        rc, err = None, ""
        problems.append("no answer within %d s (a hang)" % CASE_SECONDS)
    seconds = time.monotonic() - start
    if rc is not None:
        if rc < 0:
            problems.append("killed by signal %d (a crash)" % -rc)
        elif rc == 0:
            problems.append("exit 0: the bad input was accepted")
        elif rc >= 128:
            problems.append("exit %d (a crash?)" % rc)
        if "AddressSanitizer" in err or "runtime error:" in err or "ThreadSanitizer" in err:
            problems.append("a sanitizer report")
        if "inklearn: error: " not in err:
            problems.append("no 'inklearn: error:' paragraph")
        elif case.needle not in err:
            problems.append("the message lacks '%s'" % case.needle)
    for i, a in enumerate(case.args(ctx)):
        if a == "--out":
            target = case.args(ctx)[i + 1]
            left = leftovers(target) if target else []
            if case.name in ("exists",):
                left = [n for n in left if n != os.path.basename(target)]
            if left:
                problems.append("partial results left behind: %s" % ", ".join(left))
    message = ""
    at = err.find("inklearn: error: ")
    if at >= 0:
        lines = err[at + len("inklearn: error: "):].splitlines() or [""]
        message = lines[0].strip()
        needle_line = next((l.strip() for l in lines if case.needle in l), message)
        if needle_line != message:  # the line naming the problem, when it is not the first
            message += " ... " + needle_line
    return rc, seconds, message, problems


def normalise(text, opts):
    text = text.replace(os.path.realpath(opts.work), "<work>").replace(opts.work, "<work>")
    text = text.replace(opts.fixtures, "<fixtures>").replace(opts.source, "<src>")
    text = re.sub(r"\.tmp-[A-Za-z0-9]{6}", ".tmp-XXXXXX", text)
    text = re.sub(r"<work>/[a-z0-9_-]+/", "<case>/", text)
    if len(text) > 300:
        text = text[:297] + "..."
    return text.replace("|", "\\|")


def table(rows):
    lines = ["<!-- Generated by tests/e2e/bad_inputs.py (CTest e2e.bad_inputs); do not edit by hand. -->",
             "# What inklearn does with bad inputs",
             "",
             "Every row is one case of the end-to-end test `e2e.bad_inputs`: the input, the command it was",
             "given to, the exit status and the first line of the error message (with the line naming the",
             "problem when that is another; paths shortened: `<case>` is the case's scratch folder,",
             "`<fixtures>` the loader test plugins). Every case must exit non-zero",
             "with a message naming the problem, within %d s, without a signal or a sanitizer report, and" % TIME_LIMIT,
             "without leaving a results folder or its temporary sibling. See docs/reliability.md.",
             "",
             "| # | area | input | command | exit | message |",
             "|---|------|-------|---------|------|---------|"]
    for i, (case, command, rc, message) in enumerate(rows, 1):
        lines.append("| %d | %s | %s | `%s` | %s | %s |" % (i, case.category, case.what.replace("|", "\\|"), command,
                                                            rc, message))
    return "\n".join(lines) + "\n"


def main():
    global WATER
    parser = argparse.ArgumentParser()
    parser.add_argument("--inklearn", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--fixtures", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--doc", required=True)
    parser.add_argument("--write-doc", action="store_true")
    parser.add_argument("--only", help="run only cases whose name contains this")
    opts = parser.parse_args()
    opts.work = os.path.abspath(opts.work)
    opts.inklearn = os.path.abspath(opts.inklearn)
    opts.source = os.path.abspath(opts.source)
    opts.fixtures = os.path.abspath(opts.fixtures)
    if os.path.isdir(opts.work):
        unmount_all(opts.work)
        shutil.rmtree(opts.work)
    os.makedirs(opts.work)
    with open(os.path.join(opts.source, "tests", "data", "hanzi", "6c34.json")) as f:
        WATER = json.load(f)
    can_mount = can_mount_tmpfs(opts.work)
    cases = catalogue(can_mount)
    if opts.only:
        cases = [c for c in cases if opts.only in c.name]
    rows, failures = [], 0
    try:
        for case in cases:
            rc, seconds, message, problems = run_case(opts, case)
            command = case.args(Context(opts, case))[0]
            rows.append((case, command, rc, normalise(message, opts)))
            status = "ok  " if not problems else "FAIL"
            print("%s %-10s %-28s exit %-4s %5.1fs  %s" % (status, case.category, case.name, rc, seconds,
                                                          normalise(message, opts)[:110]))
            for p in problems:
                print("       -> " + p)
            failures += bool(problems)
    finally:
        unmount_all(opts.work)
    print("%d cases, %d failed" % (len(cases), failures))
    if opts.only:
        return 1 if failures else 0
    text = table(rows)
    with open(os.path.join(opts.work, "bad-inputs.md"), "w") as f:
        f.write(text)
    if opts.write_doc:
        with open(opts.doc, "w") as f:
            f.write(text)
    else:
        committed = open(opts.doc).read() if os.path.exists(opts.doc) else ""
        if committed != text and can_mount:
            sys.stdout.writelines(difflib.unified_diff(committed.splitlines(True), text.splitlines(True), opts.doc,
                                                       "generated"))
            print("docs/bad-inputs.md differs from what the program does now; regenerate it with --write-doc")
            failures += 1
        elif committed != text:
            print("note: no tmpfs mounts here (not root), so the output cases differ from the committed table; "
                  "table not compared")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
