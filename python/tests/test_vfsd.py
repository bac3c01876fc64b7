"""The vfsd module: problems from arrays and from scenario files, every method, reports, metrics."""
import json
import math
import os

import numpy as np
import pytest

import vfsd
from conftest import BEND, SOURCE_DIR, cylinder_problem, ring


def test_registries_list_the_methods_and_metrics():
    names = vfsd.method_names()
    for m in ("vfsd", "membrane", "thin-plate", "rigid-handle"):
        assert m in names
    assert "volume" in vfsd.metric_names()
    assert set(vfsd.default_metric_names()) <= set(vfsd.metric_names())


def test_problem_views_share_the_problems_memory(cylinder):
    V, F = cylinder.V, cylinder.F
    assert V.shape[1] == 3 and F.shape[1] == 3
    assert not V.flags.writeable and not cylinder.regions.flags.writeable
    assert np.shares_memory(cylinder.V, V)  # two reads: one buffer, no copy
    counts = cylinder.region_counts
    assert sum(counts.values()) == V.shape[0]
    assert np.bincount(cylinder.regions, minlength=5).tolist() == [
        counts[k] for k in ("handle", "inner_band", "support", "outer_band", "fixed")]


@pytest.mark.parametrize("method", vfsd.method_names())
def test_every_method_deforms_at_any_amount(cylinder, method):
    try:
        d = vfsd.Deformer(method, threads=1)
        d.prepare(cylinder)
    except vfsd.BackendUnavailable as e:  # vfsd-glsl listed, but no GL context on this machine
        pytest.skip(str(e))
    atol = 1e-5 if "glsl" in method else 1e-9  # the GLSL backend computes in float by default
    for amount in (0.0, 0.4, 1.0):
        r = d.deform(amount)
        P = r.positions
        n = cylinder.V.shape[0]
        # vfsd-refined appends the vertices of its refinement after the n original ones.
        assert P.shape[1] == 3 and (P.shape[0] >= n if method == "vfsd-refined" else P.shape[0] == n)
        assert P.dtype == np.float64 and np.isfinite(P).all()
        assert np.shares_memory(r.positions, P) and not P.flags.writeable
        P = P[:n]
        handle = cylinder.regions == 0
        # H moves rigidly by the motion scaled by the amount: rotation about x through (0, 0, 2).
        a = math.radians(90 * amount)
        R = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
        c = np.array([0, 0, 2.0])
        expected = (cylinder.V[handle] - c) @ R.T + c
        np.testing.assert_allclose(P[handle], expected, atol=atol)
        report = r.report(["volume"])
        assert report["method"] == d.method and report["amount"] == amount
        assert math.isfinite(report["metrics"]["volume_change_pct"])
    if method == "vfsd":  # volume preserving to second order: 0.07 % on this mesh at the full bend
        assert abs(report["metrics"]["volume_change_pct"]) < 0.5


def test_arrays_and_scenario_file_give_the_same_problem_and_result(tmp_path):
    scenario = {
        "name": "cyl", "mesh": "builtin:cylinder?segments=32&rings=40",
        "boundaries": {"k": 2, "inner": {"points": ring(3.4).tolist(), "threshold": 0.1},
                       "outer": {"points": ring(0.6).tolist(), "threshold": 0.1}},
        "handle": {"knob": [0, 0, 4], "joint": [0, 0, 2]}, "motion": BEND,
    }
    path = tmp_path / "cyl.json"
    path.write_text(json.dumps(scenario))
    a, b = cylinder_problem(), vfsd.Problem.from_scenario(str(path))
    assert (a.regions == b.regions).all()
    ra = vfsd.Deformer("vfsd", threads=1)
    rb = vfsd.Deformer("vfsd", threads=1)
    ra.prepare(a)
    rb.prepare(b)
    np.testing.assert_array_equal(ra.deform(0.7).positions, rb.deform(0.7).positions)


def test_metrics_agree_with_the_report(cylinder):
    d = vfsd.Deformer("thin-plate")
    d.prepare(cylinder)
    r = d.deform(1.0)
    m = vfsd.metrics(cylinder, deformed=r.positions, names=["volume", "self_intersections"])
    rep = r.report(["volume", "self_intersections"])["metrics"]
    assert m["volume_change_pct"] == rep["volume_change_pct"]
    assert m["self_intersections_new"] == rep["self_intersections_new"]
    # Without a problem: the rest mesh as arrays (any float/int dtypes, C or Fortran order).
    m2 = vfsd.metrics(V=np.asfortranarray(cylinder.V.astype(np.float32)), F=cylinder.F.astype(np.int64),
                      deformed=np.array(r.positions), names=["volume"])
    assert m2["volume_change_pct"] == pytest.approx(rep["volume_change_pct"], rel=1e-5)


def test_a_scenario_file_from_the_repository():
    p = vfsd.Problem.from_scenario(os.path.join(SOURCE_DIR, "experiments", "scenarios", "box_bend90.json"))
    assert p.name == "box_bend90" and p.V.shape == (4610, 3)


def signed_volume(V, F):
    """Σ x0·(x1×x2)/6 over the faces: the enclosed volume of a closed, outward-oriented mesh."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def test_a_refined_result_exposes_its_own_mesh():
    # A coarse cylinder bent by 45 degrees: the refinement adds ~500 vertices in half a second (the full
    # bend of the fixture takes 40 s of refinement on two shared cores).
    V, F = vfsd.load_mesh("builtin:cylinder?segments=16&rings=20")
    cylinder = vfsd.Problem(V, F, ring(3.4), ring(0.6), knob=[0, 0, 4], joint=[0, 0, 2],
                            motion={"type": "rotate", "axis": [1, 0, 0], "angle_deg": 45})
    n, m = cylinder.V.shape[0], cylinder.F.shape[0]
    d = vfsd.Deformer("vfsd-refined", threads=1)
    d.prepare(cylinder)
    r = d.deform(1.0)
    assert r.changes_connectivity
    N = r.num_vertices
    assert N > n and r.positions.shape == (N, 3) and r.rest_V.shape == (N, 3)
    F = r.F
    assert F.ndim == 2 and F.shape[1] == 3 and F.shape[0] > m and F.dtype.kind == "i"
    assert not F.flags.writeable and not r.rest_V.flags.writeable
    assert np.shares_memory(r.F, F)  # a view of the result's mesh, no copy
    assert F.min() == 0 and F.max() == N - 1 and np.unique(F).size == N  # every vertex in a face
    # The refinement keeps the problem's vertices first, then inserts.
    np.testing.assert_array_equal(r.rest_V[:n], cylinder.V)
    # A closed mesh: every undirected edge in exactly two faces.
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()
    # The faces index the positions the report measured: ΔV/V from (positions, F) and (rest_V, F).
    pct = 100.0 * (signed_volume(r.positions, F) / signed_volume(r.rest_V, F) - 1.0)
    report = r.report(["volume"])
    assert report["vertices"] == N
    assert abs(pct - report["metrics"]["volume_change_pct"]) < 1e-6
    assert abs(pct) < 0.5  # VFSD on the refined mesh is volume preserving to second order too


def test_a_result_of_the_problems_mesh_has_its_faces(cylinder):
    d = vfsd.Deformer("vfsd", threads=1)
    d.prepare(cylinder)
    r = d.deform(0.5)
    assert not r.changes_connectivity and r.num_vertices == cylinder.V.shape[0]
    np.testing.assert_array_equal(r.F, cylinder.F)
    np.testing.assert_array_equal(r.rest_V, cylinder.V)
