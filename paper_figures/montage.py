#!/usr/bin/python3
"""montage.py OUT.png [--columns N] TITLE IMAGE...: puts PNGs side by side (one row, or N columns)."""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

args = sys.argv[1:]
cols = None
if "--columns" in args:
    i = args.index("--columns")
    cols = int(args[i + 1])
    del args[i:i + 2]
out, title = args[0], args[1]
rest = args[2:]
images = [p for p in rest if os.path.exists(p)]
if not images:
    print(f"montage: no images for {out}", file=sys.stderr)
    sys.exit(0)
cols = cols or len(images)
rows = math.ceil(len(images) / cols)
first = mpimg.imread(images[0])
h, w = first.shape[:2]
fig, axes = plt.subplots(rows, cols, figsize=(cols * w / 100, rows * h / 100 + 0.5), dpi=100, squeeze=False)
for ax in axes.flat:
    ax.axis("off")
for ax, p in zip(axes.flat, images):
    ax.imshow(mpimg.imread(p))
fig.suptitle(title, fontsize=12)
fig.tight_layout(rect=(0, 0, 1, 0.97))
fig.savefig(out + ".tmp.png")
os.replace(out + ".tmp.png", out)
print(f"  {os.path.basename(out)}")
