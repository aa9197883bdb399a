#!/usr/bin/env python3
"""Writes the small model files of the import-fidelity tests (tests/core/importfidelity_test.cpp,
docs/models.md "Test files"): python3 make-fidelity-models.py in this folder."""

def cube_obj(side, comment):
    h = side / 2
    v = [(x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
    # quads counter-clockwise seen from outside; vertex i = 4x + 2y + z (0/1 per axis), 1-based
    quads = [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]
    lines = [f"# {comment}", "# no normals: the importer makes them (30 degree crease: flat faces)", "o cube"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in v]
    lines += ["f " + " ".join(map(str, q)) for q in quads]
    return "\n".join(lines) + "\n"

def write(name, text):
    with open(name, "w", newline="\n") as f:
        f.write(text)

write("cube-1m.obj", cube_obj(1.0, "cube of side 1 (a metre), centred at the origin"))
write("cube-1mm.obj", cube_obj(0.001, "cube-1m.obj scaled by 0.001: a 1 mm cube"))
write("cube-1km.obj", cube_obj(1000.0, "cube-1m.obj scaled by 1000"))

# The same cube as one shared vertex per corner (8 vertices, 6 quads): what a PLY exporter or
# Blender's default cube gives. Without a crease angle its normals would point along diagonals.
h = 0.5
ply = ["ply", "format ascii 1.0", "comment cube of side 1, 8 shared corners, no normals",
       "element vertex 8", "property float x", "property float y", "property float z",
       "element face 6", "property list uchar int vertex_indices", "end_header"]
ply += [f"{x:g} {y:g} {z:g}" for x in (-h, h) for y in (-h, h) for z in (-h, h)]
ply += ["4 " + " ".join(str(i - 1) for i in q)
        for q in [(1, 2, 4, 3), (5, 7, 8, 6), (1, 5, 6, 2), (3, 4, 8, 7), (1, 3, 7, 5), (2, 6, 8, 4)]]
write("cube-shared.ply", "\n".join(ply) + "\n")

# glTF 1.0 with the number 1 as asset.version (the specification asks for a string; Assimp's
# glTF 1 reader takes either): the tetrahedron of tetra.gltf, no translation.
import base64, struct
V = [(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)]
F = [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)]
data = b"".join(struct.pack("<3f", *p) for p in V) + b"".join(struct.pack("<3H", *f) for f in F)
import json
gltf1 = {
    "asset": {"version": 1, "generator": "tests/data/models/make-fidelity-models.py"},
    "scene": "scene0",
    "scenes": {"scene0": {"nodes": ["tetra"]}},
    "nodes": {"tetra": {"meshes": ["mesh0"]}},
    "meshes": {"mesh0": {"primitives": [{"attributes": {"POSITION": "positions"}, "indices": "indices",
                                         "mode": 4}]}},
    "buffers": {"buffer0": {"byteLength": len(data), "type": "arraybuffer",
                            "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}},
    "bufferViews": {"vertexView": {"buffer": "buffer0", "byteOffset": 0, "byteLength": 48, "target": 34962},
                    "indexView": {"buffer": "buffer0", "byteOffset": 48, "byteLength": 24, "target": 34963}},
    "accessors": {"positions": {"bufferView": "vertexView", "byteOffset": 0, "byteStride": 12,
                                "componentType": 5126, "count": 4, "type": "VEC3",
                                "min": [-1, -1, -1], "max": [1, 1, 1]},
                  "indices": {"bufferView": "indexView", "byteOffset": 0, "componentType": 5123,
                              "count": 12, "type": "SCALAR"}},
}
write("tetra-gltf1-numeric-version.gltf", json.dumps(gltf1, indent=1) + "\n")

# Up axes said by the file: tetra.dae with <up_axis>Z_UP</up_axis>, tetra.fbx with UpAxis 2.
write("tetra-zup.dae", open("tetra.dae").read().replace("<up_axis>Y_UP</up_axis>", "<up_axis>Z_UP</up_axis>"))
fbx = open("tetra.fbx").read()
assert '"UpAxis", "int", "Integer", "", 1' in fbx
write("tetra-zup.fbx", fbx.replace('"UpAxis", "int", "Integer", "", 1', '"UpAxis", "int", "Integer", "", 2'))

# An OpenGEX file whose structure OpenDDL's parser cannot make a node of: Assimp's reader finds
# no mesh, and its parser prints "nullptr returned by creating DDLNode." on std::cerr.
write("no-node.ogex", 'GeometryNode { Name {string {"x"}} }\n}}}\n')
