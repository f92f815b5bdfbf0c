"""Path-traced RGB-D views of the refuelling connector on a tank face (Blender Cycles).

Run (Debian's blender 3.4, CPU, one thread):
  blender -b -t 1 -P tools/cycles/rgbd/render_rgbd_set.py -- \
      --out DIR --connector data/connector/connector.json --camera data/connector/camera.yaml \
      --views 150 --seed 16 [--samples 3] [--first 0] [--only v0003,v0007]

Writes into DIR, per view ID (v0000, v0001, ...): ID_color.jpg, ID_depth.png (16-bit mm,
0 = no data), and ID.json (its truth and conditions); after every view it rewrites
truth.json (its views merged with every ID.json in DIR) and copies camera.yaml and
connector.json beside them. Views whose images exist and that truth.json or an ID.json
lists are skipped, so an interrupted run resumes. --pack removes the ID.json files at
the end (truth.json holds them all).
The scene is modelled from the connector file and physics (tools/cycles/rgbd/README.md);
what varies per view comes from view_plan.py, the sensor from sensor_model.py.
"""

import argparse
import json
import math
import os
import re
import shutil
import sys
import tempfile
import time

import bpy
import bmesh
from mathutils import Matrix, Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

import sensor_model  # noqa: E402
import view_plan  # noqa: E402

MM = 0.001  # scene units are metres
TANK_HALF_SIZE_MM = 900.0


# ---------------------------------------------------------------- input files

def read_camera_yaml(path):
    text = open(path).read()

    def scalar(name):
        m = re.search(r"^%s:\s*([0-9.eE+-]+)" % name, text, re.M)
        if not m:
            raise SystemExit("%s: missing field %s" % (path, name))
        return float(m.group(1))

    m = re.search(r"^K:.*?data:\s*\[([^\]]*)\]", text, re.M | re.S)
    if not m:
        raise SystemExit("%s: missing field K" % path)
    k = [float(x) for x in m.group(1).replace("\n", " ").split(",")]
    md = re.search(r"^D:.*?data:\s*\[([^\]]*)\]", text, re.M | re.S)
    d = [float(x) for x in md.group(1).replace("\n", " ").split(",")] if md else []
    if any(abs(x) > 0 for x in d):
        raise SystemExit("%s: field D: only an undistorted camera can be rendered" % path)
    return {"width": int(scalar("image_width")), "height": int(scalar("image_height")),
            "fx": k[0], "fy": k[4], "cx": k[2], "cy": k[5]}


def read_connector(path):
    m = json.load(open(path))
    scale = {"mm": 1.0, "m": 1000.0}[m.get("units", "mm")]
    out = {k: m[k] * scale for k in ["outer_diameter", "height", "bore_diameter", "slot_width",
                                      "slot_depth"]}
    out["slot_angles_deg"] = list(m["slot_angles_deg"])
    return out


# ---------------------------------------------------------------- materials

def _nodes(mat):
    mat.use_nodes = True
    nt = mat.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    return nt, out


def _aov(nt, value_socket_or_float):
    aov = nt.nodes.new("ShaderNodeOutputAOV")
    if hasattr(aov, "aov_name"):
        aov.aov_name = "ir"
    else:
        aov.name = "ir"  # Blender 3.4 names the AOV by the node's name
    if isinstance(value_socket_or_float, float):
        aov.inputs["Value"].default_value = value_socket_or_float
    else:
        nt.links.new(value_socket_or_float, aov.inputs["Value"])


def _principled(nt, colour, metallic, roughness, anisotropy=0.0, clearcoat=0.0):
    p = nt.nodes.new("ShaderNodeBsdfPrincipled")
    p.inputs["Base Color"].default_value = (*colour, 1.0)
    p.inputs["Metallic"].default_value = metallic
    p.inputs["Roughness"].default_value = roughness
    p.inputs["Anisotropic"].default_value = anisotropy
    p.inputs["Clearcoat"].default_value = clearcoat
    return p


def _micro_bump(nt, p, scale, strength):
    tc = nt.nodes.new("ShaderNodeTexCoord")
    noise = nt.nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = scale
    noise.inputs["Detail"].default_value = 2  # procedural octaves dominate the render cost
    nt.links.new(tc.outputs["Object"], noise.inputs["Vector"])
    bump = nt.nodes.new("ShaderNodeBump")
    bump.inputs["Strength"].default_value = strength
    bump.inputs["Distance"].default_value = 0.05
    nt.links.new(noise.outputs["Fac"], bump.inputs["Height"])
    nt.links.new(bump.outputs["Normal"], p.inputs["Normal"])
    return tc


