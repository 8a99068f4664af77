"""inklearn from Python: the plugins of the inklearn host (mixture models, regressors, movement
primitives, metrics) on numpy arrays, the host's pipelines and studies, and scikit-learn style
estimators over them. See docs/python.md.

Plugins are loaded from the package's own plugin folder (the build's ``lib/inklearn/plugins``,
or the folder ``pip install`` bundled), then from every folder of ``$INKLEARN_PLUGIN_PATH``, so
a plugin built outside the tree is usable without rebuilding this module.
"""
import csv as _csv
import json as _json
import math as _math
import os as _os
from pathlib import Path as _Path

from . import _inklearn
from ._inklearn import (AlgorithmError, ConfigError, DataError, Error, Mixture, MovementPrimitive,  # noqa: F401
                        PluginLoadError, describe, fit_mixture, git_revision, lasa_shape, learn_primitive, plugins,
                        regress, rejected_plugins, schema, search_path, validate, version)

try:  # the build tree: written by CMake
    from . import _build
except ImportError:  # installed by pip: setup.py bundles the plugins
    _build = None


def _default_plugin_dirs():
    bundled = _Path(__file__).resolve().parent / "plugins"
    if bundled.is_dir():
        return [str(bundled)]
    return [_build.PLUGIN_DIR] if _build is not None else []


def plugin_dirs():
    """The package's own plugin folders (searched before $INKLEARN_PLUGIN_PATH)."""
    return _inklearn.plugin_dirs()


def _path(value, name):
    """A path argument as str: a str or os.PathLike only. str() of anything else would be a path
    too (None gives a file or folder named 'None'), so anything else is a TypeError."""
    if isinstance(value, (str, _os.PathLike)):
        p = _os.fspath(value)
        return _os.fsdecode(p) if isinstance(p, bytes) else p
    raise TypeError(f"{name}: expected a path (str or os.PathLike), got {type(value).__name__} {value!r:.80}")


def _paths(values, name):
    """The plugin_path argument: a sequence of paths (a single path is refused, not split into characters)."""
    if isinstance(values, (str, bytes, _os.PathLike)):
        raise TypeError(f"{name}: expected a list of paths, got the single path {values!r:.80}; use [{values!r:.80}]")
    return [_path(p, f"{name}[{i}]") for i, p in enumerate(values)]


def _count(value, name, low):
    """An integer argument >= low (not a bool, not a float), as int."""
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise TypeError(f"{name}: expected an integer, got {type(value).__name__} {value!r:.80}")
    n = int(value.__index__())
    if n < low or n > 2**31 - 1:
        raise ConfigError(f"{name}: {n} is out of range; expected an integer in [{low}, {2**31 - 1}]")
    return n


def add_plugin_dir(path):
    """Adds a plugin folder after the package's own ones; plugins are reloaded on next use."""
    _inklearn.set_plugin_dirs(_inklearn.plugin_dirs() + [_path(path, "path")])


def reload_plugins():
    """Loads the plugins again (after $INKLEARN_PLUGIN_PATH or a plugin folder changed)."""
    _inklearn.set_plugin_dirs(_inklearn.plugin_dirs())


_inklearn.set_plugin_dirs(_default_plugin_dirs())


class RunResult:
    """The results folder of one ``run``: ``path``, ``config`` (the resolved config: every default
    filled), ``resolved`` (the whole config.resolved.json: also plugins with versions, host, seed),
    ``metrics`` (metrics.json, or None), ``files`` (every file, relative), ``json(name)`` and
    ``table(name)``."""

    def __init__(self, path):
        self.path = _Path(path)
        self.files = sorted(str(p.relative_to(self.path)) for p in self.path.rglob("*") if p.is_file())
        self.resolved = self.json("config.resolved.json")
        self.config = self.resolved["config"]
        self.metrics = self.json("metrics.json") if (self.path / "metrics.json").is_file() else None

    def json(self, name):
        """A JSON file of the folder, parsed."""
        with open(self.path / name, encoding="utf-8") as f:
            return _json.load(f)

    def table(self, name):
        """A CSV file of the folder as a dict of column name -> float array."""
        import numpy as np
        with open(self.path / name, encoding="utf-8") as f:
            rows = list(_csv.reader(f))
        data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float).reshape(-1, len(rows[0]))
        return {name: data[:, i] for i, name in enumerate(rows[0])}

    def __repr__(self):
        return f"<inklearn.RunResult {self.path} ({len(self.files)} files)>"


