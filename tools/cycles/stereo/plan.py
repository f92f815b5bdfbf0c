#!/usr/bin/env python3
"""Draws a path-traced stereo validation set's frames: rig, marker layout, water,
light, LED currents and the marker's pose per frame, from a seed.

Writes into OUT (one subset = one rig + one marker layout):
  stereo.yaml   the rig (OpenCV FileStorage, x_right = R x_left + T, T in mm)
  marker.json   the marker layout (vdock's marker model file, no hue windows)
  plan.json     every frame's conditions and true pose (read by render_pair.py)

Usage: python3 plan.py --subset {a,b,c} --frames N --seed S --out DIR
Standard library only. The same arguments give the same files.
"""
import argparse
import json
import math
import os
import random

# Rigs: image size, both cameras' intrinsics and OpenCV distortion (k1 k2 p1 p2 k3),
# baseline along the left camera's x, toe-in (deg, the right camera turned toward the
# left one about its y axis) and a small vertical / depth offset of the right camera.
RIGS = {
    "a": dict(size=(640, 480),
              K1=(690.0, 692.0, 318.5, 243.2), D1=(-0.08, 0.05, 0.0005, -0.0004, 0.0),
              K2=(688.0, 689.5, 325.1, 238.7), D2=(-0.075, 0.045, -0.0003, 0.0006, 0.0),
              baseline_mm=120.0, toe_in_deg=1.0, offset_mm=(0.4, 0.8)),
    "b": dict(size=(800, 600),
              K1=(561.0, 560.2, 412.3, 287.6), D1=(-0.27, 0.085, 0.001, -0.0008, -0.012),
              K2=(558.4, 557.9, 391.0, 309.4), D2=(-0.265, 0.08, -0.0006, 0.0011, -0.011),
              baseline_mm=60.0, toe_in_deg=2.5, offset_mm=(-0.6, 0.3)),
    "c": dict(size=(752, 480),
              K1=(820.0, 818.1, 370.2, 251.9), D1=(-0.15, 0.12, 0.0002, 0.0001, -0.02),
              K2=(823.5, 821.6, 381.7, 229.4), D2=(-0.145, 0.11, -0.0004, 0.0003, -0.018),
              baseline_mm=150.0, toe_in_deg=3.0, offset_mm=(1.2, -1.5)),
}

# Marker layouts in the marker frame (x right, y down, z into the box; the box face
# toward the camera at z = 0): sphere colour, centre (mm) and radius (mm), and the box.
LAYOUTS = {
    "a": dict(name="tri120",
              spheres=[("red", (-60, 25, -22), 22), ("green", (60, 25, -22), 22),
                       ("blue", (0, -105, 28), 22)],
              box=dict(size=(150, 150, 90), center=(0, 0, 45))),
    "b": dict(name="compact-flat",
              spheres=[("green", (-40, 10, -15), 15), ("red", (40, 10, -15), 15),
                       ("blue", (0, -55, -15), 15)],
              box=dict(size=(110, 70, 60), center=(0, 0, 30))),
    "c": dict(name="wide-deep",
              spheres=[("blue", (-80, 30, -25), 25), ("red", (80, 30, -25), 25),
                       ("green", (0, -110, 40), 25)],
              box=dict(size=(200, 150, 100), center=(0, 0, 50))),
}