def _seeded_coords(nt, coords, seed):
    """Object coordinates shifted by a seed-dependent offset (a different noise per view)."""
    mapping = nt.nodes.new("ShaderNodeMapping")
    mapping.inputs["Location"].default_value = (137.0 * seed, 71.0 * seed, 13.0 * seed)
    nt.links.new(coords, mapping.inputs["Vector"])
    return mapping.outputs["Vector"]


def rim_material(m):
    mat = bpy.data.materials.new("rim")
    nt, out = _nodes(mat)
    if m["finish"] != "worn":
        p = _principled(nt, m["colour"], m["metallic"], m["roughness"], m.get("anisotropy", 0.0),
                        m.get("clearcoat", 0.0))
        if m["finish"] == "brushed":  # lathe-brushed: grooves run round the axis
            tg = nt.nodes.new("ShaderNodeTangent")
            tg.direction_type = "RADIAL"
            tg.axis = "Z"
            nt.links.new(tg.outputs["Tangent"], p.inputs["Tangent"])
        _micro_bump(nt, p, 2.0, 0.1)
        nt.links.new(p.outputs["BSDF"], out.inputs["Surface"])
        _aov(nt, float(m["ir"]))
        return mat
    paint = _principled(nt, m["colour"], 0.0, m["roughness"])
    metal = _principled(nt, m["metal_colour"], 1.0, 0.3)
    tc = nt.nodes.new("ShaderNodeTexCoord")
    noise = nt.nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = m["wear_scale"]
    noise.inputs["Detail"].default_value = 4
    noise.inputs["Roughness"].default_value = 0.65
    nt.links.new(_seeded_coords(nt, tc.outputs["Object"], m["seed"]), noise.inputs["Vector"])
    ramp = nt.nodes.new("ShaderNodeValToRGB")  # 1 = bare metal where the noise is high
    ramp.color_ramp.elements[0].position = 0.62 - 0.25 * m["wear"]
    ramp.color_ramp.elements[1].position = 0.64 - 0.25 * m["wear"]
    nt.links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
    mix = nt.nodes.new("ShaderNodeMixShader")
    nt.links.new(ramp.outputs["Color"], mix.inputs["Fac"])
    nt.links.new(paint.outputs["BSDF"], mix.inputs[1])
    nt.links.new(metal.outputs["BSDF"], mix.inputs[2])
    nt.links.new(mix.outputs["Shader"], out.inputs["Surface"])
    _aov(nt, float(m["ir"]))
    return mat


def simple_material(name, colour, metallic, roughness, ir, bump=0.0):
    mat = bpy.data.materials.new(name)
    nt, out = _nodes(mat)
    p = _principled(nt, colour, metallic, roughness)
    if bump > 0:
        _micro_bump(nt, p, 1.0, bump)
    nt.links.new(p.outputs["BSDF"], out.inputs["Surface"])
    _aov(nt, float(ir))
    return mat


