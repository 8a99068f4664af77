"""Shared fixtures of the Python suite: the module under test (PYTHONPATH=<build>/python, set by
CTest), the build's inklearn program for the round trips, and small known data sets."""
import os
from pathlib import Path

import numpy as np
import pytest

import inklearn

SOURCE_DIR = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def program():
    """The inklearn program of the same build (INKLEARN_PROGRAM, else the build's bin/inklearn)."""
    from inklearn import _build
    path = Path(os.environ.get("INKLEARN_PROGRAM", _build.PROGRAM))
    if not path.is_file():
        pytest.skip(f"no inklearn program at {path}")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def blobs(n_per=200, seed=3):
    """Three well separated 2-D Gaussian blobs (centres (0, 0), (8, 1), (3, 7)) and their labels."""
    rng = np.random.RandomState(seed)
    centres = np.array([[0.0, 0.0], [8.0, 1.0], [3.0, 7.0]])
    scales = [np.array([[1.0, 0.3], [0.0, 0.6]]), np.array([[0.5, 0.0], [0.2, 1.2]]), np.eye(2) * 0.8]
    X = np.vstack([c + rng.randn(n_per, 2) @ s for c, s in zip(centres, scales)])
    return X, np.repeat(np.arange(3), n_per), centres


def arc(n=400, seed=5):
    """Points along a curved stroke (a quarter circle of radius 40 px, 1.5 px wide)."""
    rng = np.random.RandomState(seed)
    a = rng.uniform(0, np.pi / 2, n)
    r = 40 + rng.randn(n) * 1.5
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


@pytest.fixture
def ink():
    return inklearn
