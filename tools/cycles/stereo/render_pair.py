"""Path-traces the stereo pairs of a plan (plan.py) with Blender's Cycles, then applies
a camera model of its own (lens distortion, vignetting, optical blur, auto exposure,
grey-world white balance, shot and read noise, sRGB gamma, JPEG).

Run inside Blender (Debian's blender 3.4, CPU):
  blender -b -t THREADS -P render_pair.py -- --set DIR [--first I] [--count N]
DIR holds plan.json, stereo.yaml and marker.json from plan.py. Frames whose two
JPEGs exist are skipped (resumable); truth.json is rewritten after every frame and
lists the frames rendered so far. Needs numpy and PIL (python3-numpy, python3-pil).

The scene (metres in Blender, mm in the files): a tiled pool 4 x 4 x 1.8 m filled
with a homogeneous water volume (absorption per channel, Henyey-Greenstein
scattering per channel); the marker's spheres as diffusing shells that emit by their
LED current; its box on a pole to the floor; daylight as sun + sky through the water
surface, or dim sky and (half of the night frames) the vehicle's lamp; sometimes a
coloured distractor ball. The water model (README.md): pure water (Pope & Fry
1997, band averages) plus mud with scattering 0.12 /m per FTU at 550 nm,
(550/lambda)^0.5, and non-algal absorption 0.012 /m per FTU at 440 nm, exp(-0.0115
(lambda - 440)); anisotropy g per frame (plan), CDOM absorption per frame.
"""
import json
import math
import os
import sys

import bpy
import numpy as np
from PIL import Image

# Effective wavelengths of the camera's R, G, B channels (nm).
CHANNEL_NM = np.array([610.0, 540.0, 465.0])
PURE_WATER_ABS_PER_M = np.array([0.30, 0.055, 0.015])
PURE_WATER_SCAT_PER_M = np.array([0.0009, 0.0017, 0.0035])
MUD_SCAT_PER_M_PER_FTU_550 = 0.12
MUD_ABS_PER_M_PER_FTU_440 = 0.012
CDOM_SLOPE_PER_NM = 0.017

# LED emission (linear RGB of the LED through its diffuser) and the balloons' tint.
LED_RGB = {"red": (1.0, 0.035, 0.01), "green": (0.04, 1.0, 0.22), "blue": (0.03, 0.12, 1.0),
           "yellow": (1.0, 0.75, 0.02), "cyan": (0.02, 0.9, 1.0), "magenta": (1.0, 0.03, 0.9)}
TINT_RGB = {"red": (0.55, 0.05, 0.04), "green": (0.06, 0.45, 0.08), "blue": (0.04, 0.08, 0.5),
            "yellow": (0.6, 0.5, 0.03), "cyan": (0.03, 0.45, 0.5), "magenta": (0.5, 0.04, 0.45)}
# Radiance of a diffuser at 16 mA relative to a white wall under 1000 lx of daylight
# (the LEDs of the seeds outshine the daylit pool and saturate by day).
LED_RADIANCE_16MA = 4.0
LED_CURRENT_EXPONENT = 0.9  # output ~ current^0.9 (droop)
DAYLIGHT_PER_KLX = 3.0      # sun irradiance (Blender W/m^2) per 1000 lx
SKY_FRACTION = 0.35         # the sky's share of the daylight irradiance in clear water


def SUN_BEAM_KEPT(ftu):
    """Fraction of the sun's beam that reaches the marker's depth undiffused."""
    return math.exp(-MUD_SCAT_PER_M_PER_FTU_550 * ftu * 0.8)

# Camera model.
AE_TARGET_MEAN = 0.20       # auto exposure aims the mean linear luminance here
AE_MAX_EXPOSURE = 6.0       # longest shutter x highest gain, relative units
AE_BASE_EXPOSURE = 1.0      # above this the camera adds analog gain (more noise)
FULL_WELL_E = 9000.0        # electrons at full scale and base gain
READ_NOISE_E = 6.0
VIGNETTING = 0.22           # relative fall-off at the image corner
BLUR_SIGMA_PX = 0.6


def args():
    a = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    o = {"set": None, "first": 0, "count": 1 << 30}
    i = 0
    while i < len(a):
        k = a[i].lstrip("-")
        o[k] = a[i + 1] if k == "set" else int(a[i + 1])
        i += 2
    if not o["set"]:
        raise SystemExit("render_pair.py: --set DIR is required")
    return o


# ---------------------------------------------------------------- geometry helpers

def quat_to_matrix(q):
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def iso(R, t):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def rot_xyz(rx, ry, rz):
    cx, sx, cy, sy, cz, sz = math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry), math.cos(rz), math.sin(rz)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


