#!/usr/bin/python3
"""Fig. 1 of von Funck/Theisel/Seidel: blending the deformation, in 2-D.

Reproduces the four panels: a linear scalar field e (left; its field v_e = (-de/dy, de/dx) is a
translation along the isolines of e), the blending function b built from two implicit polygonal
boundaries (centre left), the blended field p = b*e (centre right) and the divergence-free field
v = (-dp/dy, dp/dx) (right), drawn with streamlines.

The 2-D analogue of the testbed's field code (src/field/polygon_distance.cpp, blend.cpp):
  d(x)  = (sum_j l_j(x)^-k)^(-1/k)          Eq. 6, k = 2, l_j the distance to polygon segment j
  b     = w_i do^3 / (w_i do^3 + w_o di^3)   Eq. 7, di = d_i - t_i, do = d_o - t_o
with b = 1 inside the inner tube and in the handle (inside the inner polygon), b = 0 inside the
outer tube and outside the outer polygon (the fixed part), as the region classification does.
Usage: fig1_construction.py OUT_DIR
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def polygon(centre, rx, ry, n, phase=0.0):
    a = phase + 2 * np.pi * np.arange(n) / n
    return np.stack([centre[0] + rx * np.cos(a), centre[1] + ry * np.sin(a)], axis=1)


def segment_distance(px, py, a, b):
    ab = b - a
    t = ((px - a[0]) * ab[0] + (py - a[1]) * ab[1]) / (ab @ ab)
    t = np.clip(t, 0.0, 1.0)
    qx, qy = a[0] + t * ab[0], a[1] + t * ab[1]
    return np.hypot(px - qx, py - qy)


def polygon_distance(px, py, pts, k=2):
    acc = np.zeros_like(px)
    for j in range(len(pts)):
        l = np.maximum(segment_distance(px, py, pts[j], pts[(j + 1) % len(pts)]), 1e-12)
        acc += l ** (-k)
    return acc ** (-1.0 / k)


def inside(px, py, pts):
    """Even-odd point-in-polygon test."""
    res = np.zeros(px.shape, dtype=bool)
    n = len(pts)
    for j in range(n):
        (x0, y0), (x1, y1) = pts[j], pts[(j + 1) % n]
        cond = (y0 > py) != (y1 > py)
        xint = x0 + (py - y0) * (x1 - x0) / np.where(y1 != y0, y1 - y0, 1e-300)
        res ^= cond & (px < xint)
    return res


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out"
    os.makedirs(out, exist_ok=True)
    n = 301
    xs = np.linspace(-2.0, 2.0, n)
    X, Y = np.meshgrid(xs, xs)
    h = xs[1] - xs[0]

    e = Y.copy()  # linear field; v_e = (-1, 0): translation along its isolines
    inner = polygon((0.35, 0.15), 0.55, 0.45, 8, 0.2)
    outer = polygon((0.0, 0.0), 1.6, 1.35, 12, 0.1)
    t_i = t_o = 0.06
    w_i = w_o = 1.0
    d_i = polygon_distance(X, Y, inner)
    d_o = polygon_distance(X, Y, outer)
    di, do = d_i - t_i, d_o - t_o
    with np.errstate(divide="ignore", invalid="ignore"):
        b = w_i * do ** 3 / (w_i * do ** 3 + w_o * di ** 3)
    handle = inside(X, Y, inner)
    fixed = ~inside(X, Y, outer)
    b = np.where(di <= 0, 1.0, b)
    b = np.where(do <= 0, 0.0, b)
    b = np.where(handle, 1.0, b)
    b = np.where(fixed & (do > 0), 0.0, b)
    b = np.clip(np.nan_to_num(b), 0.0, 1.0)

    p = b * e
    dpdy, dpdx = np.gradient(p, h, h)
    vx, vy = -dpdy, dpdx
    dvx_dx = np.gradient(vx, h, axis=1)
    dvy_dy = np.gradient(vy, h, axis=0)
    div = dvx_dx + dvy_dy
    interior = (slice(3, -3), slice(3, -3))
    div_max = np.abs(div[interior]).max()
    vmag = np.hypot(vx, vy)

    def draw_polys(ax):
        for pts, c in ((inner, "#d91f1a"), (outer, "#1a40d9")):
            q = np.vstack([pts, pts[:1]])
            ax.plot(q[:, 0], q[:, 1], "-o", color=c, lw=2.0, ms=3.5)

    panels = []

    def draw_panel(ax, title, draw):
        """One panel on the [-2, 2]² square, as alone and in the combined row."""
        draw(ax)
        ax.set_title(title, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlim(-2, 2)
        ax.set_ylim(-2, 2)
        ax.set_xticks([])
        ax.set_yticks([])

    def panel(name, title, draw):
        fig, ax = plt.subplots(figsize=(4.2, 4.2), dpi=110)
        draw_panel(ax, title, draw)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"fig1_{name}.png"))
        plt.close(fig)
        panels.append((title, draw))

    def linear(ax):
        ax.imshow(e, extent=(-2, 2, -2, 2), origin="lower", cmap="coolwarm")
        ax.contour(X, Y, e, levels=12, colors="k", linewidths=0.5)
        ax.streamplot(X, Y, -np.ones_like(e), np.zeros_like(e), density=0.8, color="k", linewidth=0.8)

    def blending(ax):
        im = ax.imshow(b, extent=(-2, 2, -2, 2), origin="lower", cmap="viridis", vmin=0, vmax=1)
        ax.contour(X, Y, b, levels=[0.1, 0.3, 0.5, 0.7, 0.9], colors="w", linewidths=0.6)
        draw_polys(ax)
        plt.colorbar(im, ax=ax, fraction=0.046, pad=0.03)

    def blended(ax):
        ax.imshow(p, extent=(-2, 2, -2, 2), origin="lower", cmap="coolwarm")
        ax.contour(X, Y, p, levels=16, colors="k", linewidths=0.5)
        draw_polys(ax)

    def divfree(ax):
        ax.imshow(vmag, extent=(-2, 2, -2, 2), origin="lower", cmap="Greys", alpha=0.5)
        ax.streamplot(X, Y, vx, vy, density=1.3, color=vmag, cmap="viridis", linewidth=0.9)
        draw_polys(ax)

    panel("linear_field", "linear field e = y (translation)", linear)
    panel("blending_function", "blending function b (Eq. 7)", blending)
    panel("blended_field", "blended field p = b e", blended)
    panel("divergence_free_field", f"v = (-dp/dy, dp/dx); max|div v| = {div_max:.1e}", divfree)

    fig, axes = plt.subplots(1, 4, figsize=(16, 4.3), dpi=100)
    for ax, (title, draw) in zip(axes, panels):
        draw_panel(ax, title, draw)
    fig.suptitle("Fig. 1: blending the deformation (2-D; red: inner boundary, blue: outer boundary)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig1_construction.png"))
    plt.close(fig)
    print(f"fig1: wrote 5 PNGs to {out} (max |div v| on the grid = {div_max:.2e}, max |v| = {vmag.max():.2f})")


if __name__ == "__main__":
    main()