FTU_LEVELS = [0, 10, 20, 30, 40, 50]
# Per turbidity level and 12 frames: (lighting, leds) counts.
CONDITION_MIX = [("day", "on", 4), ("night", "on", 4), ("day", "off", 3), ("night", "off", 1)]


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def quat_wxyz(r):
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    t = r[0][0] + r[1][1] + r[2][2]
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        return [0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s]
    if r[0][0] > r[1][1] and r[0][0] > r[2][2]:
        s = math.sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2
        return [(r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s]
    if r[1][1] > r[2][2]:
        s = math.sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2
        return [(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s]
    s = math.sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2
    return [(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s]


def rig_extrinsics(rig):
    """R, T of x_right = R x_left + T (T in mm) and the right camera's axes in the left frame."""
    R_left_right = rot_y(math.radians(-rig["toe_in_deg"]))  # right camera's z turned toward -x
    C_right = [rig["baseline_mm"], rig["offset_mm"][0], rig["offset_mm"][1]]
    R = transpose(R_left_right)
    T = [-v for v in matvec(R, C_right)]
    return R, T, R_left_right, C_right


def opencv_matrix(name, rows, cols, data):
    vals = ", ".join(repr(float(v)) for v in data)
    return f"{name}: !!opencv-matrix\n   rows: {rows}\n   cols: {cols}\n   dt: d\n   data: [ {vals} ]\n"


def write_stereo_yaml(path, rig):
    R, T, _, _ = rig_extrinsics(rig)
    w, h = rig["size"]
    out = "%YAML:1.0\n---\n" + f"image_width: {w}\nimage_height: {h}\n"
    for k, d in (("1", rig["K1"]), ("2", rig["K2"])):
        fx, fy, cx, cy = d
        out += opencv_matrix("K" + k, 3, 3, [fx, 0, cx, 0, fy, cy, 0, 0, 1])
        out += opencv_matrix("D" + k, 1, 5, rig["D" + k])
    out += opencv_matrix("R", 3, 3, [v for row in R for v in row])
    out += opencv_matrix("T", 3, 1, T)
    with open(path, "w") as f:
        f.write(out)


def write_marker_json(path, layout):
    m = {"units": "mm", "name": layout["name"],
         "spheres": [{"color": c, "center": list(p), "radius": r} for c, p, r in layout["spheres"]],
         "box": {"size": list(layout["box"]["size"]), "center": list(layout["box"]["center"])}}
    with open(path, "w") as f:
        json.dump(m, f, indent=2)
        f.write("\n")


def draw_pose(rng, rig, edge):
    """T_left_marker: distance 350-1000 mm, the marker origin anywhere in the left view
    (near its border when `edge`), yaw and pitch +-30 deg, roll +-15 deg."""
    w, h = rig["size"]
    fx, fy, cx, cy = rig["K1"]
    d = rng.uniform(350.0, 1000.0)
    if edge:  # toward one border: spheres cut or missing from one view
        side = rng.choice(["l", "r", "t", "b"])
        u = {"l": rng.uniform(-0.05, 0.12) * w, "r": rng.uniform(0.88, 1.05) * w}.get(side, rng.uniform(0.2, 0.8) * w)
        v = {"t": rng.uniform(-0.05, 0.12) * h, "b": rng.uniform(0.88, 1.05) * h}.get(side, rng.uniform(0.2, 0.8) * h)
    else:
        u = rng.uniform(0.2, 0.8) * w
        v = rng.uniform(0.2, 0.8) * h
    ray = [(u - cx) / fx, (v - cy) / fy, 1.0]
    n = math.sqrt(sum(x * x for x in ray))
    t = [d * x / n for x in ray]
    yaw = math.radians(rng.uniform(-30, 30))
    pitch = math.radians(rng.uniform(-30, 30))
    roll = math.radians(rng.uniform(-15, 15))
    r = matmul(rot_z(roll), matmul(rot_y(yaw), rot_x(pitch)))
    return t, r, dict(yaw_deg=math.degrees(yaw), pitch_deg=math.degrees(pitch), roll_deg=math.degrees(roll))


def draw_frames(rng, rig, n_frames):
    conditions = []
    per_level = []
    for light, leds, k in CONDITION_MIX:
        per_level += [(light, leds)] * k
    while len(conditions) < n_frames:
        for ftu in FTU_LEVELS:
            for light, leds in per_level:
                conditions.append((ftu, light, leds))
    conditions = conditions[:n_frames]
    rng.shuffle(conditions)  # a partial render still covers every condition
    frames = []
    for i, (ftu, light, leds) in enumerate(conditions):
        t, r, ypr = draw_pose(rng, rig, edge=rng.random() < 0.15)
        if light == "day":
            lux = rng.uniform(700, 1600)
            lamp = False
        else:
            lux = rng.uniform(0, 100)
            lamp = rng.random() < 0.5
        if leds == "on":
            if light == "day":
                cur = {c: rng.uniform(10, 16) for c in ("red", "green", "blue")}
            else:
                cur = {c: rng.uniform(2, 12) for c in ("red", "green", "blue")}
        else:
            cur = {c: 0.0 for c in ("red", "green", "blue")}
        frames.append({
            "id": f"{i:04d}",
            "ftu": ftu,
            "lighting": light,
            "lux": round(lux, 1),
            "leds": leds,
            "led_current_ma": {k: round(v, 2) for k, v in cur.items()},
            "lamp": lamp,
            "lamp_w": round(rng.uniform(15, 40), 1) if lamp else 0.0,
            "T_left_marker": {"position_mm": [round(x, 4) for x in t], "quaternion_wxyz": [round(q, 8) for q in quat_wxyz(r)]},
            "ypr_deg": {k: round(v, 3) for k, v in ypr.items()},
            "distance_mm": round(math.sqrt(sum(x * x for x in t)), 2),
            "water": {  # variation of the water itself (render_pair.py's water model)
                "cdom_440_per_m": round(rng.uniform(0.0, 0.3), 3),
                "mud_g": round(rng.uniform(0.86, 0.94), 3),
            },
            "scene_seed": rng.randrange(1 << 30),
        })
    return frames


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--subset", choices=sorted(RIGS), required=True, help="rig and marker layout")
    ap.add_argument("--frames", type=int, default=72)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--samples", type=int, default=48, help="Cycles samples per pixel")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rng = random.Random(f"{a.subset}-{a.seed}")
    rig, layout = RIGS[a.subset], LAYOUTS[a.subset]
    os.makedirs(a.out, exist_ok=True)
    write_stereo_yaml(os.path.join(a.out, "stereo.yaml"), rig)
    write_marker_json(os.path.join(a.out, "marker.json"), layout)
    R, T, R_left_right, C_right = rig_extrinsics(rig)
    plan = {"subset": a.subset, "seed": a.seed, "samples": a.samples,
            "rig": dict(rig, R_left_right=R_left_right, C_right_mm=C_right),
            "layout": layout, "frames": draw_frames(rng, rig, a.frames)}
    with open(os.path.join(a.out, "plan.json"), "w") as f:
        json.dump(plan, f, indent=1)
        f.write("\n")
    print(f"plan: {len(plan['frames'])} frames -> {a.out}")


if __name__ == "__main__":
    main()
