#!/usr/bin/python3
"""Time from new boundaries to the first frame, and per further frame, per method and mesh size.

Reads the cells.csv of `vfsd compare` / `vfsd experiment` folders whose scenarios differ in size
(experiments/scaling.json, or `vfsd compare` per size with --amounts A1,A2): per size x method,
  first frame   = setup_ms + one frame + normals: new boundaries, prepare() (factorisation / field
                  set-up) and the first frame after it;
  further frame = frame + normals with the boundaries kept.
With two or more amounts (compare, one repetition each), the first frame is the first amount's and the
further frame the median of the later amounts'. With one amount and repetitions (scaling.json), the
first frame is the slowest repetition (deform_ms_max, the cold one) and the further frame the median.

Usage: /usr/bin/python3 experiments/analysis/first_frame.py DIR... -o OUT_PREFIX
(a size x method found in a later DIR replaces the earlier DIRs' cells: reruns can be appended).
Writes OUT_PREFIX.md (a table, methods x sizes) and OUT_PREFIX.png (log-log, both times vs vertices).
"""
import argparse
import csv
import math
import os
import statistics
import sys


def read_cells(dirs):
    """The ok rows of every DIR/cells.csv; a (vertices, method) in a later DIR replaces an earlier one's."""
    by_key = {}
    for d in dirs:
        path = os.path.join(d, "cells.csv")
        if not os.path.isfile(path):
            sys.exit(f"first_frame.py: {path}: no such file")
        with open(path, newline="") as f:
            here = {}
            for r in csv.DictReader(f):
                if r.get("status") == "ok":
                    here.setdefault((r["vertices"], r["method"]), []).append(r)
        by_key.update(here)
    return [r for rs in by_key.values() for r in rs]


def number(row, key):
    v = row.get(key, "")
    if v == "":
        return None
    x = float(v)
    return x if math.isfinite(x) else None


def collect(rows):
    """{(vertices, method): {"first": ms, "further": ms, "setup": ms}}."""
    groups = {}
    for r in rows:
        key = (int(r["vertices"]), r["method"])
        groups.setdefault(key, []).append(r)
    out = {}
    for key, rs in groups.items():
        rs.sort(key=lambda r: float(r["amount"]))
        normals = [number(r, "normals_ms_median") or 0.0 for r in rs]
        frame = [number(r, "deform_ms_median") + n for r, n in zip(rs, normals)]
        setup = number(rs[0], "setup_ms")
        if len(rs) > 1:
            first, further = setup + frame[0], statistics.median(frame[1:])
        else:
            first, further = setup + number(rs[0], "deform_ms_max") + normals[0], frame[0]
        out[key] = {"setup": setup, "first": first, "further": further}
    return out


def fmt(ms):
    if ms is None:
        return "–"
    return f"{ms / 1000:.3g} s" if ms >= 1000 else f"{ms:.3g} ms"


def write_table(data, path):
    sizes = sorted({v for v, _ in data})
    methods = sorted({m for _, m in data}, key=lambda m: (m != "vfsd", m))
    lines = ["| method | " + " | ".join(f"{v:,} v: first / further" for v in sizes) + " |",
             "|---|" + "---|" * len(sizes)]
    for m in methods:
        cells = []
        for v in sizes:
            d = data.get((v, m))
            cells.append(f"{fmt(d['first'])} / {fmt(d['further'])}" if d else "not run")
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)


def plot(data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    methods = sorted({m for _, m in data}, key=lambda m: (m != "vfsd", m))
    fig, axes = plt.subplots(1, 2, figsize=(12.5, 4.8), sharey=True)
    palette = plt.get_cmap("tab20").colors
    colour = {m: palette[i % len(palette)] for i, m in enumerate(x for x in methods if x != "vfsd")}
    for ax, which, title in ((axes[0], "first", "new boundaries → first frame"),
                             (axes[1], "further", "each further frame")):
        for m in methods:
            pts = sorted((v, d[which]) for (v, mm), d in data.items() if mm == m and d[which] is not None)
            if not pts:
                continue
            style = dict(linewidth=2.5, color="black") if m == "vfsd" else dict(linewidth=1.2, color=colour[m])
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=m, **style)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("vertices")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("ms")
    axes[1].legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=120)
    os.replace(path + ".tmp.png", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("-o", "--output", required=True, help="output prefix (writes PREFIX.md and PREFIX.png)")
    a = ap.parse_args()
    data = collect(read_cells(a.dirs))
    if not data:
        sys.exit("first_frame.py: no successful cells")
    write_table(data, a.output + ".md")
    plot(data, a.output + ".png")
    print(open(a.output + ".md").read(), end="")


if __name__ == "__main__":
    main()
