"""Runs inside Blender (blender -b --factory-startup -P blender_mesh.py -- EXPECTED.json).
Imports sph_surface's OBJ and PLY of the same frame, checks the vertex and face counts and the
vertex bounds against what dcc_test.py read from the files, and checks that the faces' normals
(from their winding) point away from the centroid of the near-spherical blob."""

import json
import sys

import bpy
from mathutils import Vector


def check(condition, message):
    if not condition:
        raise AssertionError(message)


args = sys.argv[sys.argv.index("--") + 1:]
with open(args[0]) as f:
    expectedFiles = json.load(f)

for expected in expectedFiles:
    path = expected["path"]
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    if path.endswith(".obj"):
        # Keep the file's axes (the importer's default turns y-up into z-up).
        result = bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
    else:
        result = bpy.ops.import_mesh.ply(filepath=path)
    check(result == {"FINISHED"}, f"{path}: import returned {result}")
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    check(len(meshes) == 1, f"{path}: {len(meshes)} mesh objects imported")
    mesh = meshes[0].data
    check(len(mesh.vertices) == expected["vertices"],
          f"{path}: Blender has {len(mesh.vertices)} vertices, the file {expected['vertices']}")
    check(len(mesh.polygons) == expected["faces"],
          f"{path}: Blender has {len(mesh.polygons)} faces, the file {expected['faces']}")
    for i in range(3):
        lo = min(v.co[i] for v in mesh.vertices)
        hi = max(v.co[i] for v in mesh.vertices)
        check(abs(lo - expected["min"][i]) < 1e-5 and abs(hi - expected["max"][i]) < 1e-5,
              f"{path}: axis {i}: Blender's vertices span {lo} .. {hi}, the file's "
              f"{expected['min'][i]} .. {expected['max'][i]}")
    centroid = sum((v.co for v in mesh.vertices), Vector()) / len(mesh.vertices)
    outward = sum(1 for p in mesh.polygons if p.normal.dot(p.center - centroid) > 0.0)
    share = outward / len(mesh.polygons)
    check(share > 0.95, f"{path}: only {100 * share:.1f}% of the faces face outwards")
    print(f"dcc_blender: {path}: {len(mesh.vertices)} vertices, {len(mesh.polygons)} faces, "
          f"{100 * share:.2f}% facing outwards")
print("dcc_blender: OK")
