"""Runs inside Blender (blender -b --factory-startup -P blender_volume.py -- EXPECTED.json
RENDER.png [COPY.png]). Imports the frame sequence the way an artist does (File > Import >
OpenVDB, all files selected, sequence detection on), checks the Volume datablock frame by frame
against the bounds dcc_test.py read from the files, then renders one frame with Cycles on the
CPU and checks that the fluid shows where its bounding box projects and nowhere else."""

import json
import math
import os
import sys

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector


def check(condition, message):
    if not condition:
        raise AssertionError(message)


args = sys.argv[sys.argv.index("--") + 1:]
expectedPath, renderPath = args[0], args[1]
copyPath = args[2] if len(args) > 2 else ""
with open(expectedPath) as f:
    expected = json.load(f)
frames = expected["frames"]
voxel = expected["voxel"]

# Start from an empty scene (factory startup has a cube, a camera and a light).
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)

directory = os.path.dirname(frames[0]["path"])
names = [os.path.basename(f["path"]) for f in frames]
result = bpy.ops.object.volume_import(filepath=frames[0]["path"], directory=directory,
                                      files=[{"name": n} for n in names],
                                      use_sequence_detection=True)
check(result == {"FINISHED"}, f"volume_import returned {result}")
volumes = [o for o in bpy.data.objects if o.type == "VOLUME"]
check(len(bpy.data.objects) == 1 and len(volumes) == 1,
      f"expected exactly one Volume object, got {[(o.name, o.type) for o in bpy.data.objects]}")
obj = volumes[0]
volume = obj.data
check(volume.is_sequence, f"{volume.filepath}: not detected as a sequence")
check(volume.frame_duration == len(frames),
      f"sequence of {volume.frame_duration} frames, expected {len(frames)}")
check(volume.frame_start == 1 and volume.frame_offset == 0,
      f"frame_start {volume.frame_start}, frame_offset {volume.frame_offset}: scene frame N "
      "should show file N")

volume.grids.load()
grids = {g.name: g for g in volume.grids}
check(set(grids) >= {"density", "vel"}, f"grids {sorted(grids)}")
check(grids["density"].data_type == "FLOAT" and grids["density"].channels == 1,
      f"density is {grids['density'].data_type} x{grids['density'].channels}")
check(grids["vel"].data_type == "VECTOR_FLOAT" and grids["vel"].channels == 3,
      f"vel is {grids['vel'].data_type} x{grids['vel'].channels}")
check(volume.velocity_grid == "vel", f"velocity grid {volume.velocity_grid!r}, expected 'vel'")
# Blender's default unit is FRAME (vectors in voxels per frame); ours are metres per second.
volume.velocity_unit = "SECOND"
check(volume.velocity_unit == "SECOND" and volume.velocity_scale == 1.0,
      f"velocity unit {volume.velocity_unit}, scale {volume.velocity_scale}")
print(f"dcc_blender: grids {[(g.name, g.data_type) for g in volume.grids]}")

scene = bpy.context.scene
tolerance = 2 * voxel + 1e-5
for f in frames:
    scene.frame_set(f["frame"])
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    loaded = evaluated.data.grids.frame_filepath
    check(os.path.basename(loaded) == os.path.basename(f["path"]),
          f"scene frame {f['frame']} shows {loaded}, expected {f['path']}")
    corners = [Vector(c) for c in evaluated.bound_box]
    lo = [min(c[i] for c in corners) for i in range(3)]
    hi = [max(c[i] for c in corners) for i in range(3)]
    for i in range(3):
        check(abs(lo[i] - f["min"][i]) <= tolerance and abs(hi[i] - f["max"][i]) <= tolerance,
              f"frame {f['frame']}: Blender bounds {lo} .. {hi}, the files' {f['min']} .. "
              f"{f['max']} (tolerance {tolerance} m)")
    print(f"dcc_blender: frame {f['frame']}: bounds {lo} .. {hi} match the file's")
# The frames really differ (the surge runs along x), so a wrong frame mapping cannot pass.
check(frames[-1]["max"][0] - frames[0]["max"][0] > 10 * tolerance,
      "the test sequence does not move enough to tell its frames apart")

# Render frame 1: our frames are y-up, Blender is z-up, so rotate +90 degrees about x.
renderFrame = frames[0]
scene.frame_set(renderFrame["frame"])
obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
material = bpy.data.materials.new("water")
material.use_nodes = True
nodes = material.node_tree.nodes
for node in list(nodes):
    nodes.remove(node)