def tank_material(t):
    mat = bpy.data.materials.new("tank")
    nt, out = _nodes(mat)
    p = _principled(nt, t["colour"], t["metallic"], t["roughness"])
    tc = nt.nodes.new("ShaderNodeTexCoord")
    coords = tc.outputs["Object"]
    s = 1.0 / t["texture_scale"]
    pattern = t["pattern"]
    colour = None
    if pattern in ("mottled", "rusty", "dirty"):
        noise = nt.nodes.new("ShaderNodeTexNoise")
        noise.inputs["Scale"].default_value = s
        noise.inputs["Detail"].default_value = 3
        nt.links.new(_seeded_coords(nt, coords, t["seed"]), noise.inputs["Vector"])
        ramp = nt.nodes.new("ShaderNodeValToRGB")
        lo, hi = {"mottled": (0.35, 0.65), "rusty": (0.55, 0.6), "dirty": (0.45, 0.7)}[pattern]
        ramp.color_ramp.elements[0].position = lo
        ramp.color_ramp.elements[1].position = hi
        other = {"mottled": t["colour2"], "rusty": (0.22, 0.07, 0.02),
                 "dirty": [0.3 * c for c in t["colour"]]}[pattern]
        ramp.color_ramp.elements[0].color = (*t["colour"], 1)
        ramp.color_ramp.elements[1].color = (*other, 1)
        nt.links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
        colour = ramp.outputs["Color"]
    elif pattern == "brushed":
        mapping = nt.nodes.new("ShaderNodeMapping")
        mapping.inputs["Scale"].default_value = (0.02, 1.0, 1.0)
        nt.links.new(coords, mapping.inputs["Vector"])
        noise = nt.nodes.new("ShaderNodeTexNoise")
        noise.inputs["Scale"].default_value = 3.0
        noise.inputs["Detail"].default_value = 4
        nt.links.new(mapping.outputs["Vector"], noise.inputs["Vector"])
        mix = nt.nodes.new("ShaderNodeMixRGB")
        mix.inputs["Color1"].default_value = (*t["colour"], 1)
        mix.inputs["Color2"].default_value = (*t["colour2"], 1)
        nt.links.new(noise.outputs["Fac"], mix.inputs["Fac"])
        colour = mix.outputs["Color"]
    elif pattern == "panels":
        brick = nt.nodes.new("ShaderNodeTexBrick")
        brick.inputs["Scale"].default_value = 1.0 / (8 * t["texture_scale"])
        brick.inputs["Mortar Size"].default_value = 0.01
        brick.inputs["Color1"].default_value = (*t["colour"], 1)
        brick.inputs["Color2"].default_value = (*t["colour2"], 1)
        brick.inputs["Mortar"].default_value = (*[0.2 * c for c in t["colour"]], 1)
        brick.offset = 0.0
        nt.links.new(coords, brick.inputs["Vector"])
        colour = brick.outputs["Color"]
    if t["scratches"]:
        wave = nt.nodes.new("ShaderNodeTexWave")
        wave.wave_type = "BANDS"
        wave.inputs["Scale"].default_value = t["scratch_scale"] / 100.0
        wave.inputs["Distortion"].default_value = 25
        wave.inputs["Detail"].default_value = 2
        wave.inputs["Phase Offset"].default_value = t["seed"]
        nt.links.new(coords, wave.inputs["Vector"])
        ramp = nt.nodes.new("ShaderNodeValToRGB")
        ramp.color_ramp.elements[0].position = 0.97
        ramp.color_ramp.elements[1].position = 0.99
        nt.links.new(wave.outputs["Fac"], ramp.inputs["Fac"])
        mix = nt.nodes.new("ShaderNodeMixRGB")
        if colour is None:
            mix.inputs["Color1"].default_value = (*t["colour"], 1)
        else:
            nt.links.new(colour, mix.inputs["Color1"])
        mix.inputs["Color2"].default_value = (0.7, 0.7, 0.7, 1)
        nt.links.new(ramp.outputs["Color"], mix.inputs["Fac"])
        colour = mix.outputs["Color"]
    if colour is not None:
        nt.links.new(colour, p.inputs["Base Color"])
    if t["bump"] > 0:
        _micro_bump(nt, p, 0.5, t["bump"])
    nt.links.new(p.outputs["BSDF"], out.inputs["Surface"])
    _aov(nt, float(t["ir"]))
    return mat


def decal_material(d):
    mat = bpy.data.materials.new("decal")
    nt, out = _nodes(mat)
    p = _principled(nt, d["colour"], 0.0, 0.35)
    if d["stripes"]:  # warning stripes
        tc = nt.nodes.new("ShaderNodeTexCoord")
        wave = nt.nodes.new("ShaderNodeTexWave")
        wave.bands_direction = "DIAGONAL"
        wave.inputs["Scale"].default_value = d["stripe_scale"] * 0.05
        nt.links.new(tc.outputs["Object"], wave.inputs["Vector"])
        ramp = nt.nodes.new("ShaderNodeValToRGB")
        ramp.color_ramp.interpolation = "CONSTANT"
        ramp.color_ramp.elements[0].color = (*d["colour"], 1)
        ramp.color_ramp.elements[1].color = (*d["colour2"], 1)
        ramp.color_ramp.elements[1].position = 0.5
        nt.links.new(wave.outputs["Fac"], ramp.inputs["Fac"])
        nt.links.new(ramp.outputs["Color"], p.inputs["Base Color"])
    nt.links.new(p.outputs["BSDF"], out.inputs["Surface"])
    _aov(nt, float(0.2 + 0.8 * sum(d["colour"]) / 3))
    return mat


# ---------------------------------------------------------------- geometry (mm, object frame)

