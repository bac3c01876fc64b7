#!/usr/bin/python3
"""caption.py CELLS_CSV METHOD [AMOUNT]: the caption under a comparison image, from the cells.csv that
`vfsd compare` (like `vfsd experiment`) writes: the volume change and the new self-intersection count
of METHOD at AMOUNT (default 1), and its flipped faces where the distortion metric ran."""
import csv
import sys

path, method = sys.argv[1], sys.argv[2]
amount = sys.argv[3] if len(sys.argv) > 3 else "1"
for row in csv.DictReader(open(path)):
    if row["method"] == method and row["amount"] == amount:
        if row["status"] != "ok":
            print("FAILED")
            break
        dv = row.get("volume_change_pct", "")
        si = row.get("self_intersections_new", "")
        dv = f"{float(dv):+.3f}%" if dv else "n/a"
        flipped = row.get("flipped_faces", "")
        print(f"DV/V {dv}  NEW SI {si or 'n/a'}" + (f"  FLIPPED {flipped}" if flipped else ""))
        break
else:
    print("n/a")
