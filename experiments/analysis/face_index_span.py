#!/usr/bin/env python3
"""How far apart in memory a mesh's faces reach: for every face of an OFF file, the largest difference of
its three vertex indices (a face whose corners are far apart costs cache misses wherever per-vertex data is
gathered, e.g. the vertex normals; README, "1M vertices of a real mesh").

Usage: /usr/bin/python3 experiments/analysis/face_index_span.py MESH.off
"""
import sys

import numpy as np


def read_off_faces(path):
    with open(path) as f:
        tokens = [line for line in f.read().split("\n") if line.strip() and not line.startswith("#")]
    if not tokens or tokens[0].strip() != "OFF":
        sys.exit(f"{path}: not an OFF file (first line {tokens[0] if tokens else ''!r})")
    nv, nf, _ = map(int, tokens[1].split()[:3])
    faces = np.array([list(map(int, line.split()[1:4])) for line in tokens[2 + nv:2 + nv + nf]], dtype=np.int64)
    if faces.shape != (nf, 3):
        sys.exit(f"{path}: expected {nf} triangles, read {faces.shape[0]}")
    return nv, faces


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    nv, F = read_off_faces(sys.argv[1])
    span = np.abs(F[:, [0, 1, 2]] - F[:, [1, 2, 0]]).max(axis=1)
    print(f"{sys.argv[1]}: {nv} vertices, {len(F)} faces; largest index difference within a face: "
          f"median {np.median(span):.0f}, 90th percentile {np.percentile(span, 90):.0f}; "
          f"faces above 65,536: {100.0 * np.mean(span > 65536):.1f} %")


if __name__ == "__main__":
    main()