def _mesh_object(name, bm):
    me = bpy.data.meshes.new(name)
    bm.to_mesh(me)
    bm.free()
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def _cylinder(name, radius, z0, z1, segments=128):
    bm = bmesh.new()
    bmesh.ops.create_cone(bm, cap_ends=True, cap_tris=False, segments=segments,
                          radius1=radius, radius2=radius, depth=z1 - z0)
    bmesh.ops.translate(bm, verts=bm.verts, vec=(0, 0, 0.5 * (z0 + z1)))
    return _mesh_object(name, bm)


def _box(name, x0, x1, y0, y1, z0, z1):
    bm = bmesh.new()
    bmesh.ops.create_cube(bm, size=1.0)
    for v in bm.verts:
        v.co = Vector((x0 if v.co.x < 0 else x1, y0 if v.co.y < 0 else y1, z0 if v.co.z < 0 else z1))
    return _mesh_object(name, bm)


def _apply_booleans(ob, cutters):
    for c in cutters:
        mod = ob.modifiers.new("cut_" + c.name, "BOOLEAN")
        mod.operation = "DIFFERENCE"
        mod.solver = "EXACT"
        mod.object = c
        c.hide_render = True
    deps = bpy.context.evaluated_depsgraph_get()
    me = bpy.data.meshes.new_from_object(ob.evaluated_get(deps))
    ob.modifiers.clear()
    ob.data = me
    for c in cutters:
        bpy.data.objects.remove(c, do_unlink=True)


def make_connector(model, view, rim_mat, bore_mat, floor_mat):
    """The connector body in its own frame (mm): solid cylinder z in [0, height] minus the
    bore down to the valve face and the slots (width x depth, through the wall)."""
    R, r, H = 0.5 * model["outer_diameter"], 0.5 * model["bore_diameter"], model["height"]
    w, sd, floor = model["slot_width"], model["slot_depth"], view["bore_floor_mm"]
    body = _cylinder("connector", R, 0.0, H)
    cutters = [_cylinder("bore", r, -1.0, floor)]
    for i, a in enumerate(model["slot_angles_deg"]):
        slot = _box("slot%d" % i, 0.0, R + 2.0, -0.5 * w, 0.5 * w, -1.0, sd)
        slot.rotation_euler = (0, 0, math.radians(a))
        cutters.append(slot)
    bpy.context.view_layer.update()
    _apply_booleans(body, cutters)
    me = body.data
    for m in (rim_mat, bore_mat, floor_mat):
        me.materials.append(m)
    for poly in me.polygons:
        c, n = poly.center, poly.normal
        rad = math.hypot(c.x, c.y)
        if abs(c.z - floor) < 1e-3 and n.z < -0.9 and rad < r - 1e-3:
            poly.material_index = 2  # the valve face at the bottom of the bore
        elif abs(rad - r) < 0.05 and c.z < floor and (c.x * n.x + c.y * n.y) < 0:
            poly.material_index = 1  # bore wall
        else:
            poly.material_index = 0  # rim, outer wall, slot floors and walls: one part
        poly.use_smooth = True
    me.use_auto_smooth = True
    me.auto_smooth_angle = math.radians(30)
    return body


def make_tank(model, view, mat):
    """The tank plate: its face at z = protrusion (the connector stands that far out),
    a hole the connector passes through."""
    R, p = 0.5 * model["outer_diameter"], view["protrusion_mm"]
    S = TANK_HALF_SIZE_MM
    plate = _box("tank", -S, S, -S, S, p, p + 8.0)
    hole = _cylinder("tank_hole", R - 0.05, p - 1.0, p + 9.0)
    bpy.context.view_layer.update()
    _apply_booleans(plate, [hole])
    plate.data.materials.append(mat)
    return plate


def make_decals(view, parent_matrix):
    p = view["protrusion_mm"]
    R = 0.5 * 60.0
    for i, d in enumerate(view["tank"]["decals"]):
        cx, cy = d["centre_mm"]
        if math.hypot(cx, cy) < R + 0.5 * math.hypot(*d["size_mm"]):
            continue  # would overlap the connector's footprint
        bm = bmesh.new()
        bmesh.ops.create_grid(bm, x_segments=1, y_segments=1, size=0.5)
        for v in bm.verts:
            v.co = Vector((v.co.x * d["size_mm"][0], v.co.y * d["size_mm"][1], 0))
        ob = _mesh_object("decal%d" % i, bm)
        ob.data.materials.append(decal_material(d))
        local = (Matrix.Translation((cx, cy, p - 0.05)) @
                 Matrix.Rotation(math.radians(d["angle_deg"]), 4, "Z"))
        ob.matrix_world = parent_matrix @ local


