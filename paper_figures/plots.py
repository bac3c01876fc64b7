#!/usr/bin/python3
"""plots.py WORK OUT: the comparison plots from `vfsd compare` output in WORK.

fig4_volume_vs_angle.png: |volume change| versus bend angle per method (WORK/compare_sweep/, a
  sweep of amounts on one Fig. 4 scene; angle = amount x the scenario's angle).
table1_vertices_per_second.png: deformed vertices per second (per-frame time of each method)
  versus mesh size (WORK/scaling_*/, one box resolution each).

The figure functions (volume_figure, throughput_figure) are shared with
experiments/analysis/html_report.py, which embeds the same plots in an experiment's index.html.
"""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def volume_figure(series, title, xlabel="bend angle (degrees)"):
    """|volume change| (%) versus x per method; series = {method: [(x, |dV/V| %), ...]}."""
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for m, pts in sorted(series.items()):
        pts = sorted(pts)
        ax.plot([p[0] for p in pts], [max(p[1], 1e-6) for p in pts], "-o", lw=2.5 if m.startswith("vfsd") else 1.2,
                label=m)
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("|volume change| (%)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return fig


def throughput_figure(series, title):
    """Vertices per second versus mesh vertices per method; series = {method: [(vertices, v/s), ...]}."""
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for m, pts in sorted(series.items()):
        pts = sorted(pts)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-o", lw=2.5 if m.startswith("vfsd") else 1.2, label=m)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("mesh vertices")
    ax.set_ylabel("vertices / s (per-frame deform time)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return fig


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png")
    os.replace(path + ".tmp.png", path)
    plt.close(fig)
    print(f"  {name}")


def main(work, out):
    sweep = os.path.join(work, "compare_sweep")
    if os.path.exists(os.path.join(sweep, "cells.csv")):
        meta = json.load(open(os.path.join(sweep, "scenario.json")))
        angle = meta.get("motion", {}).get("angle_deg", 90.0)
        series = {}
        for row in csv.DictReader(open(os.path.join(sweep, "cells.csv"))):
            if row["status"] != "ok" or not row["volume_change_pct"]:
                continue
            series.setdefault(row["method"], []).append(
                (float(row["amount"]) * angle, abs(float(row["volume_change_pct"]))))
        save(volume_figure(series, f"Volume change vs bend angle: {meta.get('name', '')} (measured here)"), out,
             "fig4_volume_vs_angle.png")

    series = {}
    for d in sorted(glob.glob(os.path.join(work, "scaling_*"))):
        for path in glob.glob(os.path.join(d, "cells", "*.json")):  # vfsd compare's cell records
            record = json.load(open(path))
            if record.get("status") != "ok" or record.get("cell", {}).get("amount") != 1:
                continue
            r = record["report"]
            ms = r.get("timing_ms", {}).get("deform")
            if not ms:
                continue
            series.setdefault(r["method"] + ("-glsl" if r.get("backend") == "glsl" and r["method"] == "vfsd" else ""),
                              []).append((r["vertices"], r["vertices"] / (ms / 1000.0)))
    if series:
        save(throughput_figure(series, "Throughput vs mesh size: box bend 90 deg (measured here)"), out,
             "table1_vertices_per_second.png")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
