#!/usr/bin/env python3
"""The person walking ahead of the robot in a CMU log, and the moving objects away from them.

    python3 scripts/person_ahead.py LOG JSONL [--radius 0.5] [--gap 10]

LOG: a CMU 16-831 log ("L x y theta xl yl thetal r1..r180 ts", ranges in cm, 180 beams of
1 deg from -90 deg), robotdata1.log in docs/GRID.md. JSONL: `lookout track --jsonl` of
the same log (one line a scan: the corrected laser pose and the reported objects).

The person is found in the raw ranges alone, independently of the tracker (docs/GRID.md,
"robotdata1's object ahead is a person", session 9's rule): a leg is a run of returns
0.05-0.25 m wide that stands at least 0.1 m in front of the returns on both sides; a person
is the closest two legs 0.1-0.5 m apart, both 0.8-3 m from the laser and within 60 deg of
ahead. Where the pair is not seen (a leg hides the other), the person's place is
interpolated in the world frame between two scans at most --gap scans apart whose persons
lie within 1.5 m of each other.

Prints one JSON object:
  labelled_scans                scans where the leg pair is seen
  on_person_per_labelled_scan   objects within --radius of a leg there
  elsewhere_per_labelled_scan   the other objects there
  person_scans                  labelled scans and interpolated ones
  elsewhere_per_person_scan     objects farther than --radius + 0.2 m (half a stride)
                                from the person's place on those scans
  elsewhere_person_like_per_person_scan
                                those of them whose leg-model score reaches --threshold
                                (`track --leg-model`: other people passing); null when
                                the JSONL carries no scores
  objects_per_scan              every object, every scan (track's figure)
Exit status 2 on bad input, naming the file and line.
"""
import argparse
import bisect
import json
import math
import sys


def fail(msg):
    print("person_ahead: " + msg, file=sys.stderr)
    sys.exit(2)


def read_cmu(path):
    scans = []
    try:
        f = open(path)
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))
    with f:
        for n, line in enumerate(f, 1):
            t = line.split()
            if not t or t[0] != "L":
                continue
            if len(t) < 187:
                fail("%s:%d: an L record needs 180 ranges" % (path, n))
            try:
                scans.append([float(v) / 100 for v in t[7:187]])
            except ValueError:
                fail("%s:%d: a range is not a number" % (path, n))
    if not scans:
        fail("%s: no CMU L records" % path)
    return scans


def legs(r):
    """Leg-wide runs standing out of their neighbours, as (x, y) in the laser frame."""
    out, i, n = [], 0, len(r)
    while i < n:
        if r[i] >= 80:  # no return
            i += 1
            continue
        j = i
        while j + 1 < n and r[j + 1] < 80 and abs(r[j + 1] - r[j]) < 0.1:
            j += 1
        pts = [(r[k] * math.cos(math.radians(k - 90)), r[k] * math.sin(math.radians(k - 90)))
               for k in range(i, j + 1)]
        width = math.dist(pts[0], pts[-1])
        near = min(r[i:j + 1])
        left = r[i - 1] if i > 0 else math.inf
        right = r[j + 1] if j + 1 < n else math.inf
        if 0.05 <= width <= 0.25 and left - near >= 0.1 and right - near >= 0.1:
            out.append((sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts)))
        i = j + 1
    return out


def leg_pair(r):
    ahead = [p for p in legs(r)
             if 0.8 <= math.hypot(*p) <= 3.0 and abs(math.degrees(math.atan2(p[1], p[0]))) <= 60]
    best = None
    for a in range(len(ahead)):
        for b in range(a + 1, len(ahead)):
            d = math.dist(ahead[a], ahead[b])
            if 0.1 <= d <= 0.5 and (best is None or d < best[0]):
                best = (d, ahead[a], ahead[b])
    return best[1:] if best else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("jsonl")
    ap.add_argument("--radius", type=float, default=0.5, help="an object this close to a leg is on the person [m]")
    ap.add_argument("--gap", type=int, default=10, help="interpolate the person over at most this many scans [scans]")
    ap.add_argument("--threshold", type=float, default=0.0,
                    help="an object whose person_score reaches this is person-like (the model's decision threshold)")
    a = ap.parse_args()
    if not a.radius > 0 or a.gap < 1:
        fail("--radius must be > 0 and --gap >= 1")
    scans = read_cmu(a.log)
    docs, scores = [], {}
    try:
        f = open(a.jsonl)
    except OSError as e:
        fail("%s: %s" % (a.jsonl, e.strerror))
    with f:
        for n, line in enumerate(f, 1):
            try:
                d = json.loads(line)
                docs.append((d["scan"], d["laser"], [(o["x"], o["y"]) for o in d["objects"]]))
                scores[d["scan"]] = [o.get("person_score") for o in d["objects"]]
            except (ValueError, KeyError, TypeError) as e:
                fail("%s:%d: not a track --jsonl line (%s)" % (a.jsonl, n, e))
    if not docs:
        fail("%s: no scans" % a.jsonl)

    world_legs, place = {}, {}
    for k, (x, y, th), _ in docs:
        if not 0 <= k < len(scans):
            fail("%s: scan %d is not in %s (%d scans)" % (a.jsonl, k, a.log, len(scans)))
        pair = leg_pair(scans[k])
        if pair is None:
            continue
        c, s = math.cos(th), math.sin(th)
        w = [(c * px - s * py + x, s * px + c * py + y) for px, py in pair]
        world_legs[k] = w
        place[k] = ((w[0][0] + w[1][0]) / 2, (w[0][1] + w[1][1]) / 2)

    on = off = 0
    for k, _, objects in docs:
        if k in world_legs:
            for o in objects:
                if min(math.dist(o, l) for l in world_legs[k]) <= a.radius:
                    on += 1
                else:
                    off += 1
    labelled = sorted(place)
    person_scans = away = away_person_like = 0
    scored = any(v is not None for vs in scores.values() for v in vs)
    for k, _, objects in docs:
        p = place.get(k)
        if p is None:
            i = bisect.bisect(labelled, k)
            if 0 < i < len(labelled):
                k1, k2 = labelled[i - 1], labelled[i]
                if k2 - k1 <= a.gap and math.dist(place[k1], place[k2]) <= 1.5:
                    f = (k - k1) / (k2 - k1)
                    p = tuple(place[k1][j] + f * (place[k2][j] - place[k1][j]) for j in (0, 1))
        if p is None:
            continue
        person_scans += 1
        far = [i for i, o in enumerate(objects) if math.dist(o, p) > a.radius + 0.2]
        away += len(far)
        away_person_like += sum(1 for i in far if scores[k][i] is not None and scores[k][i] >= a.threshold)
    n = len(world_legs)
    print(json.dumps({
        "scans": len(docs),
        "labelled_scans": n,
        "on_person_per_labelled_scan": round(on / n, 3) if n else None,
        "elsewhere_per_labelled_scan": round(off / n, 3) if n else None,
        "person_scans": person_scans,
        "elsewhere_per_person_scan": round(away / person_scans, 3) if person_scans else None,
        "elsewhere_person_like_per_person_scan":
            round(away_person_like / person_scans, 3) if person_scans and scored else None,
        "objects_per_scan": round(sum(len(o) for _, _, o in docs) / len(docs), 3),
    }))


if __name__ == "__main__":
    main()
