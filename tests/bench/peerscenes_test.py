#!/usr/bin/env python3
"""Laws of app/bench/scripts/peerscenes.py, the translator behind the Cycles and POV-Ray anchors:
a scene with a spot, a sun and a model translates for both peers without refusal, with the
values CONTRACT §1, §4 and docs/performance.md ("How the scenes match") give. Needs python3 and
`assimp` (Debian assimp-utils, in the Makefile's PACKAGES); no Blender, no POV-Ray."""
import json
import math
import os
import re
import shutil
import sys
import tempfile
import unittest

SOURCE = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "app", "bench", "scripts"))
import peerscenes as ps  # noqa: E402

MODELS = os.path.join(SOURCE, "tests", "data", "models")


def write_scene(folder, model):
    scene = {
        "format": "phong-scene", "version": 1,
        "camera": {"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45},
        "illumination": {"model": "global", "bounces": 2, "environment": [0.2, 0.3, 0.4]},
        "lights": [
            {"type": "spot", "position": [0, 3, 0], "direction": [0, -2, 0], "cutoffDeg": 30, "exponent": 8,
             "intensity": [1, 0.5, 0.25], "shadows": True, "radius": 0.1},
            {"type": "directional", "direction": [0, -1, -1], "intensity": [0.5, 0.5, 0.5], "shadows": True,
             "angularDiameterDeg": 2},
            {"type": "directional", "direction": [1, -1, 0], "intensity": [0.25, 0.25, 0.25]},
        ],
        "objects": [
            {"name": "model", "geometry": {"file": model},
             "transform": {"translate": [0, 0.5, 0], "rotateDeg": [0, 90, 0], "scale": 0.5},
             "material": {"kd": [0.5, 0.5, 0.5]}},
            {"name": "floor", "geometry": {"builtin": "plane"}, "material": {"kd": [0.7, 0.7, 0.7]}},
        ]}
    path = os.path.join(folder, "scene.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def numbers(text):
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


@unittest.skipIf(shutil.which("assimp") is None, "assimp (Debian assimp-utils) not installed")
class PeerScenes(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="peerscenes-test.")
        shutil.copy(os.path.join(MODELS, "cube-shared.ply"), self.dir)
        self.scene = ps.load_scene(write_scene(self.dir, "cube-shared.ply"))  # relative to the scene
        self.meshes = ps.PeerMeshes(os.path.join(self.dir, "work"))

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_spotSunAndModelTranslateForCyclesWithTheContractsValues(self):
        script = ps.blender_script(self.scene, 32, 24, meshes=self.meshes)
        spot = re.search(r"^point_light\(.*\)$", script, re.M).group(0)
        # P = 4π² I_max, colour I / I_max, f_spot's s = normalize(direction), cos(cutoff), exponent
        self.assertIn("[0.0, 3.0, 0.0], [1.0, 0.5, 0.25], %r, 0.1" % (4 * math.pi ** 2), spot)
        self.assertIn("([0.0, -1.0, 0.0], %r, 8.0)" % math.cos(math.radians(30)), spot)
        suns = re.findall(r"^sun_light\(.*\)$", script, re.M)
        self.assertEqual(len(suns), 2)
        self.assertIn(repr(math.pi * 0.5), suns[0])  # E = π I
        self.assertIn(repr(math.radians(2)), suns[0])
        self.assertTrue(suns[1].endswith(", 0.0)"), suns[1])  # θ = 0: a point-like sun
        self.assertRegex(script, r"transparent_max_bounces = (\d{3,})")
        self.assertIn("shadow_terminator_geometry_offset = 0.0", script)
        self.assertRegex(script, r'file_object\("model", ".*mesh-0\.json", \[\[')

    def test_spotSunAndModelTranslateForPovRayWithTheContractsValues(self):
        text = ps.pov_scene(self.scene, 32, 24, area_n=5, radiosity={}, meshes=self.meshes)
        lights = re.findall(r"^light_source .*$", text, re.M)
        self.assertEqual(len(lights), 3)
        self.assertIn("spotlight point_at <0, 2, 0> radius 30 falloff 30 tightness 8", lights[0])
        # the sun: a far light whose area light spans 2°
        far = numbers(lights[1].split("area_light")[1])[0] / 2
        self.assertAlmostEqual(far, 1e5 * math.tan(math.radians(1)), places=6)
        self.assertIn("parallel point_at <0, 0, 0>", lights[2])
        self.assertRegex(text, r'#include ".*mesh-0\.inc"')
        self.assertIn("object { PEER_MESH_0 texture", text)
        with open(self.meshes.of(self.scene["objects"][0]["geometry"])["inc"]) as f:
            inc = f.read()
        self.assertIn("face_indices { 12,", inc)
        self.assertIn("normal_vectors { 24,", inc)

    def test_aModelWithoutNormalsGetsOurImportersFlatCubeFacesNotTheExportsSharedCorners(self):
        m = self.meshes.get(os.path.join(MODELS, "cube-shared.ply"))
        with open(m["json"]) as f:
            d = json.load(f)
        self.assertEqual(len(d["positions"]), 24)  # four corners per face, as core/io/assimp gives
        for t in d["triangles"]:
            a, b, c = (d["positions"][i] for i in t)
            n = ps._norm(ps._cross(ps._sub(b, a), ps._sub(c, a)))
            for i in t:
                self.assertAlmostEqual(sum(x * y for x, y in zip(n, d["normals"][i])), 1.0, places=6)

    def test_aModelIsExportedOnceForBothPeers(self):
        ps.blender_script(self.scene, 32, 24, meshes=self.meshes)
        ps.pov_scene(self.scene, 32, 24, meshes=self.meshes)
        self.assertEqual(len(self.meshes.done), 1)


if __name__ == "__main__":
    unittest.main()
