#!/usr/bin/env python3
"""make-test-scenes.py DEFAULT.json OUTDIR — writes the scenes the before/after image comparison
(compare-images.sh, `make bench-compare`) renders: the default scene and variations that switch on every shader
feature (each light type, attenuation, cones with and without exponent, 16 lights, disabled
lights, Blinn-Phong, flat and Gouraud, sRGB, a File model, a zero-k_s object)."""
import copy
import json
import os
import sys

base = json.load(open(sys.argv[1]))
out = sys.argv[2]
os.makedirs(out, exist_ok=True)
here = os.path.dirname(os.path.abspath(__file__))
models = os.path.normpath(os.path.join(here, "..", "..", "..", "tests", "data", "models"))


def light(kind, **fields):
    l = {"type": kind, "intensity": fields.pop("intensity", [0.7, 0.7, 0.7])}
    l.update(fields)
    return l


def obj(name, geometry, translate, material, scale=(1, 1, 1), rotate=(0, 0, 0)):
    return {"name": name, "geometry": geometry,
            "transform": {"translate": list(translate), "rotateDeg": list(rotate), "scale": list(scale)},
            "material": material}


red = base["objects"][0]["material"]
gold = {"name": "gold", "ka": [0.25, 0.2, 0.07], "kd": [0.75, 0.6, 0.23], "ks": [0.63, 0.56, 0.37], "shininess": 51.2}
matte = {"name": "matte", "ka": [0.1, 0.1, 0.1], "kd": [0.2, 0.6, 0.3], "ks": [0, 0, 0], "shininess": 10}


def scene(name, lights=None, objects=None, shading=None, encoding=None, camera=None):
    s = copy.deepcopy(base)
    if lights is not None:
        s["lights"] = lights
    if objects is not None:
        s["objects"] = objects
    if shading:
        s["shading"].update(shading)
    if encoding:
        s["output"]["encoding"] = encoding
    if camera:
        s["camera"].update(camera)
    json.dump(s, open(os.path.join(out, name + ".json"), "w"), indent=1)


trio = [obj("ball", {"builtin": "sphere", "segments": 48}, (-1.1, 0, 0), red),
        obj("box", {"builtin": "cube"}, (1.1, 0, 0), gold, scale=(0.7, 0.7, 0.7), rotate=(20, 35, 0)),
        obj("floor", {"builtin": "plane"}, (0, -1, 0), matte, scale=(4, 1, 4))]
four = [light("ambient", intensity=[0.15, 0.15, 0.15]),
        light("point", position=[2, 2, 3], attenuation=[1, 0.05, 0.01]),
        light("directional", direction=[-1, -0.5, -1], intensity=[0.4, 0.3, 0.3]),
        light("spot", position=[0, 3, 1], direction=[0, -1, -0.2], cutoffDeg=35, exponent=6,
              attenuation=[1, 0, 0.05], intensity=[0.9, 0.9, 0.6])]
cam = {"eye": [0, 1.5, 5]}

scene("default")
scene("four-types", four, trio, camera=cam)
scene("four-types-blinn", four, trio, {"reflection": "blinn-phong"}, camera=cam)
scene("four-types-flat", four, trio, {"interpolation": "flat"}, camera=cam)
scene("four-types-gouraud", four, trio, {"interpolation": "gouraud"}, camera=cam)
scene("four-types-srgb", four, trio, encoding="srgb", camera=cam)
scene("spots", [light("ambient", intensity=[0.05, 0.05, 0.05]),
                light("spot", position=[-1, 3, 1], direction=[0.3, -1, -0.2], cutoffDeg=25, exponent=0),
                light("spot", position=[1, 3, 1], direction=[-0.3, -1, -0.2], cutoffDeg=120, exponent=2000),
                light("spot", position=[0, 2, 3], direction=[0, -0.5, -1], cutoffDeg=180, exponent=5)],
      trio, camera=cam)
scene("disabled", [dict(l, enabled=(i % 2 == 0)) for i, l in enumerate(four)], trio, camera=cam)
sixteen = [light("ambient", intensity=[0.02, 0.02, 0.02])]
for i in range(5):
    sixteen.append(light("point", position=[-3 + 1.5 * i, 2, 2], attenuation=[1, 0.1, 0.02], intensity=[0.3, 0.2, 0.2]))
    sixteen.append(light("directional", direction=[-1 + 0.5 * i, -1, -1], intensity=[0.1, 0.15, 0.1]))
    sixteen.append(light("spot", position=[-2 + i, 3, 1], direction=[0, -1, -0.3], cutoffDeg=20 + 10 * i,
                         exponent=i * 3, intensity=[0.3, 0.3, 0.4]))
scene("sixteen", sixteen, trio, camera=cam)
scene("model", four, [obj("tetra", {"file": os.path.join(models, "tetra.obj")}, (0, 0, 0), gold,
                          scale=(1.5, 1.5, 1.5), rotate=(10, 30, 0))] + trio[2:], camera=cam)
scene("no-lights", [], trio, camera=cam)