def make_tool(tool, pose_R, pose_t, model, camera):
    """A nozzle (cylinder) or gripper jaws (two boxes) of the end effector in the camera
    frame, pushed out until it does not cover the rim's image."""
    if tool is None:
        return None
    R = 0.5 * model["outer_diameter"]
    us, vs = [], []
    for k in range(72):
        a = 2 * math.pi * k / 72
        p = view_plan.matvec(pose_R, [R * math.cos(a), R * math.sin(a), 0])
        z = p[2] + pose_t[2]
        us.append(camera["fx"] * (p[0] + pose_t[0]) / z + camera["cx"])
        vs.append(camera["fy"] * (p[1] + pose_t[1]) / z + camera["cy"])
    z0, L, rad = 40.0, tool["length_mm"], tool["radius_mm"]
    z1 = z0 + L
    axis = {"bottom": (1, +1), "top": (1, -1), "right": (0, +1), "left": (0, -1)}[tool["side"]]
    offset = tool["offset_mm"]
    for _ in range(40):  # image extent of the tool's near side at its far end
        edge = offset - rad
        if axis[0] == 1:
            v_edge = camera["cy"] + axis[1] * camera["fy"] * edge / z1
            clear = v_edge > max(vs) + 6 if axis[1] > 0 else v_edge < min(vs) - 6
        else:
            u_edge = camera["cx"] + axis[1] * camera["fx"] * edge / z1
            clear = u_edge > max(us) + 6 if axis[1] > 0 else u_edge < min(us) - 6
        if clear:
            break
        offset += 8.0
    else:
        return None
    tool["offset_used_mm"] = offset
    finish = {"black_plastic": ((0.03, 0.03, 0.03), 0.0, 0.5, 0.1),
              "orange_plastic": ((0.7, 0.2, 0.02), 0.0, 0.4, 0.6),
              "steel": ((0.56, 0.57, 0.58), 1.0, 0.3, 0.4),
              "aluminium": ((0.9, 0.9, 0.9), 1.0, 0.25, 0.4)}[tool["finish"]]
    mat = simple_material("tool", *finish)
    c_lat, c_off = tool["along_mm"], axis[1] * offset
    centre = (c_off, c_lat) if axis[0] == 0 else (c_lat, c_off)
    parts = []
    if tool["kind"] == "nozzle":
        parts.append(_cylinder("nozzle", rad, z0, z1, 64))
        parts[-1].location = (centre[0] * MM, centre[1] * MM, 0)
    else:
        for s in (-1, 1):  # two jaws either side of the tool's axis
            lat = s * 1.6 * rad
            if axis[0] == 1:
                b = _box("jaw", centre[0] + lat - 6, centre[0] + lat + 6, centre[1] - rad,
                         centre[1] + rad, z0, z1)
            else:
                b = _box("jaw", centre[0] - rad, centre[0] + rad, centre[1] + lat - 6,
                         centre[1] + lat + 6, z0, z1)
            parts.append(b)
    for ob in parts:
        ob.data.materials.append(mat)
        if tool["kind"] == "nozzle":
            ob.scale = (MM, MM, MM)
        else:
            ob.scale = (MM, MM, MM)
    return parts


# ---------------------------------------------------------------- lights, camera, render

def _look_at(ob, target):
    d = (Vector(target) - ob.location).normalized()
    ob.rotation_euler = d.to_track_quat("-Z", "Y").to_euler()


def _blackbody(node_tree, temperature_k):
    bb = node_tree.nodes.new("ShaderNodeBlackbody")
    bb.inputs["Temperature"].default_value = temperature_k
    em = node_tree.nodes.get("Emission")
    node_tree.links.new(bb.outputs["Color"], em.inputs["Color"])


