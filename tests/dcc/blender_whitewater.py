"""Runs inside Blender (blender -b --factory-startup -P blender_whitewater.py -- EXPECTED.json).
Imports sph_whitewater's point clouds of a run with the script of docs/dcc.md itself (its first
line replaced by this run's folder, stem and radius). Checks every object against the file it
came from (vertex count, bounds turned z-up), that scene frame N evaluates and renders cloud N
alone, and that Cycles draws the points as drops (the modifier's point cloud; Blender 3.4's
Python does not list it among the depsgraph's instances): white pixels where the cloud is, none
in the same picture with the collection hidden."""

import json
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from docs_block import runDocsBlock  # noqa: E402
from mathutils import Vector


def check(condition, message):
    if not condition:
        raise AssertionError(message)


args = sys.argv[sys.argv.index("--") + 1:]
with open(args[0]) as f:
    expected = json.load(f)
folder, stem, radius = expected["folder"], expected["stem"], expected["radius"]
clouds = expected["clouds"]  # one per frame: frame, path, vertices, min, max

for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)

runDocsBlock(expected["docs"], "blender_whitewater.py",
             f"folder, stem, radius = {folder!r}, {stem!r}, {radius!r}", check)

collection = bpy.data.collections.get(stem + "_whitewater")
check(collection is not None, f"the docs' script made no collection {stem}_whitewater")
objects = {o.name: o for o in collection.objects}
check(len(objects) == len(clouds), f"{len(objects)} objects ({sorted(objects)}), "
      f"{len(clouds)} files")
for c in clouds:
    name = os.path.splitext(os.path.basename(c["path"]))[0]
    check(name in objects, f"no object for {c['path']} (objects {sorted(objects)})")
    mesh = objects[name].data
    check(len(mesh.vertices) == c["vertices"],
          f"{name}: {len(mesh.vertices)} vertices, the file {c['vertices']}")
    if c["vertices"]:
        fileLo = [c["min"][0], -c["max"][2], c["min"][1]]
        fileHi = [c["max"][0], -c["min"][2], c["max"][1]]
        for i in range(3):
            lo = min(v.co[i] for v in mesh.vertices)
            hi = max(v.co[i] for v in mesh.vertices)
            check(abs(lo - fileLo[i]) < 1e-5 and abs(hi - fileHi[i]) < 1e-5,
                  f"{name}: axis {i}: {lo} .. {hi}, the file's turned z-up "
                  f"{fileLo[i]} .. {fileHi[i]}")

scene = bpy.context.scene
for c in clouds:
    scene.frame_set(c["frame"])
    depsgraph = bpy.context.evaluated_depsgraph_get()
    name = os.path.splitext(os.path.basename(c["path"]))[0]
    shown = sorted(o.name for o in collection.objects if not o.hide_render)
    check(shown == [name], f"frame {c['frame']}: shows {shown}, expected [{name!r}]")
    drawn = sorted(o.name for o in depsgraph.objects if o.name in objects)
    check(drawn == [name], f"frame {c['frame']}: the depsgraph has {drawn}, expected [{name!r}]")
    print(f"dcc_blender: frame {c['frame']}: {name}, {c['vertices']} points")

# Render the fullest frame from above its cloud: white drops on the dark world.
best = max(clouds, key=lambda c: c["vertices"])
check(best["vertices"] > 0, "no whitewater in any frame")
scene.frame_set(best["frame"])
lo = Vector((best["min"][0], -best["max"][2], best["min"][1]))
hi = Vector((best["max"][0], -best["min"][2], best["max"][1]))
centre, size = (lo + hi) / 2, max((hi - lo).length, 20 * radius)
bpy.ops.object.camera_add(location=centre + Vector((0, 0, 2 * size)))
scene.camera = bpy.context.active_object
bpy.ops.object.light_add(type="SUN", location=centre + Vector((0, 0, 3 * size)))
bpy.context.active_object.data.energy = 5
scene.world = bpy.data.worlds.new("dark")
scene.world.color = (0, 0, 0)
scene.render.engine = "CYCLES"
scene.cycles.samples = 8
scene.cycles.use_denoising = False
scene.cycles.device = "CPU"
scene.render.resolution_x, scene.render.resolution_y = 64, 48
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "PNG"


def brightPixels(path):
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(path)
    px = list(image.pixels)
    return sum(1 for i in range(0, len(px), 4) if px[i] + px[i + 1] + px[i + 2] > 0.6)


work = os.path.dirname(args[0])
withCloud = brightPixels(os.path.join(work, "whitewater_on.png"))
collection.hide_render = True
without = brightPixels(os.path.join(work, "whitewater_off.png"))
print(f"dcc_blender: frame {best['frame']}: {withCloud} bright pixels with the whitewater, "
      f"{without} without")
check(withCloud > 0 and without == 0,
      f"render: {withCloud} bright pixels with the whitewater, {without} without")
print("dcc_blender: OK")
