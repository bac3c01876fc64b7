#!/usr/bin/python3
"""table1_from_reports.py OUT.md REPORT.json...: Table 1 (vertices/s for integration and integration
+ normals) from `vfsd deform` reports, measured on this machine, next to the paper's numbers."""
import json
import os
import sys

PAPER = {"box": (47296, 788267, 647890), "dragon": (86814, 413400, 369421), "leg1": (31014, 449478, 382889),
         "leg2": (31014, 443057, 364871), "finger": (2725, 454167, 454167)}
out = sys.argv[1]
lines = ["# Table 1 (measured here with `vfsd deform`, VFSD CPU backend, amount 1)", "",
         "Not the experiments engine's table (`vfsd experiment` unavailable in this build, or it failed): one run per scene.", "",
         "| shape | vertices | v/s (integration) | v/s (integration + normals) | paper vertices | paper v/s (int.) | paper v/s (int. + normals) |",
         "|---|---|---|---|---|---|---|"]
for path in sys.argv[2:]:
    label = os.path.basename(path).replace("table1_", "").replace(".json", "")
    r = json.load(open(path))
    t = r["timing_ms"]
    n = r["vertices"]
    p = PAPER.get(label, ("", "", ""))
    lines.append(f"| {label} | {n} | {n / (t['deform'] / 1000):,.0f} | {n / ((t['deform'] + t['normals']) / 1000):,.0f} | "
                 f"{p[0]} | {p[1]} | {p[2]} |")
open(out + ".tmp", "w").write("\n".join(lines) + "\n")
os.replace(out + ".tmp", out)
print(f"  {os.path.basename(out)}")
