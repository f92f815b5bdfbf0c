"""The conditions of each view of an RGB-D connector set, drawn from a seed.

Pure Python (no Blender): `plan_view(set_seed, index, model, camera)` returns a dict of
everything that varies per view (pose, materials, lights, sensor settings). The same
(set_seed, index) always gives the same dict, whatever the other views are, so a set
can be rendered in any order and resumed.

Pose (OpenCV camera frame: x right, y down, z forward; connector frame of
src/target/connector_model.h: origin at the centre of the front face, z along the axis
into the tank, x toward the first slot):
  T_camera_connector = [Rx(rx) Ry(ry) Rz(slot_yaw) | (dx, dy, NOMINAL_Z + dz)]
The nominal pose is seed 003's origin: the connector face-parallel at the image centre,
NOMINAL_Z = 400 mm ahead (the stand-off of vdock's seed-range trials). The seed's range
is +-100 mm on each of dx, dy, dz and +-5 deg of tilt (rx, ry); the slot yaw is free
(the camera's roll relative to the slots is not part of the seed's range). A view is
`in_seed_range` when all of |dx|, |dy|, |dz| <= 100 mm and |rx|, |ry| <= 5 deg.
Views with index % 3 == 2 are drawn outside that range: distance 250-600 mm, tilts to
+-20 deg, at least one of them beyond the seed's range. Every view keeps the whole rim
(plus a margin) inside the image.
"""

import math
import random

NOMINAL_Z_MM = 400.0
SEED_RANGE_MM = 100.0
SEED_RANGE_TILT_DEG = 5.0
OUTSIDE_Z_MM = (250.0, 600.0)
OUTSIDE_TILT_DEG = 20.0
RIM_MARGIN_PX = 12.0

RIM_FINISHES = ["brushed", "polished", "painted", "anodised", "worn"]
BORE_KINDS = ["dark", "lit", "reflective"]
PAINT_COLOURS = {
    "red": (0.55, 0.03, 0.02),
    "yellow": (0.75, 0.52, 0.02),
    "blue": (0.02, 0.10, 0.45),
    "green": (0.03, 0.30, 0.06),
    "orange": (0.80, 0.20, 0.01),
    "white": (0.80, 0.80, 0.78),
    "black": (0.02, 0.02, 0.02),
    "grey": (0.25, 0.26, 0.27),
}
METALS = {
    "steel": (0.56, 0.57, 0.58),
    "aluminium": (0.91, 0.92, 0.92),
    "brass": (0.91, 0.78, 0.42),
    "chrome": (0.55, 0.56, 0.55),
}
ANODISED = {
    "black": (0.025, 0.025, 0.03),
    "dark_blue": (0.02, 0.04, 0.10),
    "dark_red": (0.10, 0.02, 0.02),
    "titanium": (0.09, 0.08, 0.07),
}
TANK_PATTERNS = ["plain", "mottled", "brushed", "panels", "rusty", "dirty"]


def _rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def _rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def _rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def quaternion_wxyz(R):
    """Unit quaternion (w >= 0) of a rotation matrix (Shepperd's method)."""
    t = R[0][0] + R[1][1] + R[2][2]
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [0.25 * s, (R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s]
    elif R[0][0] > R[1][1] and R[0][0] > R[2][2]:
        s = math.sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]) * 2
        q = [(R[2][1] - R[1][2]) / s, 0.25 * s, (R[0][1] + R[1][0]) / s, (R[0][2] + R[2][0]) / s]
    elif R[1][1] > R[2][2]:
        s = math.sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]) * 2
        q = [(R[0][2] - R[2][0]) / s, (R[0][1] + R[1][0]) / s, 0.25 * s, (R[1][2] + R[2][1]) / s]
    else:
        s = math.sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]) * 2
        q = [(R[1][0] - R[0][1]) / s, (R[0][2] + R[2][0]) / s, (R[1][2] + R[2][1]) / s, 0.25 * s]
    if q[0] < 0:
        q = [-x for x in q]
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def rim_in_view(R, t, model, camera, margin_px):
    """True when 72 points of the rim's outer edge project inside the image with margin."""
    r = 0.5 * model["outer_diameter"]
    for k in range(72):
        a = 2 * math.pi * k / 72
        p = matvec(R, [r * math.cos(a), r * math.sin(a), 0.0])
        x, y, z = p[0] + t[0], p[1] + t[1], p[2] + t[2]
        if z <= 50:
            return False
        u = camera["fx"] * x / z + camera["cx"]
        v = camera["fy"] * y / z + camera["cy"]
        if not (margin_px <= u <= camera["width"] - 1 - margin_px and
                margin_px <= v <= camera["height"] - 1 - margin_px):
            return False
    return True


def in_seed_range(dx, dy, dz, rx_deg, ry_deg):
    return (max(abs(dx), abs(dy), abs(dz)) <= SEED_RANGE_MM and
            max(abs(rx_deg), abs(ry_deg)) <= SEED_RANGE_TILT_DEG)


