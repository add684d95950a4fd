"""Runs inside Blender (blender -b --factory-startup -P blender_obstacles.py -- EXPECTED.json).
Imports a run with a moving obstacle the way docs/dcc.md tells an artist to: the VDB frames
(File > Import > OpenVDB, sequence detection on) and the obstacle meshes <stem>_obstacles_NNNN.ply
with the script of docs/dcc.md itself (its first line replaced by this run's folder and stem).
Checks every obstacle object against the file it came from (vertex and face counts, bounds
turned z-up), that scene frame N evaluates and renders obstacle mesh N and VDB frame N and no
other, and that the paddle stands where the scene's oscillation puts it at that frame's time."""

import json
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from docs_block import runDocsBlock  # noqa: E402
from mathutils import Matrix, Vector


def check(condition, message):
    if not condition:
        raise AssertionError(message)


args = sys.argv[sys.argv.index("--") + 1:]
with open(args[0]) as f:
    expected = json.load(f)
folder, stem = expected["folder"], expected["stem"]
meshes = expected["meshes"]  # one per frame: frame, path, vertices, faces, min, max, time

for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)

# The volumes, as in blender_volume.py.
names = [os.path.basename(p) for p in expected["vdbs"]]
result = bpy.ops.object.volume_import(filepath=expected["vdbs"][0], directory=folder,
                                      files=[{"name": n} for n in names],
                                      use_sequence_detection=True)
check(result == {"FINISHED"}, f"volume_import returned {result}")
volumes = [o for o in bpy.data.objects if o.type == "VOLUME"]
check(len(volumes) == 1, f"{len(volumes)} Volume objects imported")
volume = volumes[0]
volume.rotation_euler = (math.radians(90), 0.0, 0.0)

# The obstacles, with the script of the docs.
runDocsBlock(expected["docs"], "blender_obstacles.py", f"folder, stem = {folder!r}, {stem!r}",
             check)

collection = bpy.data.collections.get(stem + "_obstacles")
check(collection is not None, f"the docs' script made no collection {stem}_obstacles")
objects = {o.name: o for o in collection.objects}
check(len(objects) == len(meshes),
      f"{len(objects)} obstacle objects ({sorted(objects)}), {len(meshes)} files")
check(len([o for o in bpy.data.objects if o.type == "MESH"]) == len(meshes),
      "mesh objects outside the collection")
for m in meshes:
    name = os.path.splitext(os.path.basename(m["path"]))[0]
    check(name in objects, f"no object for {m['path']} (objects {sorted(objects)})")
    obj = objects[name]
    mesh = obj.data
    check(len(mesh.vertices) == m["vertices"] and len(mesh.polygons) == m["faces"],
          f"{name}: {len(mesh.vertices)} vertices, {len(mesh.polygons)} faces; the file "
          f"{m['vertices']}, {m['faces']}")
    # Turned z-up in the mesh itself: Blender's (x, y, z) is the file's (x, -z, y).
    fileLo = [m["min"][0], -m["max"][2], m["min"][1]]
    fileHi = [m["max"][0], -m["min"][2], m["max"][1]]
    for i in range(3):
        lo = min(v.co[i] for v in mesh.vertices)
        hi = max(v.co[i] for v in mesh.vertices)
        check(abs(lo - fileLo[i]) < 1e-5 and abs(hi - fileHi[i]) < 1e-5,
              f"{name}: axis {i}: {lo} .. {hi}, the file's turned z-up {fileLo[i]} .. "
              f"{fileHi[i]}")
    check(obj.matrix_basis == Matrix.Identity(4), f"{name}: transform {obj.matrix_basis}")

scene = bpy.context.scene
# Frames 0 and one past the last show no obstacle (like the volume's Clip), each frame its own:
# what the depsgraph evaluates (what the viewport draws) and what is left for the render.
for frame in [0] + [m["frame"] for m in meshes] + [meshes[-1]["frame"] + 1]:
    scene.frame_set(frame)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    drawn = {o.name: o for o in depsgraph.objects if o.type == "MESH"}
    rendered = sorted(o.name for o in collection.objects if not o.hide_render)
    check(sorted(drawn) == rendered, f"frame {frame}: the depsgraph has {sorted(drawn)}, "
          f"{rendered} are left for the render")
    m = next((m for m in meshes if m["frame"] == frame), None)
    if m is None:
        check(rendered == [], f"frame {frame}: shows {rendered}, outside the sequence")
        continue
    name = os.path.splitext(os.path.basename(m["path"]))[0]
    check(rendered == [name], f"frame {frame}: shows {rendered}, expected [{name!r}]")
    evaluated = volume.evaluated_get(depsgraph)
    loaded = os.path.basename(evaluated.data.grids.frame_filepath)
    check(loaded == os.path.basename(expected["vdbs"][frame - 1]),
          f"frame {frame}: the volume shows {loaded}")
    # The paddle as evaluated, world coordinates: x as in the file, the file's y up.
    obj = drawn[name]
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    x0, x1 = min(c.x for c in corners), max(c.x for c in corners)
    z0, z1 = min(c.z for c in corners), max(c.z for c in corners)
    paddle = expected["paddle"]
    d = paddle["amplitude"] * math.sin(2 * math.pi * paddle["frequency"] * m["time"])
    check(abs(x0 - (paddle["min"][0] + d)) < 1e-5 and abs(x1 - (paddle["max"][0] + d)) < 1e-5,
          f"frame {frame} (t = {m['time']} s): the paddle spans x {x0} .. {x1}, its motion "
          f"puts it at {paddle['min'][0] + d} .. {paddle['max'][0] + d}")
    check(abs(z0 - paddle["min"][1]) < 1e-5 and abs(z1 - paddle["max"][1]) < 1e-5,
          f"frame {frame}: the paddle spans z {z0} .. {z1}, expected its height "
          f"{paddle['min'][1]} .. {paddle['max'][1]} upright")
    print(f"dcc_blender: frame {frame}: shows {name} (paddle x {x0:.5f} .. {x1:.5f}) and "
          f"{loaded}")
print("dcc_blender: OK")
