#!/usr/bin/python3
"""tooth_gap.py REST.off DEFORMED.off: the smallest distance between neighbouring teeth of a comb (the
connected parts of the surface below its spine, rest y < 0, ordered along x), at rest and deformed,
as "REST_GAP DEFORMED_GAP TEETH". Vertex-to-vertex distances (cKDTree), so an upper bound of the
surface gap by at most half a lattice cell; the exact contact test is the self-intersection count."""
import sys

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree


def read_off(path):
    tokens = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line:
                tokens.extend(line.split())
    if tokens[0].upper() != "OFF":
        raise SystemExit(f"tooth_gap: {path}: not an OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    v = np.array(tokens[4:4 + 3 * nv], dtype=float).reshape(nv, 3)
    faces, i = [], 4 + 3 * nv
    for _ in range(nf):
        k = int(tokens[i])
        faces.append([int(t) for t in tokens[i + 1:i + 1 + k]])
        i += 1 + k
    return v, faces


rest, faces = read_off(sys.argv[1])
deformed, _ = read_off(sys.argv[2])
if rest.shape != deformed.shape:
    raise SystemExit(f"tooth_gap: {sys.argv[1]} has {len(rest)} vertices, {sys.argv[2]} {len(deformed)}")
below = rest[:, 1] < -1e-9
rows, cols = [], []
for f in faces:
    for a, b in zip(f, f[1:] + f[:1]):
        if below[a] and below[b]:
            rows.append(a)
            cols.append(b)
n = len(rest)
g = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
_, label = connected_components(g, directed=False)
teeth = sorted({label[v] for v in np.nonzero(below)[0]}, key=lambda c: rest[label == c, 0].mean())
members = [np.nonzero((label == c) & below)[0] for c in teeth]


def gap(x):
    best = np.inf
    for a, b in zip(members, members[1:]):
        d, _ = cKDTree(x[b]).query(x[a])
        best = min(best, d.min())
    return best


print(f"{gap(rest):.4g} {gap(deformed):.4g} {len(members)}")