# OpenCV camera axes (x right, y down, z forward) -> Blender camera axes (x right, y up, -z forward).
CV_TO_BLENDER_CAM = np.diag([1.0, -1.0, -1.0, 1.0])


def to_blender_matrix(T):
    import mathutils
    return mathutils.Matrix([list(r) for r in T])


# ---------------------------------------------------------------- scene

def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def material(name):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    return m, m.node_tree.nodes, m.node_tree.links


def principled(name, color, roughness=0.5, specular=0.5, metallic=0.0, emission=None, strength=0.0):
    m, nodes, _ = material(name)
    b = nodes["Principled BSDF"]
    b.inputs["Base Color"].default_value = (*color, 1.0)
    b.inputs["Roughness"].default_value = roughness
    b.inputs["Specular"].default_value = specular
    b.inputs["Metallic"].default_value = metallic
    if emission is not None and strength > 0:
        b.inputs["Emission"].default_value = (*emission, 1.0)
        b.inputs["Emission Strength"].default_value = strength
    return m


def tiles_material(name, rng, base):
    m, nodes, links = material(name)
    b = nodes["Principled BSDF"]
    tex = nodes.new("ShaderNodeTexBrick")
    tex.offset = 0.0 if rng.random() < 0.6 else 0.5
    tex.inputs["Color1"].default_value = (*base, 1)
    tex.inputs["Color2"].default_value = (*(c * rng.uniform(0.8, 0.95) for c in base), 1)
    tex.inputs["Mortar"].default_value = (0.35, 0.36, 0.34, 1)
    tex.inputs["Scale"].default_value = rng.uniform(8, 20)
    tex.inputs["Mortar Size"].default_value = 0.015
    tex.inputs["Brick Width"].default_value = 0.5
    tex.inputs["Row Height"].default_value = 0.5
    coord = nodes.new("ShaderNodeTexCoord")
    noise = nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = rng.uniform(2, 6)
    mix = nodes.new("ShaderNodeMixRGB")
    mix.blend_type = "MULTIPLY"
    mix.inputs["Fac"].default_value = rng.uniform(0.1, 0.35)  # algae and dirt
    links.new(coord.outputs["Object"], tex.inputs["Vector"])
    links.new(coord.outputs["Object"], noise.inputs["Vector"])
    links.new(tex.outputs["Color"], mix.inputs["Color1"])
    links.new(noise.outputs["Color"], mix.inputs["Color2"])
    links.new(mix.outputs["Color"], b.inputs["Base Color"])
    b.inputs["Roughness"].default_value = rng.uniform(0.2, 0.6)
    return m


def water_material(frame):
    ftu = frame["ftu"]
    w = frame["water"]
    lam = CHANNEL_NM
    b_mud = MUD_SCAT_PER_M_PER_FTU_550 * ftu * (550.0 / lam) ** 0.5
    a_mud = MUD_ABS_PER_M_PER_FTU_440 * ftu * np.exp(-0.0115 * (lam - 440.0))
    a_cdom = w["cdom_440_per_m"] * np.exp(-CDOM_SLOPE_PER_NM * (lam - 440.0))
    a = PURE_WATER_ABS_PER_M + a_mud + a_cdom
    b = PURE_WATER_SCAT_PER_M + b_mud
    g = w["mud_g"] if ftu > 0 else 0.0
    m, nodes, links = material("water")
    nodes.remove(nodes["Principled BSDF"])
    out = nodes["Material Output"]
    absorb = nodes.new("ShaderNodeVolumeAbsorption")
    d = float(a.max())
    absorb.inputs["Density"].default_value = d
    absorb.inputs["Color"].default_value = (*(1.0 - a / d), 1.0)  # Cycles: sigma_a = d (1 - colour)
    shader = absorb.outputs[0]
    for c in range(3):  # one Henyey-Greenstein lobe per channel
        s = nodes.new("ShaderNodeVolumeScatter")
        col = [0.0, 0.0, 0.0]
        col[c] = 1.0
        s.inputs["Color"].default_value = (*col, 1.0)
        s.inputs["Density"].default_value = float(b[c])
        s.inputs["Anisotropy"].default_value = min(0.95, g + 0.01 * (1 - c))  # slightly more forward in red
        add = nodes.new("ShaderNodeAddShader")
        links.new(shader, add.inputs[0])
        links.new(s.outputs[0], add.inputs[1])
        shader = add.outputs[0]
    links.new(shader, out.inputs["Volume"])
    m.cycles.homogeneous_volume = True
    m.cycles.volume_sampling = "MULTIPLE_IMPORTANCE"
    return m, {"absorption_per_m": a.round(5).tolist(), "scattering_per_m": b.round(5).tolist(), "g": g}