def make_lights(view, T_world_connector, irradiance):
    for i, L in enumerate(view["lights"]):
        if L["kind"] == "camera_lamp":
            pos = Vector(L["offset_mm"]) * MM
            d_m = max(view["pose"]["t_mm"][2] * MM, 0.1)
            kind = "AREA"
        else:
            e, a = math.radians(L["elevation_deg"]), math.radians(L["azimuth_deg"])
            local = Vector((math.sin(e) * math.cos(a), math.sin(e) * math.sin(a), -math.cos(e)))
            pos = T_world_connector @ (local * L["distance_mm"] * MM)
            d_m = L["distance_mm"] * MM
            kind = L["kind"].upper()
        data = bpy.data.lights.new("light%d" % i, kind)
        # Power for about `irradiance` W/m^2 at the connector (point: I = P / 4 pi).
        power = irradiance * L["power_rel"] * d_m * d_m
        if kind == "AREA":
            data.shape = "DISK"
            data.size = L["size_mm"] * MM
            data.energy = power * math.pi
        else:
            data.shadow_soft_size = 0.5 * L["size_mm"] * MM
            data.energy = power * 4 * math.pi
            if kind == "SPOT":
                data.spot_size = math.radians(60)
                data.spot_blend = 0.3
        data.use_nodes = True
        _blackbody(data.node_tree, L["temperature_k"])
        ob = bpy.data.objects.new("light%d" % i, data)
        bpy.context.scene.collection.objects.link(ob)
        ob.location = pos
        _look_at(ob, T_world_connector.translation)
    b = view["bore"]
    if b["kind"] == "lit":  # a lamp inside the bore (a lit valve chamber)
        data = bpy.data.lights.new("bore_lamp", "POINT")
        data.energy = b["inner_light_w"]
        data.shadow_soft_size = 0.004
        ob = bpy.data.objects.new("bore_lamp", data)
        bpy.context.scene.collection.objects.link(ob)
        ob.location = T_world_connector @ Vector((0, 0, 0.5 * view["bore_floor_mm"] * MM))


def setup_scene(camera, samples, seed):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = True
    scene.cycles.adaptive_threshold = 0.05
    scene.cycles.adaptive_min_samples = max(2, samples // 2)
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 2
    scene.cycles.diffuse_bounces = 1
    scene.cycles.glossy_bounces = 2
    scene.cycles.sample_clamp_indirect = 5.0
    scene.cycles.transmission_bounces = 0
    scene.cycles.transparent_max_bounces = 2
    scene.cycles.caustics_reflective = False
    scene.cycles.caustics_refractive = False
    scene.cycles.blur_glossy = 0.5
    scene.cycles.seed = seed
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 1
    scene.render.resolution_x = camera["width"]
    scene.render.resolution_y = camera["height"]
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0

    # Camera: world frame = OpenCV camera frame (x right, y down, z forward); Blender's
    # camera looks along its -Z with +Y up, i.e. the OpenCV frame turned 180 deg about x.
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "HORIZONTAL"
    cam_data.sensor_width = 36.0
    cam_data.lens = camera["fx"] * 36.0 / camera["width"]
    # Blender's image plane runs over [0, W] with pixel i centred at i + 0.5; OpenCV's
    # pixel i is centred at i. Shifts are in units of the larger image dimension.
    big = max(camera["width"], camera["height"])
    cam_data.shift_x = (0.5 * camera["width"] - (camera["cx"] + 0.5)) / big
    cam_data.shift_y = ((camera["cy"] + 0.5) - 0.5 * camera["height"]) / big
    cam_data.clip_start = 0.01
    cam_data.clip_end = 20.0
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    cam.matrix_world = Matrix.Rotation(math.pi, 4, "X")
    scene.camera = cam
    if abs(camera["fx"] - camera["fy"]) > 1e-6 * camera["fx"]:
        scene.render.pixel_aspect_y = 1.0
        scene.render.pixel_aspect_x = camera["fy"] / camera["fx"]


def setup_outputs(tmpdir):
    scene = bpy.context.scene
    vl = scene.view_layers[0]
    vl.use_pass_z = True
    aov = vl.aovs.add()
    aov.name = "ir"
    aov.type = "VALUE"
    scene.use_nodes = True
    nt = scene.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    rl = nt.nodes.new("CompositorNodeRLayers")
    fo = nt.nodes.new("CompositorNodeOutputFile")
    fo.base_path = tmpdir
    fo.format.file_format = "OPEN_EXR"
    fo.format.color_depth = "32"
    fo.format.exr_codec = "ZIP"
    fo.file_slots.clear()
    for name in ("rgb", "z", "ir"):
        fo.file_slots.new(name + "_")
    fo.format.color_mode = "RGB"
    nt.links.new(rl.outputs["Image"], fo.inputs[0])
    nt.links.new(rl.outputs["Depth"], fo.inputs[1])
    nt.links.new(rl.outputs["ir"], fo.inputs[2])
    scene.render.filepath = os.path.join(tmpdir, "unused_")
    scene.frame_current = 1


def load_exr(path, channels):
    img = bpy.data.images.load(path)
    img.colorspace_settings.name = "Non-Color"
    w, h = img.size
    buf = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(buf)
    bpy.data.images.remove(img)
    a = buf.reshape(h, w, 4)[::-1]  # Blender stores rows bottom-up
    return a[..., :channels]


def world_ambient(view, irradiance):
    world = bpy.data.worlds.new("world")
    bpy.context.scene.world = world
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*view["ambient_colour"], 1)
    bg.inputs["Strength"].default_value = view["ambient"] * irradiance / math.pi


