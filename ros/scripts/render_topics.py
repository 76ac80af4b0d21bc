#!/usr/bin/env python3
"""Renders what lookout_node published (a record_topics.py recording) as one PNG, the top
view an rviz session with ros/rviz/lookout.rviz shows: the downsampled occupancy grid
(~grid), the tracks' trails (~tracks) with the latest positions, the target (~target,
red), the robot's path (/odom) and the camera's direction (robot heading + ~pan, yellow).

  render_topics.py TOPICS.jsonl OUT.png [--at STAMP] [--trail SECONDS]

Needs only numpy (no matplotlib, no OpenCV): the PNG is written with zlib.
"""
import json
import math
import struct
import sys
import zlib

import numpy as np


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main(argv):
    args = argv[1:]
    at, trail = None, 3.0
    if "--at" in args:
        k = args.index("--at")
        at = float(args[k + 1])
        del args[k:k + 2]
    if "--trail" in args:
        k = args.index("--trail")
        trail = float(args[k + 1])
        del args[k:k + 2]
    if len(args) != 2:
        print(__doc__)
        return 2
    lines = [json.loads(l) for l in open(args[0])]
    by = {}
    for l in lines:
        by.setdefault(l["topic"], []).append(l)
    if "grid" not in by:
        print("%s: no ~grid message" % args[0])
        return 1
    if at is None:
        at = by["tracks"][-1]["stamp"] if "tracks" in by else by["grid"][-1]["stamp"]
    grid = [g for g in by["grid"] if g["stamp"] <= at + 1e-9][-1]
    n, res = grid["width"], grid["resolution"]
    ox, oy = grid["origin"]
    scale = 4  # px per grid cell
    data = np.array(grid["data"], dtype=np.int16).reshape(grid["height"], n)
    img = np.full((grid["height"], n, 3), 90, np.uint8)  # unknown: grey
    img[data == 0] = (235, 235, 235)
    img[data == 100] = (20, 20, 20)
    img = np.repeat(np.repeat(img, scale, axis=0), scale, axis=1)[::-1].copy()  # y up
    H, W, _ = img.shape

    def px(x, y):
        return int((x - ox) / res * scale), H - 1 - int((y - oy) / res * scale)

    def dot(x, y, r, color):
        cx, cy = px(x, y)
        for dy in range(-r, r + 1):
            for dx in range(-r, r + 1):
                if dx * dx + dy * dy <= r * r and 0 <= cx + dx < W and 0 <= cy + dy < H:
                    img[cy + dy, cx + dx] = color

    def line(x0, y0, x1, y1, color, width=1):
        steps = int(max(abs(x1 - x0), abs(y1 - y0)) / res * scale) + 1
        for i in range(steps + 1):
            f = i / steps
            dot(x0 + f * (x1 - x0), y0 + f * (y1 - y0), width, color)

    for o in by.get("odom", []):
        if o["stamp"] <= at:
            dot(o["pose"][0], o["pose"][1], 1, (0, 160, 0))
    for t in by.get("tracks", []):
        if at - trail <= t["stamp"] <= at:
            for p in t["poses"]:
                dot(p[0], p[1], 1, (80, 150, 255))
    last = [t for t in by.get("tracks", []) if t["stamp"] <= at][-1]
    for p in last["poses"]:
        dot(p[0], p[1], 6, (0, 90, 255))
    targets = [t for t in by.get("target", []) if abs(t["stamp"] - last["stamp"]) < 1e-6]
    odom = [o for o in by.get("odom", []) if o["stamp"] <= at]
    pans = [p for p in by.get("pan", []) if p["stamp"] <= at]
    if odom:
        x, y, th = odom[-1]["pose"]
        dot(x, y, 7, (0, 200, 0))
        line(x, y, x + 0.8 * math.cos(th), y + 0.8 * math.sin(th), (0, 120, 0), 2)
        if pans:
            a = th + pans[-1]["position"][0]
            line(x, y, x + 6 * math.cos(a), y + 6 * math.sin(a), (240, 200, 0), 1)
    for t in targets:
        dot(t["x"], t["y"], 9, (230, 30, 30))
        dot(t["x"], t["y"], 5, (0, 90, 255))
    write_png(args[1], img)
    print("%s: %dx%d px, grid %dx%d at %.2f m, stamp %.2f, %d tracks, target %s" % (
        args[1], W, H, n, grid["height"], res, at, len(last["poses"]), "yes" if targets else "no"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
