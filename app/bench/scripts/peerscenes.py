"""peerscenes: our phong-scene v1 files translated for the peer renderers of the anchors, Blender
Cycles and POV-Ray 3.7, and the image files they exchange; used by gi-anchors.py and
shadow-anchor.py. Standard library only (the Blender side runs in Blender's own Python).
  load_scene(path); PeerMeshes(work): each {"file": …} model exported once through `assimp export`
  blender_script(scene, W, H, meshes=…): run as `blender -b --factory-startup --python S -- SAMPLES SEED OUT.pfm`
  pov_scene(scene, W, H, area_n, adaptive, radiosity, meshes=…): area_light; radiosity when asked
  read_pfm / write_pfm / read_png / read_ppm -> (W, H, rgb floats row-major, top row first); rmse, mean
How each light, material and model is matched, and what still differs: app/bench/README.md.
"""

import json
import math
import os
import shutil
import struct
import subprocess
import tempfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
MATERIALS_CSV = os.path.join(HERE, "..", "..", "..", "core", "data", "classic-materials.csv")


class SceneError(Exception):
    pass


# ---------------------------------------------------------------- scene

def _library():
    lib = {}
    with open(MATERIALS_CSV) as f:
        header = f.readline()
        if not header.startswith("name,ka_r"):
            raise SceneError(MATERIALS_CSV + ": unexpected header")
        for line in f:
            p = line.strip().split(",")
            if len(p) < 11:
                continue
            v = [float(x) for x in p[1:11]]
            lib[p[0]] = {"name": p[0], "ka": v[0:3], "kd": v[3:6], "ks": v[6:9], "shininess": v[9]}
    return lib


def _vec(x, n=3):
    if isinstance(x, (int, float)):
        return [float(x)] * n
    return [float(c) for c in x]


def load_scene(path):
    with open(path) as f:
        s = json.load(f)
    lib = None
    folder = os.path.dirname(os.path.abspath(path))
    for k, o in enumerate(s.get("objects", [])):
        g = o.get("geometry", {})
        if "file" in g:  # CONTRACT §2: relative to the scene file's folder
            g["path"] = os.path.normpath(os.path.join(folder, g["file"]))
        m = o.get("material")
        if isinstance(m, str):
            lib = lib or _library()
            if m not in lib:
                raise SceneError(f"{path}: objects[{k}].material: '{m}' is not in the built-in library")
            o["material"] = dict(lib[m])
        m = o["material"]
        for key in ("ka", "kd", "ks", "km"):
            m[key] = _vec(m.get(key, [0, 0, 0]))
        m.setdefault("shininess", 0.0)
        t = o.setdefault("transform", {})
        t["translate"] = _vec(t.get("translate", [0, 0, 0]))
        t["rotateDeg"] = _vec(t.get("rotateDeg", [0, 0, 0]))
        t["scale"] = _vec(t.get("scale", [1, 1, 1]))
        o.setdefault("castsShadows", True)
        o["name"] = o.get("name", f"object {k}")
    for l in s.get("lights", []):
        l.setdefault("enabled", True)
        l["attenuation"] = _vec(l.get("attenuation", [1, 0, 0]))
        l.setdefault("radius", 0.0)
        l.setdefault("shadows", False)
        l.setdefault("cutoffDeg", 180.0)
        l.setdefault("exponent", 0.0)
        l.setdefault("angularDiameterDeg", 0.0)
    ill = s.setdefault("illumination", {})
    ill.setdefault("model", "local")
    ill.setdefault("bounces", 4)
    ill["environment"] = _vec(ill.get("environment", [0, 0, 0]))
    s["background"] = _vec(s.get("background", [0, 0, 0]))
    s.setdefault("output", {}).setdefault("encoding", "direct")
    s.setdefault("shading", {}).setdefault("reflection", "phong")
    return s


def _sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _norm(a):
    n = math.sqrt(sum(x * x for x in a))
    return [x / n for x in a]


def camera_frame(scene):
    """(eye, forward, right, up) of CONTRACT §2's look-at camera, unit vectors."""
    c = scene["camera"]
    eye, target, up = _vec(c["eye"]), _vec(c["target"]), _vec(c["up"])
    f = _norm(_sub(target, eye))
    r = _norm(_cross(f, up))
    u = _cross(r, f)
    return eye, f, r, u