# ---------------------------------------------------------------- one view

def render_view(view, model, camera, samples, out_dir):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    tmpdir = tempfile.mkdtemp(prefix="vdock_rgbd_")
    setup_scene(camera, samples, view["index"])
    setup_outputs(tmpdir)
    irradiance = 3.0
    world_ambient(view, irradiance)

    R, t = view["pose"]["R"], view["pose"]["t_mm"]
    T = Matrix(((R[0][0], R[0][1], R[0][2], t[0] * MM), (R[1][0], R[1][1], R[1][2], t[1] * MM),
                (R[2][0], R[2][1], R[2][2], t[2] * MM), (0, 0, 0, 1)))
    S = Matrix.Diagonal((MM, MM, MM, 1.0))
    b = view["bore"]
    rim = rim_material(view["rim"])
    bore = simple_material("bore", b["colour"], b["metallic"], b["roughness"], b["ir"])
    floor = simple_material("floor", b["floor_colour"], b["floor_metallic"], 0.4,
                            0.2 + 0.6 * b["floor_colour"][0], bump=0.05)
    make_connector(model, view, rim, bore, floor).matrix_world = T @ S
    make_tank(model, view, tank_material(view["tank"])).matrix_world = T @ S
    make_decals(view, T @ S)
    make_tool(view["tool"], R, t, model, camera)
    make_lights(view, T, irradiance)

    t0, c0 = time.time(), time.process_time()
    bpy.ops.render.render(write_still=False)
    seconds = time.time() - t0
    render_cpu_s = time.process_time() - c0
    rgb = load_exr(os.path.join(tmpdir, "rgb_0001.exr"), 3)
    z = load_exr(os.path.join(tmpdir, "z_0001.exr"), 1)[..., 0]
    ir = load_exr(os.path.join(tmpdir, "ir_0001.exr"), 1)[..., 0]
    shutil.rmtree(tmpdir, ignore_errors=True)

    rng = np.random.default_rng(view["sensor"]["noise_seed"])
    colour = sensor_model.colour_from_linear(rgb, view["sensor"], rng)
    z_mm = np.where(z < 1e5, z / MM, 0.0)  # Z pass: metres along the view axis (verified)
    depth = sensor_model.depth_from_z(z_mm, np.clip(ir, 0, 1), rng)

    vid = view["id"]
    color_name, depth_name = vid + "_color.jpg", vid + "_depth.png"
    Image.fromarray(colour, "RGB").save(os.path.join(out_dir, color_name + ".tmp"), "JPEG",
                                        quality=view["sensor"]["jpeg_quality"])
    Image.fromarray(depth).save(os.path.join(out_dir, depth_name + ".tmp"), "PNG", optimize=True)
    os.replace(os.path.join(out_dir, color_name + ".tmp"), os.path.join(out_dir, color_name))
    os.replace(os.path.join(out_dir, depth_name + ".tmp"), os.path.join(out_dir, depth_name))
    entry = truth_entry(view, color_name, depth_name, seconds, samples)
    entry["conditions"]["render_cpu_s"] = round(render_cpu_s, 1)
    with open(os.path.join(out_dir, vid + ".json.tmp"), "w") as f:
        json.dump(entry, f, indent=1)
    os.replace(os.path.join(out_dir, vid + ".json.tmp"), os.path.join(out_dir, vid + ".json"))
    return seconds