def add_box(name, size, T_world, mat):
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    o = bpy.context.active_object
    o.name = name
    o.matrix_world = to_blender_matrix(T_world @ np.diag([size[0], size[1], size[2], 1.0]))
    o.data.materials.append(mat)
    return o


def add_sphere(name, radius, T_world, mat):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=48, ring_count=24, radius=radius)
    o = bpy.context.active_object
    o.name = name
    o.matrix_world = to_blender_matrix(T_world)
    bpy.ops.object.shade_smooth()
    o.data.materials.append(mat)
    return o


def add_cylinder(name, radius, p0, p1, mat):
    p0, p1 = np.asarray(p0), np.asarray(p1)
    length = float(np.linalg.norm(p1 - p0))
    bpy.ops.mesh.primitive_cylinder_add(vertices=24, radius=radius, depth=length)
    o = bpy.context.active_object
    o.name = name
    z = (p1 - p0) / length
    x = np.cross([0, 1, 0], z) if abs(z[1]) < 0.9 else np.cross([1, 0, 0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    o.matrix_world = to_blender_matrix(iso(np.column_stack([x, y, z]), 0.5 * (p0 + p1)))
    bpy.ops.object.shade_smooth()
    o.data.materials.append(mat)
    return o


POOL = dict(x=(-2.0, 2.0), y=(-1.5, 2.5), z=(-1.8, 0.0))


def build_pool(rng):
    base = [(0.75, 0.85, 0.9), (0.85, 0.88, 0.86), (0.5, 0.7, 0.85), (0.9, 0.9, 0.92)][rng.randrange(4)]
    walls = tiles_material("tiles", rng, base)
    (x0, x1), (y0, y1), (z0, z1) = POOL["x"], POOL["y"], POOL["z"]
    cx, cy, cz = (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2
    sx, sy, sz = x1 - x0, y1 - y0, z1 - z0
    t = 0.05
    add_box("floor", (sx, sy, t), iso(np.eye(3), (cx, cy, z0 - t / 2)), walls)
    add_box("wall_n", (sx, t, sz + 0.4), iso(np.eye(3), (cx, y1 + t / 2, cz + 0.2)), walls)
    add_box("wall_s", (sx, t, sz + 0.4), iso(np.eye(3), (cx, y0 - t / 2, cz + 0.2)), walls)
    add_box("wall_e", (t, sy, sz + 0.4), iso(np.eye(3), (x1 + t / 2, cy, cz + 0.2)), walls)
    add_box("wall_w", (t, sy, sz + 0.4), iso(np.eye(3), (x0 - t / 2, cy, cz + 0.2)), walls)


def build_water(frame):
    m, optics = water_material(frame)
    (x0, x1), (y0, y1), (z0, z1) = POOL["x"], POOL["y"], POOL["z"]
    e = 0.001
    add_box("water", (x1 - x0 - 2 * e, y1 - y0 - 2 * e, z1 - z0 - 2 * e),
            iso(np.eye(3), ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)), m)
    return optics


def build_marker(plan, frame, T_world_marker, rng):
    layout = plan["layout"]
    mm = 0.001
    S = np.diag([mm, mm, mm, 1.0])
    Tm = T_world_marker  # metres
    box = layout["box"]
    box_colour = [(0.85, 0.85, 0.82), (0.12, 0.12, 0.13), (0.45, 0.46, 0.48), (0.9, 0.75, 0.1)][rng.randrange(4)]
    add_box("marker_box", [s * mm for s in box["size"]], Tm @ iso(np.eye(3), np.array(box["center"]) * mm),
            principled("box", box_colour, roughness=0.45, specular=0.4))
    for colour, centre, radius in layout["spheres"]:
        current = frame["led_current_ma"].get(colour, 0.0)
        strength = LED_RADIANCE_16MA * (current / 16.0) ** LED_CURRENT_EXPONENT if current > 0 else 0.0
        mat = principled("led_" + colour, TINT_RGB[colour], roughness=0.35, specular=0.35,
                         emission=LED_RGB[colour], strength=strength)
        add_sphere("sphere_" + colour, radius * mm, Tm @ iso(np.eye(3), np.array(centre) * mm), mat)
        # the stalk holding the sphere to the box face
        p0 = (Tm @ np.r_[np.array(centre) * mm, 1])[:3]
        lo = np.array(box["center"]) - 0.5 * np.array(box["size"])
        hi = np.array(box["center"]) + 0.5 * np.array(box["size"])
        p1 = (Tm @ np.r_[np.clip(np.array(centre, dtype=float), lo, hi) * mm, 1])[:3]  # nearest point of the box
        if np.linalg.norm(p1 - p0) > radius * mm:
            add_cylinder("stalk_" + colour, 0.004, p0, p1, principled("stalk", (0.3, 0.3, 0.3), 0.5))
    # The pole from the box's underside (marker +y is down) to the pool floor.
    bottom = (Tm @ np.r_[np.array([box["center"][0], box["center"][1] + box["size"][1] / 2, box["center"][2]]) * mm, 1])[:3]
    floor = np.array([bottom[0], bottom[1], POOL["z"][0]])
    if bottom[2] > floor[2] + 0.05:
        add_cylinder("pole", 0.02, bottom, floor, principled("pole", (0.55, 0.56, 0.58), 0.3, metallic=0.8))


def build_distractor(rng, T_world_left):
    if rng.random() >= 0.3:
        return None
    colour = rng.choice(["red", "green", "blue", "yellow"])
    # somewhere in front of the camera, 1.2-3 m away, on or near the floor
    c = T_world_left[:3, 3] + T_world_left[:3, :3] @ np.array([rng.uniform(-1.2, 1.2), 0, rng.uniform(1.2, 3.0)])
    c[2] = POOL["z"][0] + rng.uniform(0.05, 0.6)
    r = rng.uniform(0.03, 0.08)
    add_sphere("distractor", r, iso(np.eye(3), c), principled("distractor", TINT_RGB[colour], 0.4))
    return {"color": colour, "radius_m": round(r, 3)}


def build_lights(frame, T_world_left, rng, optics):
    rig_depth_m = -float(T_world_left[2, 3])
    lux = frame["lux"]
    world = bpy.data.worlds.new("world")
    bpy.context.scene.world = world
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    e_sun = DAYLIGHT_PER_KLX * lux / 1000.0
    # The sky (by night the room's lights) as a Lambertian emitter over the whole water
    # surface: what a flat surface passes of a diffuse sky, without Snell's window.
    sky = bpy.data.lights.new("sky", "AREA")
    sky.shape = "RECTANGLE"
    (x0, x1), (y0, y1), _ = POOL["x"], POOL["y"], POOL["z"]
    sky.size, sky.size_y = x1 - x0, y1 - y0
    share = 1.0 - (1.0 - SKY_FRACTION) * SUN_BEAM_KEPT(frame["ftu"]) if frame["lighting"] == "day" else 1.0
    sky.energy = share * e_sun * sky.size * sky.size_y  # exitance = irradiance just below it
    colour = np.array((0.75, 0.85, 1.0) if frame["lighting"] == "day" else (1.0, 0.85, 0.65))
    # The path tracer keeps two scattering events in the water, so light from the surface
    # would fall off with the beam attenuation c; the diffuse light field of turbid water
    # falls off with K_d << c (Kirk 1984: K_d = sqrt(a^2 + G a b) / mu0, mu0 0.85, G 0.17).
    # The sky is brightened per channel by exp((c - K_d) depth) at the rig's depth, so
    # that the daylight reaching the marker's depth is what K_d gives.
    a, b = np.array(optics["absorption_per_m"]), np.array(optics["scattering_per_m"])
    k_d = np.sqrt(a * a + 0.17 * a * b) / 0.85
    boost = np.exp(np.maximum(a + b - k_d, 0.0) * rig_depth_m)
    colour = colour * boost
    sky.color = tuple(colour / colour.max())
    sky.energy *= float(colour.max())
    o = bpy.data.objects.new("sky", sky)
    bpy.context.collection.objects.link(o)
    o.location = ((x0 + x1) / 2, (y0 + y1) / 2, POOL["z"][1] - 0.005)  # area lights emit along -z
    if frame["lighting"] == "day":
        sun = bpy.data.lights.new("sun", "SUN")
        # The water column above diffuses the sun's beam: the beam keeps exp(-b_mud 0.8 m)
        # of its share, the rest joins the diffuse sky (the volume's bounce limit would
        # otherwise lose it).
        sun.energy = (1.0 - SKY_FRACTION) * e_sun * SUN_BEAM_KEPT(frame["ftu"])
        sun.angle = math.radians(rng.uniform(0.5, 4.0))
        o = bpy.data.objects.new("sun", sun)
        bpy.context.collection.objects.link(o)
        o.rotation_euler = (math.radians(rng.uniform(0, 35)), 0, rng.uniform(0, 2 * math.pi))
    if frame["lamp"]:
        # the vehicle's lamp: 120 mm above the left camera, looking ahead 10 deg down
        lamp = bpy.data.lights.new("lamp", "SPOT")
        lamp.energy = frame["lamp_w"]
        lamp.spot_size = math.radians(70)
        lamp.spot_blend = 0.4
        lamp.shadow_soft_size = 0.03
        o = bpy.data.objects.new("lamp", lamp)
        bpy.context.collection.objects.link(o)
        T_left_lamp = iso(rot_xyz(math.radians(10), 0, 0), np.array([-0.06, -0.12, 0.0]))
        o.matrix_world = to_blender_matrix(T_world_left @ T_left_lamp @ CV_TO_BLENDER_CAM)


# ---------------------------------------------------------------- camera and lens

def undistort_normalised(xd, yd, D, iterations=30):
    k1, k2, p1, p2, k3 = D
    x, y = xd.copy(), yd.copy()
    for _ in range(iterations):
        r2 = x * x + y * y
        radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 ** 3
        dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
        dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
        x = (xd - dx) / radial
        y = (yd - dy) / radial
    return x, y


def view_rays(size, K, D):
    """Undistorted normalised coordinates of every output pixel (OpenCV pixel centres)."""
    w, h = size
    fx, fy, cx, cy = K
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    return undistort_normalised((u - cx) / fx, (v - cy) / fy, D)


def render_canvas(rays, f):
    """A centred pinhole canvas of focal f (px) that covers every ray of both views."""
    half_w = max(np.abs(x).max() for x, _ in rays) * f + 3
    half_h = max(np.abs(y).max() for _, y in rays) * f + 3
    return int(math.ceil(half_w)) * 2, int(math.ceil(half_h)) * 2


def bilinear(img, u, v):
    h, w = img.shape[:2]
    u = np.clip(u, 0, w - 1.001)
    v = np.clip(v, 0, h - 1.001)
    u0, v0 = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
    fu, fv = (u - u0)[..., None], (v - v0)[..., None]
    a = img[v0, u0] * (1 - fu) + img[v0, u0 + 1] * fu
    b = img[v0 + 1, u0] * (1 - fu) + img[v0 + 1, u0 + 1] * fu
    return a * (1 - fv) + b * fv


def render_passes(scene, tmp):
    """Routes the render's combined image, its volume light (direct + indirect) and its
    depth to three EXR files through the compositor; returns their paths."""
    vl = scene.view_layers[0]
    vl.cycles.use_pass_volume_direct = True
    vl.cycles.use_pass_volume_indirect = True
    vl.use_pass_z = True
    scene.use_nodes = True
    tree = scene.node_tree
    for n in list(tree.nodes):
        tree.nodes.remove(n)
    rl = tree.nodes.new("CompositorNodeRLayers")
    add = tree.nodes.new("CompositorNodeMixRGB")
    add.blend_type = "ADD"
    add.inputs["Fac"].default_value = 1.0
    tree.links.new(rl.outputs["VolumeDir"], add.inputs[1])
    tree.links.new(rl.outputs["VolumeInd"], add.inputs[2])
    base = os.path.splitext(tmp)[0]
    paths = []
    for name, socket in (("combined", rl.outputs["Image"]), ("volume", add.outputs[0]),
                         ("depth", rl.outputs["Depth"])):
        out = tree.nodes.new("CompositorNodeOutputFile")
        out.base_path = os.path.dirname(tmp)
        out.format.file_format = "OPEN_EXR"
        out.format.color_depth = "32"
        out.format.color_mode = "RGB"
        prefix = os.path.basename(base) + "_" + name + "_"
        out.file_slots[0].path = prefix
        tree.links.new(socket, out.inputs[0])
        paths.append(os.path.join(os.path.dirname(tmp), prefix + "%04d.exr" % scene.frame_current))
    return paths


def load_exr(path):
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    os.remove(path)
    return px.reshape(h, w, 4)[::-1, :, :3].astype(np.float64)  # rows top-down


def denoise_volume(combined, volume, depth, radius=4, sigma_px=2.0, sigma_depth=0.05):
    """Replaces the volume's in-scattered light (smooth but for steps at occluding edges)
    by its cross-bilateral average: spatial Gaussian sigma_px, weights falling with the
    relative depth difference (sigma_depth), so the veil's step at the marker's outline
    stays. Surfaces and emitters are left as path-traced."""
    z = depth[..., 0]
    h, w = z.shape
    pad = lambda a: np.pad(a, ((radius, radius), (radius, radius)) + ((0, 0),) * (a.ndim - 2), mode="edge")
    vp, zp = pad(volume), pad(z)
    acc = np.zeros_like(volume)
    wsum = np.zeros((h, w))
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            ws = math.exp(-0.5 * (dx * dx + dy * dy) / sigma_px ** 2)
            zs = zp[radius + dy:radius + dy + h, radius + dx:radius + dx + w]
            wgt = ws * np.exp(-0.5 * ((zs - z) / (sigma_depth * np.maximum(z, 1e-3))) ** 2)
            acc += wgt[..., None] * vp[radius + dy:radius + dy + h, radius + dx:radius + dx + w]
            wsum += wgt
    return combined - volume + acc / wsum[..., None]


def render_view(T_world_cv, f, canvas, samples, seed, tmp, border=None, percentage=100):
    """Linear RGB (rows top-down) of a centred pinhole view; `border` (u0, v0, u1, v1,
    canvas pixels, top-down) renders only that region (the array is still the full
    canvas, zero outside), `percentage` the whole canvas at a lower resolution."""
    scene = bpy.context.scene
    cam = bpy.data.cameras.new("cam")
    cam.type = "PERSP"
    cam.sensor_fit = "HORIZONTAL"
    cam.sensor_width = canvas[0]
    cam.lens = f
    cam.clip_start = 0.02
    cam.clip_end = 50.0
    o = bpy.data.objects.new("cam", cam)
    bpy.context.collection.objects.link(o)
    o.matrix_world = to_blender_matrix(T_world_cv @ CV_TO_BLENDER_CAM)
    scene.camera = o
    r = scene.render
    r.resolution_x, r.resolution_y = canvas
    r.resolution_percentage = percentage
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.use_border = border is not None
    r.use_crop_to_border = border is not None
    if border is not None:
        u0, v0, u1, v1 = border
        r.border_min_x, r.border_max_x = u0 / canvas[0], u1 / canvas[0]
        r.border_min_y, r.border_max_y = 1.0 - v1 / canvas[1], 1.0 - v0 / canvas[1]
    scene.cycles.seed = seed
    scene.cycles.samples = samples
    passes = render_passes(scene, tmp)
    bpy.ops.render.render(write_still=False)
    combined, volume, depth = [load_exr(p) for p in passes]
    bpy.data.objects.remove(o)
    bpy.data.cameras.remove(cam)
    h, w = combined.shape[:2]
    px = denoise_volume(combined, volume, depth)
    out = px
    if border is None:
        return out
    full = np.zeros((canvas[1], canvas[0], 3))
    u0 = int(round(border[0]))
    v0 = int(round(border[1]))
    full[v0:v0 + h, u0:u0 + w] = out[:canvas[1] - v0, :canvas[0] - u0]
    return full, (u0, v0, w, h)


def upsample2(img, size):
    """Bilinear resize of a half-resolution render to the canvas (pixel centres aligned)."""
    w, h = size
    hs, ws = img.shape[:2]
    u = (np.arange(w) + 0.5) * ws / w - 0.5
    v = (np.arange(h) + 0.5) * hs / h - 0.5
    uu, vv = np.meshgrid(u, v)
    return bilinear(img, uu, vv)


def marker_region(T_cv_marker, layout, f, canvas, ftu):
    """Canvas box around the marker's spheres and box, grown for the glow (more in turbid water)."""
    pts = [np.array(c) for _, c, _ in layout["spheres"]]
    bc, bs = np.array(layout["box"]["center"]), np.array(layout["box"]["size"])
    for sx in (-1, 1):
        for sy in (-1, 1):
            for sz in (-1, 1):
                pts.append(bc + 0.5 * bs * np.array([sx, sy, sz]))
    rmax = max(r for _, _, r in layout["spheres"])
    us, vs = [], []
    for p in pts:
        q = T_cv_marker[:3, :3] @ (p * 0.001) + T_cv_marker[:3, 3]
        if q[2] < 0.05:
            return None
        grow = f * (rmax * 0.001) / q[2] * (2.0 + ftu / 10.0) + 24
        u = f * q[0] / q[2] + (canvas[0] - 1) / 2
        v = f * q[1] / q[2] + (canvas[1] - 1) / 2
        us += [u - grow, u + grow]
        vs += [v - grow, v + grow]
    u0, u1 = max(0, min(us)), min(canvas[0], max(us))
    v0, v1 = max(0, min(vs)), min(canvas[1], max(vs))
    if u1 - u0 < 8 or v1 - v0 < 8:
        return None
    return (int(u0) // 2 * 2, int(v0) // 2 * 2, int(math.ceil(u1)), int(math.ceil(v1)))


def render_composite(T_world_cv, T_cv_marker, plan, fr, f, canvas, seed, tmp):
    """The whole view at half resolution, the marker's neighbourhood at full resolution,
    blended over a 12 px feather."""
    samples = plan["samples"]
    bg = upsample2(render_view(T_world_cv, f, canvas, samples, seed, tmp, percentage=50), canvas)
    box = marker_region(T_cv_marker, plan["layout"], f, canvas, fr["ftu"])
    if box is None:
        return bg
    roi, (u0, v0, w, h) = render_view(T_world_cv, f, canvas, samples, seed + 7, tmp, border=box)
    feather = 12.0
    yy, xx = np.mgrid[0:canvas[1], 0:canvas[0]]
    sides = []  # distances to the region's sides that lie inside the canvas
    if u0 > 0:
        sides.append(xx - u0)
    if u0 + w < canvas[0]:
        sides.append(u0 + w - 1 - xx)
    if v0 > 0:
        sides.append(yy - v0)
    if v0 + h < canvas[1]:
        sides.append(v0 + h - 1 - yy)
    inside = (xx >= u0) & (xx < u0 + w) & (yy >= v0) & (yy < v0 + h)
    d = np.minimum.reduce(sides).astype(float) if sides else np.full(xx.shape, feather)
    d = np.where(inside, d, -1.0)
    alpha = np.clip(d / feather, 0.0, 1.0)[..., None]
    return bg * (1 - alpha) + roi * alpha


def setup_cycles():
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = True
    c.adaptive_threshold = 0.015
    c.use_denoising = False
    c.max_bounces = 5
    c.diffuse_bounces = 2
    c.glossy_bounces = 2
    c.transmission_bounces = 2
    c.volume_bounces = 2
    c.transparent_max_bounces = 2
    c.caustics_reflective = False
    c.caustics_refractive = False
    c.blur_glossy = 1.0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 2.0
    c.pixel_filter_type = "BLACKMAN_HARRIS"
    c.filter_width = 1.5
    scene.view_settings.view_transform = "Standard"


# ---------------------------------------------------------------- sensor

def gaussian_blur(img, sigma):
    r = max(1, int(math.ceil(3 * sigma)))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    pad = np.pad(img, ((r, r), (r, r), (0, 0)), mode="edge")
    tmp = sum(k[i] * pad[:, i:i + img.shape[1]] for i in range(2 * r + 1))
    return sum(k[i] * tmp[i:i + img.shape[0]] for i in range(2 * r + 1))


def srgb(x):
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(np.maximum(x, 0), 1 / 2.4) - 0.055)


def lens_image(render, rays, f, canvas, K):
    x, y = rays
    u = f * x + (canvas[0] - 1) / 2.0
    v = f * y + (canvas[1] - 1) / 2.0
    img = bilinear(render, u, v)
    w, h = img.shape[1], img.shape[0]
    fx, fy, cx, cy = K
    uu, vv = np.meshgrid((np.arange(w) - cx) / (w / 2), (np.arange(h) - cy) / (h / 2))
    r2 = (uu * uu + vv * vv) / 2.0
    img *= (1.0 - VIGNETTING * r2)[..., None]
    return gaussian_blur(img, BLUR_SIGMA_PX)


def auto_exposure_and_balance(lin):
    lum = lin @ np.array([0.2126, 0.7152, 0.0722])
    mean = float(np.mean(np.minimum(lum, 1.0 / AE_BASE_EXPOSURE)))
    exposure = float(np.clip(AE_TARGET_MEAN / max(mean, 1e-9), 0.05, AE_MAX_EXPOSURE))
    means = lin.reshape(-1, 3).mean(axis=0) + 1e-9
    grey = np.clip(means.mean() / means, 0.5, 2.0)
    wb = np.sqrt(grey)  # half-strength grey world, as many cameras do under water
    return exposure, wb / wb[1]


def sensor(lin, exposure, wb, rng):
    gain = max(1.0, exposure / AE_BASE_EXPOSURE)
    v = lin * exposure * wb[None, None, :]
    electrons = np.clip(v, 0, 1.5) * FULL_WELL_E / gain
    noisy = electrons + rng.normal(size=v.shape) * np.sqrt(electrons + READ_NOISE_E ** 2)
    v = np.clip(noisy * gain / FULL_WELL_E, 0.0, 1.0)
    return np.round(srgb(v) * 255.0).astype(np.uint8)


def write_jpeg(path, rgb8, quality):
    tmp = path + ".tmp.jpg"
    Image.fromarray(rgb8, "RGB").save(tmp, quality=quality, subsampling=2)
    os.replace(tmp, path)


# ---------------------------------------------------------------- truth

def write_truth(set_dir, plan, done):
    frames = []
    for fr, extra in done:
        e = {k: fr[k] for k in ("id", "ftu", "lighting", "lux", "leds", "led_current_ma", "lamp",
                                 "T_left_marker", "distance_mm", "ypr_deg")}
        e["left"] = f"left/{fr['id']}.jpg"
        e["right"] = f"right/{fr['id']}.jpg"
        e.update(extra)
        frames.append(e)
    truth = {"format": "vdock-stereo-set-1",
             "generator": "tools/cycles/stereo/render_pair.py (Blender Cycles)",
             "stereo": "stereo.yaml", "marker": "marker.json",
             "subset": plan["subset"], "seed": plan["seed"], "frames": frames}
    tmp = os.path.join(set_dir, "truth.json.tmp")
    with open(tmp, "w") as f:
        json.dump(truth, f, indent=1)
        f.write("\n")
    os.replace(tmp, os.path.join(set_dir, "truth.json"))


def main():
    o = args()
    d = o["set"]
    with open(os.path.join(d, "plan.json")) as f:
        plan = json.load(f)
    rig = plan["rig"]
    os.makedirs(os.path.join(d, "left"), exist_ok=True)
    os.makedirs(os.path.join(d, "right"), exist_ok=True)
    extras_path = os.path.join(d, "frame_conditions.json")
    extras = json.load(open(extras_path)) if os.path.exists(extras_path) else {}
    rays = [view_rays(rig["size"], rig["K1"], rig["D1"]), view_rays(rig["size"], rig["K2"], rig["D2"])]
    f_render = max(rig["K1"][0], rig["K1"][1], rig["K2"][0], rig["K2"][1])
    canvas = render_canvas(rays, f_render)
    T_left_right = iso(np.array(rig["R_left_right"]), np.array(rig["C_right_mm"]) * 0.001)
    frames = plan["frames"]
    for idx in range(o["first"], min(len(frames), o["first"] + o["count"])):
        fr = frames[idx]
        paths = [os.path.join(d, "left", fr["id"] + ".jpg"), os.path.join(d, "right", fr["id"] + ".jpg")]
        if all(os.path.exists(p) for p in paths) and fr["id"] in extras:
            continue
        t0 = __import__("time").time()
        rng = np.random.default_rng(fr["scene_seed"])
        import random as _random
        srng = _random.Random(fr["scene_seed"])
        clear_scene()
        setup_cycles()
        # The rig in the pool: left camera 1.5 m from the south wall, 1.2 m deep, turned and pitched a little.
        R_world_cv0 = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], dtype=float)  # cv z = world +y, cv y = world -z
        R_rig = rot_xyz(math.radians(srng.uniform(-8, 8)), 0, math.radians(srng.uniform(-20, 20)))
        T_world_left = iso(R_rig @ R_world_cv0, np.array([srng.uniform(-0.5, 0.5), -0.7, -srng.uniform(0.6, 1.0)]))
        T = fr["T_left_marker"]
        T_left_marker = iso(quat_to_matrix(T["quaternion_wxyz"]), np.array(T["position_mm"]) * 0.001)
        build_pool(srng)
        optics = build_water(fr)
        build_marker(plan, fr, T_world_left @ T_left_marker, srng)
        distractor = build_distractor(srng, T_world_left)
        build_lights(fr, T_world_left, srng, optics)
        renders = []
        T_right_left = np.linalg.inv(T_left_right)
        for view, T_world_cv in enumerate([T_world_left, T_world_left @ T_left_right]):
            T_cv_marker = T_left_marker if view == 0 else T_right_left @ T_left_marker
            renders.append(render_composite(T_world_cv, T_cv_marker, plan, fr, f_render, canvas,
                                            fr["scene_seed"] + 100 * view, os.path.join(d, f".render_{view}.exr")))
        lin = [lens_image(renders[v], rays[v], f_render, canvas, rig["K%d" % (v + 1)]) for v in range(2)]
        exposure, wb = auto_exposure_and_balance(lin[0])
        quality = int(srng.uniform(72, 87))
        for v in range(2):
            e = exposure * (1.0 + 0.02 * rng.normal()) if v == 1 else exposure
            write_jpeg(paths[v], sensor(lin[v], e, wb, rng), quality)
        extras[fr["id"]] = {"water": optics, "distractor": distractor,
                            "sensor": {"exposure": round(exposure, 4), "white_balance": wb.round(4).tolist(),
                                       "jpeg_quality": quality},
                            "render_s": round(__import__("time").time() - t0, 1)}
        with open(extras_path + ".tmp", "w") as f:
            json.dump(extras, f, indent=1)
        os.replace(extras_path + ".tmp", extras_path)
        done = [(frames[i], extras[frames[i]["id"]]) for i in range(len(frames)) if frames[i]["id"] in extras]
        write_truth(d, plan, done)
        print(f"frame {fr['id']}: {fr['ftu']} FTU {fr['lighting']} LEDs {fr['leds']} "
              f"{fr['distance_mm']:.0f} mm, {extras[fr['id']]['render_s']} s", flush=True)


if __name__ == "__main__":
    main()