def _matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def model_matrix(t):
    """M = T · Rz · Ry · Rx · S (CONTRACT §2), 4×4 row-major, column vectors."""
    rx, ry, rz = (math.radians(a) for a in t["rotateDeg"])
    T = [[1, 0, 0, t["translate"][0]], [0, 1, 0, t["translate"][1]], [0, 0, 1, t["translate"][2]], [0, 0, 0, 1]]
    Rx = [[1, 0, 0, 0], [0, math.cos(rx), -math.sin(rx), 0], [0, math.sin(rx), math.cos(rx), 0], [0, 0, 0, 1]]
    Ry = [[math.cos(ry), 0, math.sin(ry), 0], [0, 1, 0, 0], [-math.sin(ry), 0, math.cos(ry), 0], [0, 0, 0, 1]]
    Rz = [[math.cos(rz), -math.sin(rz), 0, 0], [math.sin(rz), math.cos(rz), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    S = [[t["scale"][0], 0, 0, 0], [0, t["scale"][1], 0, 0], [0, 0, t["scale"][2], 0], [0, 0, 0, 1]]
    return _matmul(_matmul(_matmul(_matmul(T, Rz), Ry), Rx), S)


def _falloff(light, path_hint="lights"):
    a, b, c = light["attenuation"]
    nonzero = [x > 0 for x in (a, b, c)]
    if sum(nonzero) != 1:
        raise SceneError(f"{path_hint}.attenuation {light['attenuation']}: only one non-zero part is translated")
    return ("constant", a) if a > 0 else ("linear", b) if b > 0 else ("quadratic", c)


def _active_lights(scene):
    return [l for l in scene.get("lights", []) if l["enabled"]]


_WARNED = set()


def _warn(msg):
    """Once per message and process."""
    import sys
    if msg not in _WARNED:
        _WARNED.add(msg)
        print("peerscenes: " + msg, file=sys.stderr)


# ---------------------------------------------------------------- models

def _smooth_normals(positions, triangles, crease_deg):
    """Assimp's GenSmoothNormals on corners of their own, as our importer runs it, then joined:
    each corner gets the normalised sum of the unit normals of the triangles at its position
    within crease_deg of its own triangle's. -> (positions, normals, triangles)."""
    limit = math.cos(math.radians(min(max(crease_deg, 0.0), 175.0)))
    face, at = [], {}
    for k, t in enumerate(triangles):
        a, b, c = (positions[i] for i in t)
        n = _cross(_sub(b, a), _sub(c, a))
        ln = math.sqrt(sum(x * x for x in n))
        face.append([x / ln for x in n] if ln > 0 else [0.0, 0.0, 0.0])
        for i in t:
            at.setdefault(tuple(positions[i]), []).append(k)
    out_p, out_n, index, out_t = [], [], {}, []
    for k, t in enumerate(triangles):
        tri = []
        for i in t:
            s = [0.0, 0.0, 0.0]
            for f in at[tuple(positions[i])]:
                if sum(face[f][j] * face[k][j] for j in range(3)) >= limit:
                    s = [s[j] + face[f][j] for j in range(3)]
            ln = math.sqrt(sum(x * x for x in s)) or 1.0
            n = [x / ln for x in s]
            key = (tuple(positions[i]), tuple(round(x, 9) for x in n))
            if key not in index:
                index[key] = len(out_p)
                out_p.append(list(positions[i]))
                out_n.append(n)
            tri.append(index[key])
        out_t.append(tri)
    return out_p, out_n, out_t


def read_obj(path):
    """(positions, normals, triangles) of an OBJ's `v`, `vn` and triangular `f` records, one
    vertex per distinct (v, vn) pair; normals None when the file has none."""
    v, vn, verts, index, tris = [], [], [], {}, []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                v.append([float(x) for x in p[1:4]])
            elif p[0] == "vn":
                vn.append([float(x) for x in p[1:4]])
            elif p[0] == "f" and len(p) == 4:
                tri = []
                for c in p[1:]:
                    parts = c.split("/")
                    key = (int(parts[0]), int(parts[2]) if len(parts) > 2 and parts[2] else 0)
                    if key not in index:
                        index[key] = len(verts)
                        verts.append(key)
                    tri.append(index[key])
                if len(set(tri)) == 3:
                    tris.append(tri)
    positions = [v[a - 1 if a > 0 else a] for a, _ in verts]
    if any(n == 0 for _, n in verts):
        return positions, None, tris
    return positions, [vn[n - 1 if n > 0 else n] for _, n in verts], tris


class PeerMeshes:
    """Each model file of a scene exported once through `assimp export` (Debian assimp-utils)
    into WORK, and written there as JSON for the Blender script and as a POV-Ray mesh2 include."""

    def __init__(self, work=None):
        self.work = work or tempfile.mkdtemp(prefix="peerscenes.")
        os.makedirs(self.work, exist_ok=True)
        self.done = {}

    def of(self, geometry):
        """The exported model of a loaded scene's {"file": …} geometry."""
        return self.get(geometry["path"], float(geometry.get("creaseAngleDeg", 30.0)))

    def get(self, path, crease_deg=30.0):
        """The exported model of PATH, normals made with crease_deg where the file has none."""
        if (path, crease_deg) in self.done:
            return self.done[(path, crease_deg)]
        if shutil.which("assimp") is None:
            raise SceneError("assimp not found (Debian package assimp-utils)")
        k = len(self.done)
        obj = os.path.join(self.work, f"mesh-{k}.obj")
        # Our importer's steps (core/io/assimp): -ptv pre-transformed vertices, -tri, -jiv.
        p = subprocess.run(["assimp", "export", path, obj, "-ptv", "-tri", "-jiv"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0 or not os.path.exists(obj):
            raise SceneError(f"{path}: assimp export failed: {p.stdout.strip()[-300:]}")
        positions, normals, tris = read_obj(obj)
        if not tris:
            raise SceneError(f"{path}: no triangles")
        # Where the file has no normals, the command line's export makes them on the shared
        # vertices (a PLY cube's corner keeps one face's normal); ours are made per corner.
        dump = os.path.join(self.work, f"mesh-{k}.xml")
        subprocess.run(["assimp", "dump", path, dump], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(dump, errors="replace") as f:
            has_normals = "<normals" in f.read().lower()
        if normals is None or not has_normals:
            positions, normals, tris = _smooth_normals(positions, tris, crease_deg)
        base = os.path.join(self.work, f"mesh-{k}")
        with open(base + ".json", "w") as f:
            json.dump({"positions": positions, "normals": normals, "triangles": tris}, f)
        name = f"PEER_MESH_{k}"
        with open(base + ".inc", "w") as f:
            f.write(f"#declare {name} = mesh2 {{\n vertex_vectors {{ {len(positions)},\n")
            f.write(",\n".join(_pv(x) for x in positions))
            f.write(f"\n }}\n normal_vectors {{ {len(normals)},\n")
            f.write(",\n".join(_pv(x) for x in normals))
            f.write(f"\n }}\n face_indices {{ {len(tris)},\n")
            f.write(",\n".join("<%d, %d, %d>" % tuple(t) for t in tris))
            f.write("\n }\n}\n")
        self.done[(path, crease_deg)] = {"json": base + ".json", "inc": base + ".inc", "pov_name": name,
                           "vertices": len(positions), "triangles": len(tris)}
        return self.done[(path, crease_deg)]


def _meshes_for(scene, meshes):
    if meshes is None and any("path" in o["geometry"] for o in scene.get("objects", [])):
        meshes = PeerMeshes()
    return meshes


# ---------------------------------------------------------------- Blender (Cycles)

BLENDER_TEMPLATE = r'''# Generated by app/bench/scripts/peerscenes.py from {source}: do not edit.
# blender -b --factory-startup --python THIS.py -- SAMPLES SEED OUT.pfm
# Builds the scene for Cycles on the CPU, renders SAMPLES samples per pixel, prints "seconds S"
# and "cpu_seconds C" (bpy.ops.render.render only: sync, BVH, render; C all threads' CPU time)
# and writes the linear radiance as PFM.
import bpy, json, math, os, sys, time
from mathutils import Matrix, Vector

args = sys.argv[sys.argv.index("--") + 1:]
samples, seed, out = int(args[0]), int(args[1]), args[2]
W, H, B = {W}, {H}, {B}
bpy.ops.wm.read_factory_settings(use_empty=True)
sc = bpy.context.scene
sc.render.engine = "CYCLES"
cy = sc.cycles
cy.device = "CPU"
cy.samples = samples
cy.use_adaptive_sampling = False
cy.use_denoising = False
cy.seed = seed
cy.max_bounces = B
cy.diffuse_bounces = B
cy.glossy_bounces = B
cy.transmission_bounces = 0
cy.volume_bounces = 0
# A ray that meets a lamp goes on as a transparent bounce: with too few, mirror rays towards a
# lamp and diffuse paths through it would end black.
cy.transparent_max_bounces = 1024
cy.sample_clamp_direct = 0.0
cy.sample_clamp_indirect = 0.0
cy.light_sampling_threshold = 0.0
cy.blur_glossy = 0.0
cy.caustics_reflective = True
cy.caustics_refractive = True
cy.pixel_filter_type = "BOX"
cy.filter_width = 1.0
sc.render.film_transparent = False
sc.render.use_persistent_data = False
sc.render.threads_mode = "AUTO"
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = W, H, 100
sc.render.pixel_aspect_x = sc.render.pixel_aspect_y = 1.0
sc.view_settings.view_transform = "Standard"
sc.view_settings.look = "None"
sc.view_settings.exposure = 0.0
sc.view_settings.gamma = 1.0
sc.render.image_settings.file_format = "OPEN_EXR"
sc.render.image_settings.color_depth = "32"
sc.render.image_settings.exr_codec = "NONE"

world = bpy.data.worlds.new("environment")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = ({env}, 1.0)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
sc.world = world

cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians({fov})
cam_data.clip_start, cam_data.clip_end = 1e-3, 1e4
cam = bpy.data.objects.new("camera", cam_data)
cam.matrix_world = Matrix({cam_matrix})
sc.collection.objects.link(cam)
sc.camera = cam

def material(name, kd, km, emission):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    d = nt.nodes.new("ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (*kd, 1.0)
    d.inputs["Roughness"].default_value = 0.0
    shader = d.outputs["BSDF"]
    if max(km) > 0.0:
        g = nt.nodes.new("ShaderNodeBsdfGlossy")
        g.distribution = "SHARP"
        g.inputs["Color"].default_value = (*km, 1.0)
        add = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(shader, add.inputs[0])
        nt.links.new(g.outputs["BSDF"], add.inputs[1])
        shader = add.outputs["Shader"]
    if max(emission) > 0.0:
        e = nt.nodes.new("ShaderNodeEmission")
        e.inputs["Color"].default_value = (*emission, 1.0)
        e.inputs["Strength"].default_value = 1.0
        add = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(shader, add.inputs[0])
        nt.links.new(e.outputs["Emission"], add.inputs[1])
        shader = add.outputs["Shader"]
    nt.links.new(shader, out.inputs["Surface"])
    return m

def mesh_object(name, kind, matrix, mat, casts):
    if kind == "sphere":
        bpy.ops.mesh.primitive_uv_sphere_add(segments=256, ring_count=128, radius=1.0)
        ob = bpy.context.active_object
        bpy.ops.object.shade_smooth()
        ob.name = name
    else:
        if kind == "plane":
            v = [(-1, 0, -1), (-1, 0, 1), (1, 0, 1), (1, 0, -1)]
            f = [(0, 1, 2, 3)]
        else:
            v = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
            f = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
        me = bpy.data.meshes.new(name)
        me.from_pydata(v, [], f)
        me.update()
        ob = bpy.data.objects.new(name, me)
        sc.collection.objects.link(ob)
    return place(ob, matrix, mat, casts)

def place(ob, matrix, mat, casts):
    ob.matrix_world = Matrix(matrix)
    ob.data.materials.clear()
    ob.data.materials.append(mat)
    ob.visible_shadow = casts
    ob.cycles.shadow_terminator_geometry_offset = 0.0  # ours offsets no shadow ray
    return ob

def file_object(name, path, matrix, mat, casts):
    with open(path) as f:
        d = json.load(f)
    me = bpy.data.meshes.new(name)
    me.from_pydata(d["positions"], [], d["triangles"])
    me.update()
    me.use_auto_smooth = True  # Blender 3.4 uses custom normals only with auto smooth
    me.auto_smooth_angle = math.pi
    for p in me.polygons:
        p.use_smooth = True
    me.normals_split_custom_set_from_vertices(d["normals"])
    ob = bpy.data.objects.new(name, me)
    sc.collection.objects.link(ob)
    return place(ob, matrix, mat, casts)

def hide_lamp(ob):
    ob.visible_camera = False  # CONTRACT §4: lights are not surfaces
    ob.visible_glossy = False  # (a mirror shows no lamp; diffuse rays may hit it: MIS, same mean)
    sc.collection.objects.link(ob)

def math_node(nt, op, a, b):
    m = nt.nodes.new("ShaderNodeMath")
    m.operation = op
    for k, x in enumerate((a, b)):
        if isinstance(x, float):
            m.inputs[k].default_value = x
        else:
            nt.links.new(x, m.inputs[k])
    return m.outputs["Value"]

def lamp(name, kind, color, energy):
    ld = bpy.data.lights.new(name, type=kind)
    ld.energy = energy
    ld.color = color
    ld.cycles.max_bounces = 1024
    ld.cycles.cast_shadow = True
    ld.cycles.use_multiple_importance_sampling = True
    return ld

def point_light(name, position, color, power, radius, falloff, spot=None):
    ld = lamp(name, "POINT", color, power)
    ld.shadow_soft_size = radius
    ld.use_nodes = True
    nt = ld.node_tree
    emission = nt.nodes["Emission"]
    lf = nt.nodes.new("ShaderNodeLightFalloff")
    lf.inputs["Strength"].default_value = 1.0
    lf.inputs["Smooth"].default_value = 0.0
    strength = lf.outputs[falloff]
    if spot is not None:
        # CONTRACT §1 f_spot: [cosγ >= cos(cutoff)] · max(cosγ, 0)^exponent, cosγ = (−l)·s; a
        # point light's Texture Coordinate "Normal" is the direction from the lamp, −l.
        s, cos_cutoff, exponent = spot
        dot = nt.nodes.new("ShaderNodeVectorMath")
        dot.operation = "DOT_PRODUCT"
        nt.links.new(nt.nodes.new("ShaderNodeTexCoord").outputs["Normal"], dot.inputs[0])
        dot.inputs[1].default_value = s
        cos_g = dot.outputs["Value"]
        cone = math_node(nt, "GREATER_THAN", cos_g, cos_cutoff)
        lobe = math_node(nt, "POWER", math_node(nt, "MAXIMUM", cos_g, 0.0), exponent)
        strength = math_node(nt, "MULTIPLY", math_node(nt, "MULTIPLY", cone, lobe), strength)
    nt.links.new(strength, emission.inputs["Strength"])
    ob = bpy.data.objects.new(name, ld)
    ob.location = position
    hide_lamp(ob)

def sun_light(name, direction, color, strength, angle):
    ld = lamp(name, "SUN", color, strength)
    ld.angle = angle
    ob = bpy.data.objects.new(name, ld)
    ob.rotation_euler = Vector(direction).to_track_quat("-Z", "Y").to_euler()  # a sun shines along -Z
    hide_lamp(ob)

{body}

t0, c0 = time.perf_counter(), time.process_time()
bpy.ops.render.render()
seconds, cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
exr = out + ".exr"
bpy.data.images["Render Result"].save_render(exr)
img = bpy.data.images.load(exr)
px = img.pixels[:]
import struct
tmp = out + ".tmp"
with open(tmp, "wb") as f:
    f.write(b"PF\n%d %d\n-1.0\n" % (W, H))
    rgb = [px[k] for k in range(len(px)) if k % 4 != 3]
    f.write(struct.pack("<%df" % len(rgb), *rgb))
os.replace(tmp, out)
os.remove(exr)
print("seconds %.6f" % seconds, flush=True)
print("cpu_seconds %.6f" % cpu_seconds, flush=True)
'''


def blender_script(scene, W, H, source="scene", meshes=None):
    ill = scene["illumination"]
    if ill["model"] != "global":
        _warn("the scene's illumination.model is local: Cycles renders it as global with its bounces")
    B = int(ill["bounces"])
    eye, f, r, u = camera_frame(scene)
    back = [-x for x in f]
    cam = [[r[0], u[0], back[0], eye[0]], [r[1], u[1], back[1], eye[1]], [r[2], u[2], back[2], eye[2]], [0, 0, 0, 1]]
    if max(scene["background"]) > 0 and scene["background"] != ill["environment"]:
        _warn("background differs from environment: Cycles shows the environment behind the objects")
    ambient = [0.0, 0.0, 0.0]
    body = []
    meshes = _meshes_for(scene, meshes)
    for k, l in enumerate(scene.get("lights", [])):
        if not l["enabled"]:
            continue
        name = json.dumps(l.get("name", f"light {k}"))
        I = _vec(l.get("intensity", [0, 0, 0]))
        peak = max(I)
        if l["type"] == "ambient":
            ambient = [ambient[i] + I[i] for i in range(3)]
        elif peak <= 0:
            continue
        elif l["type"] in ("point", "spot"):
            kind, a = _falloff(l, f"lights[{k}]")
            power = 4.0 * math.pi * math.pi * peak / a
            color = [x / peak for x in I]
            spot = None
            if l["type"] == "spot" and float(l["cutoffDeg"]) < 180.0:
                spot = (_norm(_vec(l["direction"])), math.cos(math.radians(float(l["cutoffDeg"]))),
                        float(l["exponent"]))
            body.append(f"point_light({name}, {_vec(l['position'])}, {color}, {power!r}, "
                        f"{float(l['radius'])!r}, {json.dumps(kind.capitalize())}, {spot!r})")
        elif l["type"] == "directional":
            # E = π I on a surface facing the light (see the module's conventions)
            body.append(f"sun_light({name}, {_norm(_vec(l['direction']))}, {[x / peak for x in I]}, "
                        f"{math.pi * peak!r}, {math.radians(float(l['angularDiameterDeg']))!r})")
        else:
            raise SceneError(f"lights[{k}]: type '{l['type']}' is not translated for Cycles")
    for k, o in enumerate(scene.get("objects", [])):
        g = o["geometry"]
        kind = g.get("builtin")
        if kind not in ("sphere", "plane", "cube") and "path" not in g:
            raise SceneError(f"objects[{k}].geometry: neither a builtin nor a file")
        m = o["material"]
        if max(m["ks"]) > 0:
            _warn(f"objects[{k}].material.ks: the direct-light highlight has no Cycles counterpart; left out")
        emission = [m["ka"][i] * ambient[i] for i in range(3)]
        mat = f"material({json.dumps(o['name'])}, {m['kd']}, {m['km']}, {emission})"
        if kind is None:
            body.append(f"file_object({json.dumps(o['name'])}, {json.dumps(meshes.of(g)['json'])}, "
                        f"{model_matrix(o['transform'])}, {mat}, {bool(o['castsShadows'])})")
        else:
            body.append(f"mesh_object({json.dumps(o['name'])}, {json.dumps(kind)}, {model_matrix(o['transform'])}, "
                        f"{mat}, {bool(o['castsShadows'])})")
    env = ", ".join(repr(x) for x in ill["environment"])
    return BLENDER_TEMPLATE.format(source=source, W=W, H=H, B=B, env=env, fov=float(scene["camera"]["fovYDeg"]),
                                   cam_matrix=cam, body="\n".join(body))


# ---------------------------------------------------------------- POV-Ray 3.7

def _pv(v):
    return "<%s>" % ", ".join("%.17g" % x for x in v)


def pov_scene(scene, W, H, area_n=0, adaptive=0, radiosity=None, jitter=True, meshes=None):
    """POV-Ray 3.7 text. area_n: the area_light grid (n × n, circular, oriented to face each
    point); 0 leaves the light a point light. radiosity: None (the local model, §1 and §4), or a
    dict of radiosity settings (count, error_bound, pretrace_end, nearest_count, ...): the
    global model, recursion_limit = bounces."""
    glob = radiosity is not None
    eye, f, r, u = camera_frame(scene)
    t = 2.0 * math.tan(math.radians(float(scene["camera"]["fovYDeg"])) / 2.0)
    aspect = W / H
    B = int(scene["illumination"]["bounces"])
    out = ["// Generated by app/bench/scripts/peerscenes.py: do not edit.", "#version 3.7;"]
    ambient = [0.0, 0.0, 0.0]
    for l in _active_lights(scene):
        if l["type"] == "ambient":
            ambient = [ambient[i] + _vec(l["intensity"])[i] for i in range(3)]
    gs = ["assumed_gamma 1.0", "max_trace_level %d" % max(5, B + 2)]
    if glob:
        rs = dict(pretrace_start=0.08, pretrace_end=0.01, count=200, nearest_count=10, error_bound=0.5,
                  low_error_factor=0.5, minimum_reuse=0.015, gray_threshold=0.0, brightness=1.0, adc_bailout=0.005)
        rs.update(radiosity)
        body = " ".join(f"{k} {v}" for k, v in rs.items())
        gs.append("radiosity { %s recursion_limit %d normal off media off always_sample off }" % (body, min(B, 20)))
        gs.append("ambient_light rgb 0")
    else:
        gs.append("ambient_light rgb %s" % _pv(ambient))
    out.append("global_settings { %s }" % " ".join(gs))
    bg = scene["illumination"]["environment"] if glob else scene["background"]
    out.append("background { rgb %s }" % _pv(bg))
    out.append("camera { perspective location %s direction %s right %s up %s }" %
               (_pv(eye), _pv(f), _pv([x * t * aspect for x in r]), _pv([x * t for x in u])))
    meshes = _meshes_for(scene, meshes)
    for o in scene.get("objects", []):
        if "path" in o["geometry"]:
            g = o["geometry"]
            out.append('#include "%s"' % meshes.of(g)["inc"])
    for k, l in enumerate(_active_lights(scene)):
        if l["type"] == "ambient":
            continue
        I = _vec(l["intensity"])
        kind = "directional"
        if l["type"] in ("point", "spot"):
            kind, a = _falloff(l, f"lights[{k}]")
            if kind != "constant":
                # POV-Ray: 2 / (1 + (d / fade_distance)^fade_power); ours 1 / (b d) or 1 / (c d²) has
                # no constant part, which POV-Ray cannot express.
                raise SceneError(f"lights[{k}].attenuation: POV-Ray's fade has a constant part; only [a, 0, 0]")
            I = [x / a for x in I]
            position, R, kind_text = _vec(l["position"]), float(l["radius"]), ""
            if l["type"] == "spot" and float(l["cutoffDeg"]) < 180.0:
                c = float(l["cutoffDeg"])
                if c > 90.0:
                    _warn(f"lights[{k}]: POV-Ray's spotlight is dark beyond 90°; cutoffDeg {c} is not kept there")
                kind_text = " spotlight point_at %s radius %.17g falloff %.17g tightness %.17g" % (
                    _pv([position[i] + _norm(_vec(l["direction"]))[i] for i in range(3)]), c, c, float(l["exponent"]))
        elif l["type"] == "directional":
            d = _norm(_vec(l["direction"]))
            theta = math.radians(float(l["angularDiameterDeg"]))
            far = 1e5
            position = [-far * x for x in d]
            R = far * math.tan(theta / 2.0)
            # θ = 0: a parallel light (its rays are exact); θ > 0: a far light whose area_light
            # spans θ (l is off by at most the scene's size / 1e5 rad).
            kind_text = "" if theta > 0 else " parallel point_at <0, 0, 0>"
        else:
            raise SceneError(f"lights[{k}]: type '{l['type']}' is not translated for POV-Ray")
        area = ""
        shadowed = glob or l["shadows"]
        if area_n > 0 and R > 0 and shadowed:
            area = " area_light %s, %s, %d, %d circular orient%s%s" % (
                _pv([2 * R, 0, 0]), _pv([0, 2 * R, 0]), area_n, area_n,
                " adaptive %d" % adaptive if adaptive > 0 else "", " jitter" if jitter else "")
        out.append("light_source { %s color rgb %s%s%s%s }" %
                   (_pv(position), _pv(I), kind_text, area, "" if shadowed else " shadowless"))
    refl = scene["shading"]["reflection"]
    for k, o in enumerate(scene.get("objects", [])):
        g = o["geometry"]
        kind = g.get("builtin")
        if kind == "sphere":
            shape = "sphere { <0, 0, 0>, 1"
        elif kind == "cube":
            shape = "box { <-1, -1, -1>, <1, 1, 1>"
        elif kind == "plane":
            shape = ("mesh { triangle { <-1, 0, -1>, <1, 0, -1>, <1, 0, 1> } "
                     "triangle { <-1, 0, -1>, <1, 0, 1>, <-1, 0, 1> }")
        elif "path" in g:
            shape = "object { %s" % meshes.of(g)["pov_name"]
        else:
            raise SceneError(f"objects[{k}].geometry: neither a builtin nor a file")
        m = o["material"]
        kd, ka, ks, km = m["kd"], m["ka"], m["ks"], m["km"]
        fin = ["diffuse 1", "brilliance 1", "specular 0", "phong 0", "crand 0"]
        if glob:
            fin.append("ambient 0")
            fin.append("emission rgb %s" % _pv([(ka[i] * ambient[i] / kd[i]) if kd[i] > 0 else 0 for i in range(3)]))
        else:
            # POV-Ray's ambient term is pigment × ambient × ambient_light: ambient = ka / kd.
            if any(ka[i] > 0 and kd[i] <= 0 for i in range(3)):
                raise SceneError(f"objects[{k}].material: ka > 0 where kd = 0 has no POV-Ray ambient")
            fin.append("ambient rgb %s" % _pv([ka[i] / kd[i] if kd[i] > 0 else 0 for i in range(3)]))
        if max(ks) > 0:
            if max(ks) - min(ks) > 1e-9:
                _warn(f"objects[{k}].material.ks: POV-Ray's highlight is grey; using the mean")
            amount = sum(ks) / 3.0
            if refl == "phong":
                fin[3] = "phong %.9g phong_size %.9g" % (amount, max(float(m["shininess"]), 1e-6))
            else:
                _warn(f"objects[{k}]: blinn-phong is POV-Ray's specular with roughness 1/alpha")
                fin[2] = "specular %.9g roughness %.9g" % (amount, 1.0 / max(float(m["shininess"]), 1e-6))
        if max(km) > 0:
            fin.append("reflection { rgb %s }" % _pv(km))
        M = model_matrix(o["transform"])
        mat = ", ".join("%.9g" % M[i][j] for j in range(4) for i in range(3))
        out.append("%s texture { pigment { rgb %s } finish { %s } } matrix <%s>%s }" %
                   (shape, _pv(kd), " ".join(fin), mat, "" if o["castsShadows"] else " no_shadow"))
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- images

def write_pfm(path, w, h, rgb):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        for j in range(h - 1, -1, -1):
            f.write(struct.pack("<%df" % (3 * w), *rgb[3 * w * j:3 * w * (j + 1)]))
    os.replace(tmp, path)


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(b"\n", 3)
    if parts[0] != b"PF":
        raise ValueError(path + ": not a colour PFM")
    w, h = (int(x) for x in parts[1].split())
    scale = float(parts[2])
    fmt = ("<" if scale < 0 else ">") + "%df" % (3 * w * h)
    vals = struct.unpack(fmt, parts[3][:12 * w * h])
    rows = [vals[3 * w * j:3 * w * (j + 1)] for j in range(h)]
    rgb = []
    for row in reversed(rows):
        rgb.extend(row)
    return w, h, rgb


def read_ppm(path):
    """Binary P6, 8 or 16 bits: values / maxval."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1
    if fields[0] != b"P6":
        raise ValueError(path + ": not a binary PPM")
    w, h, mx = int(fields[1]), int(fields[2]), int(fields[3])
    n = 3 * w * h
    vals = struct.unpack(">%dH" % n, data[pos:pos + 2 * n]) if mx > 255 else data[pos:pos + n]
    return w, h, [v / mx for v in vals]


def read_png(path):
    """8/16-bit RGB or RGBA, non-interlaced: rgb values / maxval (alpha dropped)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat = 8, b""
    while pos < len(data):
        n, = struct.unpack(">I", data[pos:pos + 4])
        typ = data[pos + 4:pos + 8]
        chunk = data[pos + 8:pos + 8 + n]
        if typ == b"IHDR":
            w, h, depth, ctype, _, _, inter = struct.unpack(">IIBBBBB", chunk)
        elif typ == b"IDAT":
            idat += chunk
        pos += 12 + n
    if ctype not in (2, 6) or depth not in (8, 16) or inter:
        raise ValueError(path + ": only 8/16-bit RGB(A) non-interlaced PNG")
    ch = 3 if ctype == 2 else 4
    bpp = ch * depth // 8
    stride = w * bpp
    raw = zlib.decompress(idat)
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for j in range(h):
        ft = raw[j * (stride + 1)]
        line = bytearray(raw[j * (stride + 1) + 1:(j + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out[j * stride:(j + 1) * stride] = line
        prev = line
    if depth == 16:
        vals = struct.unpack(">%dH" % (len(out) // 2), bytes(out))
        mx = 65535.0
    else:
        vals = out
        mx = 255.0
    rgb = [vals[k] / mx for k in range(len(vals)) if k % ch < 3]
    return w, h, rgb


def rmse(a, b):
    if len(a) != len(b):
        raise ValueError("images of different sizes")
    return math.sqrt(sum((x - y) * (x - y) for x, y in zip(a, b)) / len(a))


def mean(a):
    return sum(a) / len(a)