def truth_entry(view, color_name, depth_name, seconds, samples):
    p = view["pose"]
    lights = []
    for L in view["lights"]:
        soft = L["size_mm"] >= 50
        lights.append({k: (round(v, 2) if isinstance(v, float) else v) for k, v in L.items()
                       if k != "offset_mm"} | {"shadows": "soft" if soft else "hard"})
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, p["R"][2][2]))))
    return {
        "color": color_name,
        "depth": depth_name,
        "T_camera_connector": {"position_mm": [round(x, 4) for x in p["t_mm"]],
                               "quaternion_wxyz": view_plan.quaternion_wxyz(p["R"])},
        "in_seed_range": view["in_seed_range"],
        "conditions": {
            "distance_mm": round(p["t_mm"][2], 2),
            "offset_from_nominal_mm": [round(p["dx_mm"], 2), round(p["dy_mm"], 2),
                                       round(p["dz_mm"], 2)],
            "tilt_xy_deg": [round(p["rx_deg"], 3), round(p["ry_deg"], 3)],
            "axis_tilt_deg": round(tilt, 3),
            "slot_yaw_deg": round(p["slot_yaw_deg"], 3),
            "finish": view["rim"]["finish"] + ":" + view["rim"]["name"],
            "bore": view["bore"]["kind"],
            "tank": view["tank"]["name"] + ":" + view["tank"]["pattern"],
            "decals": len(view["tank"]["decals"]),
            "protrusion_mm": round(view["protrusion_mm"], 2),
            "bore_floor_mm": round(view["bore_floor_mm"], 2),
            "lights": lights,
            "ambient": round(view["ambient"], 3),
            "tool": None if view["tool"] is None else view["tool"]["kind"] + ":" + view["tool"]["side"],
            "exposure_ev": round(view["sensor"]["exposure_ev"], 3),
            "wb_gain": [round(x, 3) for x in view["sensor"]["wb_gain"]],
            "jpeg_quality": view["sensor"]["jpeg_quality"],
            "samples": samples,
            "render_s": round(seconds, 1),
        },
    }


def read_truth(out_dir):
    """The views of truth.json merged with every ID.json in the folder (ID.json wins)."""
    path = os.path.join(out_dir, "truth.json")
    views = json.load(open(path)) if os.path.exists(path) else {}
    for name in sorted(os.listdir(out_dir)):
        if re.fullmatch(r"v\d{4}\.json", name):
            views[name[:-5]] = json.load(open(os.path.join(out_dir, name)))
    return dict(sorted(views.items()))


def write_truth(out_dir):
    views = read_truth(out_dir)
    tmp = os.path.join(out_dir, "truth.json.tmp")
    with open(tmp, "w") as f:
        json.dump(views, f, indent=1)
    os.replace(tmp, os.path.join(out_dir, "truth.json"))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="render_rgbd_set.py")
    ap.add_argument("--out", required=True)
    ap.add_argument("--connector", default="data/connector/connector.json")
    ap.add_argument("--camera", default="data/connector/camera.yaml")
    ap.add_argument("--views", type=int, default=150)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--samples", type=int, default=3)
    ap.add_argument("--only", default="", help="comma-separated view ids")
    ap.add_argument("--pack", action="store_true",
                    help="at the end, remove the per-view ID.json files (truth.json has them all)")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    model = read_connector(a.connector)
    camera = read_camera_yaml(a.camera)
    shutil.copyfile(a.camera, os.path.join(a.out, "camera.yaml"))
    shutil.copyfile(a.connector, os.path.join(a.out, "connector.json"))
    only = set(x for x in a.only.split(",") if x)
    for i in range(a.first, a.first + a.views):
        view = view_plan.plan_view(a.seed, i, model, camera)
        vid = view["id"]
        if only and vid not in only:
            continue
        if (all(os.path.exists(os.path.join(a.out, vid + s)) for s in ("_color.jpg", "_depth.png"))
                and vid in read_truth(a.out)):
            continue
        c0 = time.process_time()
        seconds = render_view(view, model, camera, a.samples, a.out)
        write_truth(a.out)
        print("view %s rendered in %.1f s wall, %.1f s CPU for the whole view (in_seed_range %s, "
              "finish %s, bore %s)" % (vid, seconds, time.process_time() - c0,
                                       view["in_seed_range"], view["rim"]["finish"],
                                       view["bore"]["kind"]), flush=True)
    write_truth(a.out)
    if a.pack:
        for name in os.listdir(a.out):
            if re.fullmatch(r"v\d{4}\.json", name):
                os.remove(os.path.join(a.out, name))


if __name__ == "__main__":
    main()
