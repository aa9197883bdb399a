"""peerscenes: our phong-scene v1 files (CONTRACT §2, §4, §5) translated for the peer renderers
of docs/performance.md ("Peer anchors"), and the image files they exchange. Standard library only
(any python3; the Blender side runs inside Blender's own Python).

  load_scene(path)          -> the scene as a dict, materials resolved, defaults filled in
  blender_script(scene, W, H) -> a Blender Python script that builds the scene for Cycles;
                               run it as `blender -b --factory-startup --python S -- SAMPLES SEED OUT.pfm`
  pov_scene(scene, W, H, ...) -> a POV-Ray 3.7 scene (area_light; radiosity when asked)
  read_pfm / write_pfm / read_png / read_ppm -> (W, H, list of floats rgb row-major top row first)
  rmse(a, b), mean(a)

Conventions (derived from CONTRACT §1, §4, §5; docs/performance.md "How the scenes match"):
- Our point light with attenuation [1, 0, 0] adds k_d ⊙ I (n·l) V to the radiance leaving a
  diffuse point: for the Lambertian BRDF k_d/π that is an irradiance E = π I (n·l), the same at
  every distance. A physical point light of radiant intensity J (W/sr) gives E = J (n·l)/d², and
  Cycles' point light of power P watts has J = P/(4π). So P = 4π² I, with the Light Falloff
  node's "Constant" output (strength × d²) to undo 1/d²; [0, 0, c]: the quadratic output and
  P = 4π² I / c; [0, b, 0]: linear, P = 4π² I / b. POV-Ray's diffuse is pigment × light colour ×
  (n·l) with no 1/π, and its lights do not fade by default: its colour is I itself.
- k_m: Cycles adds a sharp Glossy BSDF of colour k_m to the Diffuse BSDF (Add Shader: no energy
  split, as in §5); POV-Ray: reflection k_m. An ambient light under "global" is, in §5, light
  that leaves every surface and is gathered by the others: an emission k_a ⊙ I (Cycles Emission,
  POV-Ray emission). k_s (a direct-light lobe only) has no Cycles counterpart and is left out
  there (POV-Ray's `phong` is the same lobe and keeps it).
"""

import json
import math
import os
import struct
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
    for k, o in enumerate(s.get("objects", [])):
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


# ---------------------------------------------------------------- Blender (Cycles)

BLENDER_TEMPLATE = r'''# Generated by app/bench/scripts/peerscenes.py from {source}: do not edit.
# blender -b --factory-startup --python THIS.py -- SAMPLES SEED OUT.pfm
# Builds the scene for Cycles on the CPU, renders SAMPLES samples per pixel, prints
# "seconds S" (bpy.ops.render.render only: sync, BVH, render) and writes the linear radiance as PFM.
import bpy, math, os, sys, time
from mathutils import Matrix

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
cy.transparent_max_bounces = 0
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
    ob.matrix_world = Matrix(matrix)
    ob.data.materials.clear()
    ob.data.materials.append(mat)
    ob.visible_shadow = casts
    return ob

def point_light(name, position, color, power, radius, falloff):
    ld = bpy.data.lights.new(name, type="POINT")
    ld.energy = power
    ld.color = color
    ld.shadow_soft_size = radius
    ld.cycles.max_bounces = 1024
    ld.cycles.cast_shadow = True
    ld.cycles.use_multiple_importance_sampling = True
    ld.use_nodes = True
    nt = ld.node_tree
    emission = nt.nodes["Emission"]
    lf = nt.nodes.new("ShaderNodeLightFalloff")
    lf.inputs["Strength"].default_value = 1.0
    lf.inputs["Smooth"].default_value = 0.0
    nt.links.new(lf.outputs[falloff], emission.inputs["Strength"])
    ob = bpy.data.objects.new(name, ld)
    ob.location = position
    ob.visible_camera = False  # CONTRACT §4: lights are not surfaces
    ob.visible_glossy = False  # (a mirror shows no lamp; diffuse rays may hit it: MIS, same mean)
    sc.collection.objects.link(ob)

{body}

t0 = time.perf_counter()
bpy.ops.render.render()
seconds = time.perf_counter() - t0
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
'''


