#!/usr/bin/env python3
"""Penn-Fudan's PASCAL v1.00 annotation files as lookout's annotation CSV (datasets/annotation_file.h).

    python3 scripts/pennfudan_csv.py ../shared/datasets/pennfudan > /tmp/pennfudan.csv
    lookout eval --model models/inria_scene15_weighted.lkm --annotations /tmp/pennfudan.csv \
        --image-root ../shared/datasets/pennfudan --threads 2 --json /tmp/pf.json

Boxes are 1-based inclusive (Xmin, Ymin) - (Xmax, Ymax); the CSV takes x, y (0-based) and
width, height. Images come in annotations.lst's order; every box is a person.
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/datasets/pennfudan")
print("image,x,y,width,height,label")
for line in (root / "annotations.lst").read_text().splitlines():
    if not line.strip():
        continue
    image = None
    for a in (root / line.strip()).read_text(errors="replace").splitlines():
        m = re.search(r'Image filename : "([^"]+)"', a)
        if m:
            image = m.group(1)
        m = re.search(r"\((\d+), (\d+)\) - \((\d+), (\d+)\)\s*$", a)
        if m and a.startswith("Bounding box"):
            if image is None:
                sys.exit(f"{line}: a box before the image filename")
            x1, y1, x2, y2 = map(int, m.groups())
            print(f"{image},{x1 - 1},{y1 - 1},{x2 - x1 + 1},{y2 - y1 + 1},person")
