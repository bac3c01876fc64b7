"""Bad input arrives as a vfsd exception (a ValueError/OSError/RuntimeError) with the library's message,
never as a crash."""
import numpy as np
import pytest

import vfsd
from conftest import BEND, ring


@pytest.fixture(scope="module")
def mesh():
    return vfsd.load_mesh("builtin:cylinder?segments=16&rings=40")


def problem(V, F, inner=None, outer=None, **kw):
    kw.setdefault("motion", BEND)
    return vfsd.Problem(V, F, ring(3.4) if inner is None else inner, ring(0.6) if outer is None else outer,
                        knob=[0, 0, 4], joint=[0, 0, 2], **kw)


def raises(exc, needle, fn, *args, **kw):
    with pytest.raises(exc) as e:
        fn(*args, **kw)
    assert needle in str(e.value), str(e.value)
    return e.value


def test_wrong_shapes(mesh):
    V, F = mesh
    raises(vfsd.InvalidInput, "V: expected shape (n, 3), got (%d, 2)" % V.shape[0], problem, V[:, :2], F)
    raises(vfsd.InvalidInput, "F: expected shape (n, 3), got (%d,)" % F.size, problem, V, F.ravel())
    raises(vfsd.InvalidInput, "inner: expected shape (n, 3)", problem, V, F, inner=ring(3.4)[:, :2])
    raises(vfsd.InvalidInput, "V: expected a numpy array", problem, V.tolist(), F)


def test_wrong_dtypes(mesh):
    V, F = mesh
    raises(vfsd.InvalidInput, "V: expected dtype float64", problem, V.astype(np.int64), F)
    raises(vfsd.InvalidInput, "F: expected dtype an integer type, got float64", problem, V, F.astype(np.float64))
    raises(vfsd.InvalidInput, "V: expected dtype", problem, V.astype(object), F)


def test_nan_positions(mesh):
    V, F = mesh
    W = np.array(V)
    W[5, 1] = np.nan
    e = raises(vfsd.InvalidInput, "vertex 5", problem, W, F)
    assert isinstance(e, ValueError)
    inner = ring(3.4)
    inner[2, 0] = np.inf
    raises(vfsd.InvalidInput, "inner: point 2 has a non-finite coordinate (inf)", problem, V, F, inner=inner)
    raises(vfsd.InvalidInput, "motion: not valid JSON", problem, V, F,
           motion={"type": "rotate", "axis": [1, 0, 0], "angle_deg": float("nan")})


def test_open_polygon_and_bad_faces(mesh):
    V, F = mesh
    raises(vfsd.InvalidInput, "a closed polygon needs at least 3 points, got 2", problem, V, F, inner=ring(3.4)[:2])
    G = np.array(F)
    G[3, 0] = V.shape[0]
    raises(vfsd.InvalidInput, "face 3 has vertex index %d" % V.shape[0], problem, V, F=G)


def test_bad_names_and_files(mesh):
    V, F = mesh
    raises(vfsd.InvalidInput, "unknown method 'frobnicate' (valid: vfsd", vfsd.Deformer, "frobnicate")
    raises(vfsd.InvalidInput, "motion.type", problem, V, F, motion={"type": "wiggle"})
    e = raises(vfsd.IoError, "/nonexistent/s.json", vfsd.Problem.from_scenario, "/nonexistent/s.json")
    assert isinstance(e, OSError)
    p = problem(V, F)
    d = vfsd.Deformer("vfsd")
    raises(vfsd.InvalidInput, "deform before prepare", d.deform, 1.0)
    d.prepare(p)
    raises(vfsd.InvalidInput, "amount", d.deform, float("nan"))
    r = d.deform(0.5)
    raises(vfsd.InvalidInput, "unknown metric 'nope'", r.report, ["nope"])
    raises(vfsd.InvalidInput, "positions for", vfsd.metrics, p, deformed=r.positions[:10])
