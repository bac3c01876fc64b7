#!/usr/bin/env python3
"""Deforms a CGAL mesh with every method over a range of amounts and plots the volume change ΔV/V
against the amount (README "Using the testbed as a library").

Usage: PYTHONPATH=build/python /usr/bin/python3 python/examples/volume_vs_amount.py \
           [SCENARIO.json] [-o volume_vs_amount.png] [--methods vfsd,thin-plate,arap]
SCENARIO defaults to datasets/scenarios/armadillo_leg_bend.json (CGAL's armadillo, made by
scripts/datasets.sh). Needs python3-matplotlib.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import numpy as np

import vfsd


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=os.path.join(root, "datasets", "scenarios", "armadillo_leg_bend.json"))
    ap.add_argument("-o", "--output", default="volume_vs_amount.png")
    ap.add_argument("--methods", default="vfsd,membrane,thin-plate,lse,arap")
    ap.add_argument("--amounts", type=int, default=9, help="amounts evenly in [0, 1]")
    args = ap.parse_args()

    try:
        problem = vfsd.Problem.from_scenario(args.scenario)
    except (vfsd.InvalidInput, vfsd.IoError) as e:
        sys.exit(f"volume_vs_amount: {e}")
    amounts = np.linspace(0.0, 1.0, args.amounts)
    fig, ax = plt.subplots(figsize=(6, 4))
    for method in args.methods.split(","):
        d = vfsd.Deformer(method)
        d.prepare(problem)
        dv = []
        for a in amounts:
            try:
                dv.append(d.deform(a).report(["volume"])["metrics"]["volume_change_pct"])
            except vfsd.SolverFailure as e:  # e.g. the tubes touch at this amount: a gap in the curve
                print(f"{method} at {a:.2f}: {e}", file=sys.stderr)
                dv.append(np.nan)
        ax.plot(amounts, dv, marker="o", label=method)
        print(method, " ".join(f"{x:.4f}" for x in dv))
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set_xlabel("amount λ of the motion")
    ax.set_ylabel("ΔV/V (%)")
    ax.set_title(f"{problem.name}: {problem.V.shape[0]} vertices")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