def _draw_pose(rng, outside, model, camera):
    for _ in range(10000):
        if outside:
            z = rng.uniform(*OUTSIDE_Z_MM)
            dz = z - NOMINAL_Z_MM
            dx = rng.uniform(-SEED_RANGE_MM, SEED_RANGE_MM)
            dy = rng.uniform(-SEED_RANGE_MM, SEED_RANGE_MM)
            rx = rng.uniform(-OUTSIDE_TILT_DEG, OUTSIDE_TILT_DEG)
            ry = rng.uniform(-OUTSIDE_TILT_DEG, OUTSIDE_TILT_DEG)
            if in_seed_range(dx, dy, dz, rx, ry):
                continue
        else:
            dx, dy, dz = (rng.uniform(-SEED_RANGE_MM, SEED_RANGE_MM) for _ in range(3))
            rx = rng.uniform(-SEED_RANGE_TILT_DEG, SEED_RANGE_TILT_DEG)
            ry = rng.uniform(-SEED_RANGE_TILT_DEG, SEED_RANGE_TILT_DEG)
        yaw = rng.uniform(-180.0, 180.0)
        R = matmul(matmul(_rot_x(math.radians(rx)), _rot_y(math.radians(ry))), _rot_z(math.radians(yaw)))
        t = [dx, dy, NOMINAL_Z_MM + dz]
        if rim_in_view(R, t, model, camera, RIM_MARGIN_PX):
            return dx, dy, dz, rx, ry, yaw, R, t
    raise RuntimeError("no pose with the rim in view")


def _colour_jitter(rng, rgb, amount=0.15):
    return [min(1.0, max(0.0, c * rng.uniform(1 - amount, 1 + amount))) for c in rgb]


def _rim_material(rng):
    finish = rng.choice(RIM_FINISHES)
    m = {"finish": finish}
    if finish == "brushed":
        name = rng.choice(["steel", "aluminium", "brass"])
        m.update(name=name, colour=_colour_jitter(rng, METALS[name], 0.05), metallic=1.0,
                 roughness=rng.uniform(0.22, 0.42), anisotropy=rng.uniform(0.5, 0.85), ir=0.45)
    elif finish == "polished":
        name = rng.choice(["steel", "aluminium", "chrome"])
        m.update(name=name, colour=_colour_jitter(rng, METALS[name], 0.03), metallic=1.0,
                 roughness=rng.uniform(0.03, 0.12), anisotropy=0.0, ir=0.12)
    elif finish == "painted":
        name = rng.choice(list(PAINT_COLOURS))
        m.update(name=name, colour=_colour_jitter(rng, PAINT_COLOURS[name]), metallic=0.0,
                 roughness=rng.uniform(0.25, 0.6), anisotropy=0.0, clearcoat=rng.uniform(0.0, 0.6))
        m["ir"] = 0.25 + 0.75 * sum(m["colour"]) / 3
    elif finish == "anodised":
        name = rng.choice(list(ANODISED))
        m.update(name=name, colour=_colour_jitter(rng, ANODISED[name], 0.1), metallic=0.7,
                 roughness=rng.uniform(0.3, 0.55), anisotropy=0.0, ir=0.10)
    else:  # worn: paint chipped to the metal under it
        name = rng.choice(list(PAINT_COLOURS))
        metal = rng.choice(["steel", "aluminium"])
        m.update(name=name + "_over_" + metal, colour=_colour_jitter(rng, PAINT_COLOURS[name]),
                 metal_colour=METALS[metal], metallic=0.0, roughness=rng.uniform(0.35, 0.7),
                 anisotropy=0.0, wear=rng.uniform(0.25, 0.6), wear_scale=rng.uniform(0.02, 0.08),
                 ir=0.4, seed=rng.uniform(0, 100))
    return m


def _bore_material(rng, rim):
    kind = rng.choice(BORE_KINDS)
    if kind == "dark":
        b = dict(kind=kind, colour=[rng.uniform(0.01, 0.05)] * 3, metallic=0.0,
                 roughness=rng.uniform(0.5, 0.9), ir=0.05)
    elif kind == "lit":  # a light interior (bare light metal or light paint), lit from inside
        b = dict(kind=kind, colour=[rng.uniform(0.5, 0.85)] * 3, metallic=rng.choice([0.0, 1.0]),
                 roughness=rng.uniform(0.3, 0.6), ir=0.6,
                 inner_light_w=rng.uniform(0.02, 0.15))
    else:  # reflective: polished metal
        b = dict(kind=kind, colour=_colour_jitter(rng, METALS["chrome"], 0.05), metallic=1.0,
                 roughness=rng.uniform(0.02, 0.1), ir=0.1)
    b["floor_colour"] = [rng.uniform(0.02, 0.6)] * 3
    b["floor_metallic"] = rng.choice([0.0, 1.0])
    return b


