"""Shared fixtures of the vfsd Python tests: a small paper-style cylinder problem given as arrays."""
import math
import os

import numpy as np
import pytest

import vfsd

SOURCE_DIR = os.environ.get("VFSD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def ring(z, n=8, r=1.0):
    """n points on the circle of radius r about the z axis at height z: a closed polygon."""
    return np.array([[r * math.cos(2 * math.pi * i / n), r * math.sin(2 * math.pi * i / n), z] for i in range(n)])


BEND = {"type": "rotate", "axis": [1, 0, 0], "angle_deg": 90}


def cylinder_problem(segments=32, rings=40, **kw):
    V, F = vfsd.load_mesh(f"builtin:cylinder?segments={segments}&rings={rings}")
    return vfsd.Problem(V, F, ring(3.4), ring(0.6), knob=[0, 0, 4], joint=[0, 0, 2], motion=BEND, **kw)


@pytest.fixture(scope="module")
def cylinder():
    return cylinder_problem()
