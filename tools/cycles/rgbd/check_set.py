#!/usr/bin/python3
"""Checks an RGB-D connector set's depth against its truth (no Blender; numpy + PIL).

  /usr/bin/python3 tools/cycles/rgbd/check_set.py DIR [--overlay OUT_DIR]

Per view: (1) the rim check: points of the connector's front face (the annulus between
bore and outside, away from the slots) projected with the truth pose and camera.yaml;
the depth image there must equal their camera-frame Z (median difference, fraction
within 3 sigma + 1 mm); (2) the tank check: every pixel's depth against the tank
plane z = protrusion_mm of the connector frame, intersected along the pixel's ray, in
the image's centre and its four corner regions (a radial-distance Z pass instead of the
planar one shows as a difference growing toward the corners, ~+16 % in the corner regions). With
--overlay, writes the colour image with the projected rim, bore and slots drawn.
"""

import json
import math
import os
import re
import sys

import numpy as np
from PIL import Image, ImageDraw


def read_camera(path):
    text = open(path).read()
    w = int(re.search(r"^image_width:\s*(\d+)", text, re.M).group(1))
    h = int(re.search(r"^image_height:\s*(\d+)", text, re.M).group(1))
    k = [float(x) for x in re.search(r"^K:.*?data:\s*\[([^\]]*)\]", text, re.M | re.S)
         .group(1).replace("\n", " ").split(",")]
    return w, h, k[0], k[4], k[2], k[5]


def rotation(q):
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def main():
    d = sys.argv[1]
    overlay = sys.argv[sys.argv.index("--overlay") + 1] if "--overlay" in sys.argv else None
    if overlay:
        os.makedirs(overlay, exist_ok=True)
    W, H, fx, fy, cx, cy = read_camera(os.path.join(d, "camera.yaml"))
    m = json.load(open(os.path.join(d, "connector.json")))
    R_out, r_in = 0.5 * m["outer_diameter"], 0.5 * m["bore_diameter"]
    truth = json.load(open(os.path.join(d, "truth.json")))
    worst = 0.0
    for vid, v in sorted(truth.items()):
        R = rotation(v["T_camera_connector"]["quaternion_wxyz"])
        t = np.array(v["T_camera_connector"]["position_mm"])
        depth = np.array(Image.open(os.path.join(d, v["depth"]))).astype(np.float64)
        # (1) rim points, away from the slots and the two edges
        pts = []
        half_gap = math.degrees(math.atan2(0.5 * m["slot_width"] + 1.5, r_in)) + 2
        for a in np.arange(0, 360, 2.0):
            if any(abs((a - s + 180) % 360 - 180) < half_gap for s in m["slot_angles_deg"]):
                continue
            for rr in np.linspace(r_in + 2.0, R_out - 2.0, 4):
                pts.append([rr * math.cos(math.radians(a)), rr * math.sin(math.radians(a)), 0])
        P = (R @ np.array(pts).T).T + t
        u = np.round(fx * P[:, 0] / P[:, 2] + cx).astype(int)
        vv = np.round(fy * P[:, 1] / P[:, 2] + cy).astype(int)
        ok = (u >= 0) & (u < W) & (vv >= 0) & (vv < H)
        meas = depth[vv[ok], u[ok]]
        has = meas > 0
        diff = meas[has] - P[ok, 2][has]
        sigma = P[:, 2].mean() ** 2 * 0.08 / (383.0 * 50.0)
        rim_med = float(np.median(diff)) if has.any() else float("nan")
        rim_ok = float(np.mean(np.abs(diff) <= 3 * sigma + 1.0)) if has.any() else 0.0
        # (2) tank plane
        n = R[:, 2]
        dist = n @ t + v["conditions"]["protrusion_mm"]
        uu, vg = np.meshgrid(np.arange(W), np.arange(H))
        ray_dot = n[0] * (uu - cx) / fx + n[1] * (vg - cy) / fy + n[2]
        zplane = dist / ray_dot
        dd = depth - zplane
        valid = (depth > 0) & (np.abs(dd) < 25)

        def region(sl):
            sel = valid[sl]
            return float(np.median(dd[sl][sel])) if sel.sum() > 50 else float("nan")

        cs = region((slice(H // 2 - 40, H // 2 + 40), slice(W // 2 - 40, W // 2 + 40)))
        corners = [region((slice(a, a + 60), slice(b, b + 60)))
                   for a in (0, H - 60) for b in (0, W - 60)]
        tank_frac = float(np.mean(np.abs(dd[depth > 0]) < 3 * sigma + 1.5))
        print("%s z=%.0f rim: %d px with depth, median diff %+.2f mm, %.0f%% within 3sigma+1; "
              "tank: centre %+.2f mm, corners %s mm, %.0f%% of valid px on the plane" %
              (vid, t[2], has.sum(), rim_med, 100 * rim_ok, cs,
               " ".join("%+.2f" % c for c in corners), 100 * tank_frac))
        if not math.isnan(rim_med):
            worst = max(worst, abs(rim_med))
        if overlay:
            img = Image.open(os.path.join(d, v["color"])).convert("RGB")
            dr = ImageDraw.Draw(img)
            for rad, col in ((R_out, (0, 255, 0)), (r_in, (255, 0, 255))):
                ring = [(R @ np.array([rad * math.cos(a), rad * math.sin(a), 0])) + t
                        for a in np.linspace(0, 2 * math.pi, 120)]
                dr.line([(fx * p[0] / p[2] + cx, fy * p[1] / p[2] + cy) for p in ring], fill=col)
            for s in m["slot_angles_deg"]:
                a = math.radians(s)
                seg = [(R @ np.array([rad * math.cos(a), rad * math.sin(a), 0])) + t
                       for rad in (r_in, R_out)]
                dr.line([(fx * p[0] / p[2] + cx, fy * p[1] / p[2] + cy) for p in seg],
                        fill=(255, 255, 0))
            img.save(os.path.join(overlay, vid + "_overlay.png"))
    print("largest |median rim depth - truth Z|: %.2f mm" % worst)


if __name__ == "__main__":
    main()