def _tank_material(rng):
    name = rng.choice(list(PAINT_COLOURS) + ["olive", "teal", "cream", "purple", "silver"])
    extra = {"olive": (0.15, 0.16, 0.05), "teal": (0.02, 0.25, 0.25), "cream": (0.7, 0.62, 0.45),
             "purple": (0.18, 0.04, 0.25), "silver": (0.6, 0.6, 0.62)}
    base = PAINT_COLOURS.get(name) or extra[name]
    t = dict(name=name, colour=_colour_jitter(rng, base, 0.25), pattern=rng.choice(TANK_PATTERNS),
             roughness=rng.uniform(0.2, 0.75), metallic=1.0 if name == "silver" else 0.0,
             texture_scale=rng.uniform(5, 60), seed=rng.uniform(0, 1000),
             scratches=rng.uniform(0.0, 1.0) < 0.6, scratch_scale=rng.uniform(2, 10),
             bump=rng.uniform(0.0, 0.4))
    t["colour2"] = _colour_jitter(rng, [c * rng.uniform(0.4, 1.6) for c in t["colour"]], 0.2)
    t["ir"] = 0.2 + 0.8 * sum(t["colour"]) / 3
    decals = []
    for _ in range(rng.randint(0, 4)):
        decals.append(dict(
            centre_mm=[rng.uniform(-250, 250), rng.uniform(-200, 200)],
            size_mm=[rng.uniform(20, 160), rng.uniform(10, 80)],
            angle_deg=rng.uniform(-30, 30),
            colour=rng.choice([list(c) for c in PAINT_COLOURS.values()]),
            stripes=rng.uniform(0, 1) < 0.4,
            colour2=rng.choice([list(c) for c in PAINT_COLOURS.values()]),
            stripe_scale=rng.uniform(0.05, 0.3)))
    t["decals"] = decals
    return t


def _lights(rng):
    lights = []
    for i in range(rng.choice([1, 1, 2, 2, 3])):
        kind = rng.choice(["area", "area", "point", "spot"])
        # Direction on the camera side of the tank: elevation from the connector axis 10-80 deg,
        # any azimuth ("from any side").
        elev = rng.uniform(10, 80) if i == 0 else rng.uniform(0, 85)
        azim = rng.uniform(-180, 180)
        dist = rng.uniform(300, 2000)
        size = rng.choice([rng.uniform(2, 15), rng.uniform(50, 600)])  # hard or soft, mm
        lights.append(dict(kind=kind, elevation_deg=elev, azimuth_deg=azim, distance_mm=dist,
                           size_mm=size, power_rel=rng.uniform(0.3, 1.0) if i else 1.0,
                           temperature_k=rng.uniform(2800, 7500)))
    if rng.uniform(0, 1) < 0.3:  # a lamp on the arm beside the camera
        lights.append(dict(kind="camera_lamp", offset_mm=[rng.uniform(-80, 80), rng.uniform(-80, 80), 0],
                           size_mm=rng.uniform(5, 40), power_rel=rng.uniform(0.2, 0.8),
                           temperature_k=rng.uniform(4000, 6500)))
    return lights


def _tool(rng):
    """A nozzle or gripper of the end effector, partly in view near an image edge."""
    if rng.uniform(0, 1) > 0.6:
        return None
    side = rng.choice(["bottom", "top", "left", "right"])
    return dict(kind=rng.choice(["nozzle", "gripper"]), side=side,
                offset_mm=rng.uniform(55, 95), length_mm=rng.uniform(80, 160),
                radius_mm=rng.uniform(10, 22), along_mm=rng.uniform(-40, 40),
                finish=rng.choice(["black_plastic", "steel", "orange_plastic", "aluminium"]))


def plan_view(set_seed, index, model, camera):
    rng = random.Random(set_seed * 1_000_003 + index)
    outside = index % 3 == 2
    dx, dy, dz, rx, ry, yaw, R, t = _draw_pose(rng, outside, model, camera)
    H = model["height"]
    view = {
        "id": "v%04d" % index,
        "index": index,
        "pose": {"dx_mm": dx, "dy_mm": dy, "dz_mm": dz, "rx_deg": rx, "ry_deg": ry,
                 "slot_yaw_deg": yaw, "R": R, "t_mm": t},
        "in_seed_range": in_seed_range(dx, dy, dz, rx, ry),
        "protrusion_mm": rng.uniform(0.2 * H, 0.6 * H),  # the tank face at z = protrusion
        "bore_floor_mm": rng.uniform(1.5 * model["slot_depth"], 0.8 * H),
        "rim": _rim_material(rng),
        "tank": _tank_material(rng),
        "lights": _lights(rng),
        "ambient": rng.uniform(0.0, 0.25),
        "ambient_colour": _colour_jitter(rng, [0.8, 0.85, 1.0], 0.15),
        "tool": _tool(rng),
        "sensor": {
            "exposure_ev": rng.uniform(-1.0, 0.8),
            "wb_gain": [rng.uniform(0.85, 1.15), 1.0, rng.uniform(0.85, 1.15)],
            "read_noise": rng.uniform(0.002, 0.006),
            "full_well": rng.uniform(2000, 8000),
            "gamma": rng.uniform(2.0, 2.4),
            "jpeg_quality": rng.randint(60, 85),
            "noise_seed": rng.randrange(2 ** 31),
        },
    }
    view["bore"] = _bore_material(rng, view["rim"])
    return view