class StudyResult:
    """The folder of one ``bench`` study: ``path``, ``runs`` (runs.jsonl rows), ``summary``
    (summary.csv rows as dicts), ``summary_md`` (the text of summary.md), ``files``."""

    def __init__(self, path):
        self.path = _Path(path)
        self.files = sorted(str(p.relative_to(self.path)) for p in self.path.rglob("*") if p.is_file())
        with open(self.path / "runs.jsonl", encoding="utf-8") as f:
            self.runs = [_json.loads(line) for line in f if line.strip()]
        summary_csv, summary_md = self.path / "summary.csv", self.path / "summary.md"
        self.summary = []
        if summary_csv.is_file():
            with open(summary_csv, encoding="utf-8", newline="") as f:
                self.summary = list(_csv.DictReader(f))
        self.summary_md = summary_md.read_text(encoding="utf-8") if summary_md.is_file() else None

    def __repr__(self):
        return f"<inklearn.StudyResult {self.path} ({len(self.runs)} runs)>"


def run(config, out, *, force=False, verbose=False, plugin_path=()):
    """``inklearn run CONFIG --out OUT``: validates and runs a config; returns a RunResult."""
    return RunResult(_inklearn._run(_path(config, "config"), _path(out, "out"), bool(force), bool(verbose),
                                    _paths(plugin_path, "plugin_path")))


def bench(study, out, *, jobs=1, resume=False, data=None, stop_after=0, verbose=False, plugin_path=()):
    """``inklearn bench STUDY --out OUT --jobs N``: runs a comparison study; returns a StudyResult."""
    path = _inklearn._bench(_path(study, "study"), _path(out, "out"), _count(jobs, "jobs", 1), bool(resume),
                            None if data is None else _path(data, "data"), _count(stop_after, "stop_after", 0),
                            bool(verbose), _paths(plugin_path, "plugin_path"))
    return StudyResult(path)


def _metric_value(v):
    if v is None:
        return _math.nan
    if isinstance(v, str):
        return float(v)  # "inf", "-inf"
    return float(v)


def compare(reference, test, *, metrics=None, full=False, plugin_path=()):
    """``inklearn compare REFERENCE TEST``: every (or the named) image-quality metric on one pair of
    images. Returns {metric id: value} (NaN when unavailable), or with ``full=True`` the whole
    ``inklearn compare --json`` document (names, directions, ideals, reasons, conversion notes)."""
    ids = None if metrics is None else [metrics] if isinstance(metrics, str) else list(metrics)
    doc = _inklearn._compare(_path(reference, "reference"), _path(test, "test"), ids,
                             _paths(plugin_path, "plugin_path"))
    if full:
        return doc
    return {row["id"]: _metric_value(row["value"]) for row in doc["metrics"]}


from .estimators import DMP, GMR, GaussianMixture  # noqa: E402,F401

__version__ = version()
__all__ = ["AlgorithmError", "ConfigError", "DataError", "Error", "PluginLoadError", "Mixture", "MovementPrimitive",
           "GaussianMixture", "GMR", "DMP", "RunResult", "StudyResult", "add_plugin_dir", "bench", "compare",
           "describe", "fit_mixture", "lasa_shape", "learn_primitive", "plugin_dirs", "plugins", "regress",
           "rejected_plugins", "reload_plugins", "run", "schema", "search_path", "validate", "version"]
