#!/usr/bin/env python3
"""Pairs two `vdock experiment accuracy` runs frame by frame (results.csv of each) and
prints, per method and condition, detections and false detections of both runs and the
frames that changed: gained (B right, A not), lost (A right, B not), new false reports.

Usage: tools/compare_accuracy.py A/results.csv B/results.csv [--method rmga]
Frames are matched by (method, set, frame, ftu, lighting, leds, pose). Standard library only.
"""
import argparse
import csv
from collections import defaultdict


def read(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = (r["method"], r.get("set", ""), r.get("frame", ""), r["ftu"], r["lighting"],
                   r["leds"], r["pose"])
            rows[key] = r
    return rows


def state(r):
    if r is None:
        return "missing"
    if r["detected"] == "1":
        return "right"
    return "wrong" if r["reported"] == "1" else "none"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--method", default=None, help="only this method")
    ap.add_argument("--list", action="store_true", help="list every changed frame")
    o = ap.parse_args()
    A, B = read(o.a), read(o.b)
    keys = sorted(set(A) & set(B), key=lambda k: (k[0], float(k[3]), k[4], k[5], k[1], k[2], int(k[6])))
    groups = defaultdict(lambda: defaultdict(int))
    changed = []
    for k in keys:
        if o.method and k[0] != o.method:
            continue
        sa, sb = state(A[k]), state(B[k])
        g = groups[(k[0], k[3], k[4], k[5])]
        g["frames"] += 1
        g["a_right"] += sa == "right"
        g["b_right"] += sb == "right"
        g["a_wrong"] += sa == "wrong"
        g["b_wrong"] += sb == "wrong"
        if sa != sb:
            changed.append((k, sa, sb, A[k], B[k]))
    print(f"{'method':8} {'ftu':>4} {'light':6} {'leds':4} {'n':>4}  right A->B   wrong A->B")
    tot = defaultdict(int)
    for (m, ftu, light, leds), g in groups.items():
        print(f"{m:8} {ftu:>4} {light:6} {leds:4} {g['frames']:4}  {g['a_right']:4} -> {g['b_right']:<4}  "
              f"{g['a_wrong']:3} -> {g['b_wrong']}")
        for k2 in ("frames", "a_right", "b_right", "a_wrong", "b_wrong"):
            tot[(m, k2)] += g[k2]
    for m in sorted({k[0] for k in tot}):
        print(f"{m:8} all: {tot[(m, 'frames')]} frames, right {tot[(m, 'a_right')]} -> {tot[(m, 'b_right')]}, "
              f"wrong {tot[(m, 'a_wrong')]} -> {tot[(m, 'b_wrong')]}")
    if o.list:
        for k, sa, sb, ra, rb in changed:
            print(f"{k[0]} {k[1]}/{k[2]} pose {k[6]} {k[3]} FTU {k[4]} LEDs {k[5]}: {sa} -> {sb} "
                  f"({float(ra['position_error_mm']):.1f} -> {float(rb['position_error_mm']):.1f} mm) "
                  f"{rb.get('reason', '')}")


if __name__ == "__main__":
    main()