def blender_script(scene, W, H, source="scene"):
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
    for k, l in enumerate(scene.get("lights", [])):
        if not l["enabled"]:
            continue
        if l["type"] == "ambient":
            ambient = [ambient[i] + _vec(l["intensity"])[i] for i in range(3)]
        elif l["type"] == "point":
            kind, a = _falloff(l, f"lights[{k}]")
            I = _vec(l["intensity"])
            peak = max(I)
            if peak <= 0:
                continue
            power = 4.0 * math.pi * math.pi * peak / a
            color = [x / peak for x in I]
            body.append(f"point_light({json.dumps(l.get('name', f'light {k}'))}, {_vec(l['position'])}, {color}, "
                        f"{power!r}, {float(l['radius'])!r}, {json.dumps(kind.capitalize())})")
        else:
            raise SceneError(f"lights[{k}]: type '{l['type']}' is not translated for Cycles (point lights only)")
    for k, o in enumerate(scene.get("objects", [])):
        g = o["geometry"]
        kind = g.get("builtin")
        if kind not in ("sphere", "plane", "cube"):
            raise SceneError(f"objects[{k}].geometry: only builtins are translated")
        m = o["material"]
        if max(m["ks"]) > 0:
            _warn(f"objects[{k}].material.ks: the direct-light highlight has no Cycles counterpart; left out")
        emission = [m["ka"][i] * ambient[i] for i in range(3)]
        body.append(f"mesh_object({json.dumps(o['name'])}, {json.dumps(kind)}, {model_matrix(o['transform'])}, "
                    f"material({json.dumps(o['name'])}, {m['kd']}, {m['km']}, {emission}), "
                    f"{bool(o['castsShadows'])})")
    env = ", ".join(repr(x) for x in ill["environment"])
    return BLENDER_TEMPLATE.format(source=source, W=W, H=H, B=B, env=env, fov=float(scene["camera"]["fovYDeg"]),
                                   cam_matrix=cam, body="\n".join(body))


# ---------------------------------------------------------------- POV-Ray 3.7

def _pv(v):
    return "<%s>" % ", ".join("%.17g" % x for x in v)


def pov_scene(scene, W, H, area_n=0, adaptive=0, radiosity=None, jitter=True, force_global=None):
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
    for k, l in enumerate(_active_lights(scene)):
        if l["type"] == "ambient":
            continue
        if l["type"] != "point":
            raise SceneError(f"lights[{k}]: type '{l['type']}' is not translated for POV-Ray (point lights only)")
        kind, a = _falloff(l, f"lights[{k}]")
        I = _vec(l["intensity"])
        fade = ""
        if kind == "constant":
            I = [x / a for x in I]
        else:
            # POV-Ray: 2 / (1 + (d / fade_distance)^fade_power); ours 1 / (b d) or 1 / (c d²) has
            # no constant part, which POV-Ray cannot express.
            raise SceneError(f"lights[{k}].attenuation: POV-Ray's fade has a constant part; only [a, 0, 0]")
        area = ""
        R = float(l["radius"])
        shadowed = glob or l["shadows"]
        if area_n > 0 and R > 0 and shadowed:
            area = " area_light %s, %s, %d, %d circular orient%s%s" % (
                _pv([2 * R, 0, 0]), _pv([0, 2 * R, 0]), area_n, area_n,
                " adaptive %d" % adaptive if adaptive > 0 else "", " jitter" if jitter else "")
        out.append("light_source { %s color rgb %s%s%s%s }" %
                   (_pv(_vec(l["position"])), _pv(I), fade, area, "" if shadowed else " shadowless"))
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
        else:
            raise SceneError(f"objects[{k}].geometry: only builtins are translated")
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