shader = nodes.new("ShaderNodeVolumePrincipled")
shader.inputs["Color"].default_value = (0.2, 0.45, 0.9, 1.0)
shader.inputs["Density"].default_value = 40.0
shader.inputs["Density Attribute"].default_value = "density"
out = nodes.new("ShaderNodeOutputMaterial")
material.node_tree.links.new(shader.outputs["Volume"], out.inputs["Volume"])
volume.materials.append(material)

world = bpy.data.worlds.new("grey")
world.use_nodes = True
background = (0.05, 0.05, 0.05)
world.node_tree.nodes["Background"].inputs["Color"].default_value = (*background, 1.0)
scene.world = world

bpy.context.view_layer.update()
worldCorners = [obj.matrix_world @ Vector((x, y, z))
                for x in (renderFrame["fluidMin"][0], renderFrame["fluidMax"][0])
                for y in (renderFrame["fluidMin"][1], renderFrame["fluidMax"][1])
                for z in (renderFrame["fluidMin"][2], renderFrame["fluidMax"][2])]
centre = sum(worldCorners, Vector()) / 8.0
radius = max((c - centre).length for c in worldCorners)
camData = bpy.data.cameras.new("camera")
camera = bpy.data.objects.new("camera", camData)
scene.collection.objects.link(camera)
direction = Vector((0.6, -1.0, 0.45)).normalized()
camera.location = centre + direction * radius * 4.0
camera.rotation_euler = (-direction).to_track_quat("-Z", "Y").to_euler()
scene.camera = camera
sunData = bpy.data.lights.new("sun", "SUN")
sunData.energy = 4.0
sun = bpy.data.objects.new("sun", sunData)
sun.rotation_euler = (math.radians(40), math.radians(20), math.radians(30))
scene.collection.objects.link(sun)

big = bool(copyPath)
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 32 if big else 8
scene.cycles.use_denoising = False
scene.cycles.volume_step_rate = 1.0
scene.render.resolution_x, scene.render.resolution_y = (320, 240) if big else (64, 48)
scene.render.resolution_percentage = 100
scene.render.film_transparent = False
scene.view_settings.view_transform = "Standard"
scene.render.image_settings.file_format = "PNG"
scene.render.filepath = renderPath
bpy.context.view_layer.update()
bpy.ops.render.render(write_still=True)
check(os.path.isfile(renderPath), f"{renderPath}: Cycles wrote no image")

image = bpy.data.images.load(renderPath)
width, height = image.size
pixels = list(image.pixels)
projected = [world_to_camera_view(scene, camera, c) for c in worldCorners]
check(all(p.z > 0 for p in projected), "the fluid is behind the camera")
x0 = min(p.x for p in projected) * width
x1 = max(p.x for p in projected) * width
y0 = min(p.y for p in projected) * height
y1 = max(p.y for p in projected) * height
check(x0 >= 0 and y0 >= 0 and x1 <= width and y1 <= height,
      f"fluid projects to [{x0}, {x1}] x [{y0}, {y1}], outside the {width}x{height} image")
# Background pixels: the PNG stores the world colour sRGB-encoded; take it from a corner.
bg = pixels[0:3]
inside, lit, strayOutside = 0, 0, 0
for y in range(height):
    for x in range(width):
        rgb = pixels[4 * (y * width + x):4 * (y * width + x) + 3]
        diff = max(abs(a - b) for a, b in zip(rgb, bg))
        cx, cy = x + 0.5, y + 0.5
        if x0 + 1 <= cx <= x1 - 1 and y0 + 1 <= cy <= y1 - 1:
            inside += 1
            lit += diff > 0.05
        elif not (x0 - 1 <= cx <= x1 + 1 and y0 - 1 <= cy <= y1 + 1):
            strayOutside += diff > 2.0 / 255.0
check(inside > 20, f"the fluid covers only {inside} pixels")
check(lit >= 0.3 * inside, f"only {lit} of the {inside} pixels where the fluid projects "
      f"differ from the background {bg}")
check(strayOutside == 0, f"{strayOutside} pixels outside the fluid's projection differ from "
      "the background")
print(f"dcc_blender: render {width}x{height}: {lit} of {inside} pixels in the fluid's "
      f"projection differ from the background, none outside")
if copyPath:
    import shutil
    shutil.copyfile(renderPath, copyPath)
    print(f"dcc_blender: copied the render to {copyPath}")
print("dcc_blender: OK")
