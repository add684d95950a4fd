"""The Blender add-on end to end in Blender 3.4 headless (ctest dcc.blender_addon):
installs the packaged zip, builds a scene from Python (a domain, a fluid cube, an animated
mesh obstacle and an inflow), checks the scene file it writes against the expected JSON
(positions turned from Blender's z-up to the scene's y-up), bakes 10 frames through its
operator (sph_sim for real), loads them as a Volume object and checks its frames and where
it is, frees the cache; and broken setups (no domain, fluid outside the domain, an obstacle
without faces) get a clear report and bake nothing.

    blender -b --factory-startup --python-exit-code 1 -P blender_addon.py --
        ZIP SPH_SIM WORK EXPECTED_JSON"""
import json
import math
import os
import shutil
import sys

import bpy

zipPath, simPath, work, expectedPath = sys.argv[sys.argv.index("--") + 1:][:4]


def fail(msg):
    print("dcc_blender: FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
bpy.ops.preferences.addon_install(filepath=zipPath, overwrite=True)
bpy.ops.preferences.addon_enable(module="sphvdb")
check("sphvdb" in bpy.context.preferences.addons, "the add-on did not enable")
bpy.context.preferences.addons["sphvdb"].preferences.sph_sim = simPath

scene = bpy.context.scene
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
scene.frame_start = 1
scene.frame_end = 11
scene.render.fps = 30
settings = scene.sphvdb
settings.name = "addon_test"
settings.spacing = 0.05
settings.frames = 10
settings.cache_dir = os.path.join(work, "cache")


def cube(name, location, scale):
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=location)
    obj = bpy.context.active_object
    obj.name = name
    obj.scale = scale
    return obj


# Blender z-up: the domain is 1 x 0.6 x 0.8 m (x, y, z) with its floor at z = 0.
domain = cube("Domain", (0.5, 0.3, 0.4), (1.0, 0.6, 0.8))
domain.sphvdb.role = "DOMAIN"
fluid = cube("Water", (0.2, 0.3, 0.2), (0.3, 0.5, 0.4))
fluid.sphvdb.role = "FLUID"
paddle = cube("Paddle", (0.7, 0.3, 0.15), (0.06, 0.4, 0.3))
paddle.sphvdb.role = "OBSTACLE"
paddle.keyframe_insert("location", frame=1)
paddle.location.x = 0.8
paddle.keyframe_insert("location", frame=11)
for fc in paddle.animation_data.action.fcurves:
    for k in fc.keyframe_points:
        k.interpolation = "LINEAR"
# A Single Arrow empty pours along its arrow (local +Z): turned over, it pours down.
bpy.ops.object.empty_add(type="SINGLE_ARROW", location=(0.5, 0.3, 0.7), rotation=(math.pi, 0.0, 0.0))
tap = bpy.context.active_object
tap.name = "Tap"
tap.sphvdb.role = "INFLOW"
tap.sphvdb.inflow_radius = 0.05
tap.sphvdb.inflow_speed = 1.0

# The scene file.
check(bpy.ops.sphvdb.export() == {"FINISHED"}, "export failed")
cache = os.path.join(work, "cache")
with open(os.path.join(cache, "addon_test.json")) as f:
    written = json.load(f)
with open(expectedPath) as f:
    expected = json.load(f)
written.pop("description", None)
expected.pop("description", None)


def close(a, b, path="scene"):
    if isinstance(a, dict):
        check(isinstance(b, dict) and sorted(a) == sorted(b), f"{path}: keys {sorted(a)} != {sorted(b) if isinstance(b, dict) else b}")
        for k in a:
            close(a[k], b[k], path + "." + k)
    elif isinstance(a, list):
        check(isinstance(b, list) and len(a) == len(b), f"{path}: {a} != {b}")
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        check(math.isclose(a, b, abs_tol=1e-4), f"{path}: {a} != {b}")
    else:
        check(a == b, f"{path}: {a!r} != {b!r}")


close(written, expected)
settings.density = "continuity"
check(bpy.ops.sphvdb.export() == {"FINISHED"}, "export failed")
with open(os.path.join(cache, "addon_test.json")) as f:
    check(json.load(f)["fluid"]["densityEquation"] == "continuity", "the density setting is not exported")
settings.density = "summation"
settings.surface = "anisotropic"
check(bpy.ops.sphvdb.export() == {"FINISHED"}, "export failed")
with open(os.path.join(cache, "addon_test.json")) as f:
    check(json.load(f)["output"]["surfaceKernel"] == "anisotropic",
          "the surface setting is not exported")
settings.surface = "isotropic"
# The meshes are in scene coordinates: the water cube's corners are x 0.05..0.35,
# y (Blender z) 0..0.4, z (-Blender y) -0.55..-0.05.
with open(os.path.join(cache, "Water.obj")) as f:
    verts = [[float(c) for c in l.split()[1:]] for l in f if l.startswith("v ")]
lo = [min(v[i] for v in verts) for i in range(3)]
hi = [max(v[i] for v in verts) for i in range(3)]
check(all(math.isclose(a, b, abs_tol=1e-5) for a, b in zip(lo + hi, [0.05, 0.0, -0.55, 0.35, 0.4, -0.05])),
      f"Water.obj spans {lo}..{hi}")

# Bake 5 frames, then resume to 10 (as after a cancelled bake): the first frames stay as
# they were, the rest are added.
frames = os.path.join(cache, "frames")


def baked():
    return sorted(n for n in os.listdir(frames) if n.endswith(".vdb"))


settings.frames = 5
result = bpy.ops.sphvdb.bake(wait=True)
check(result == {"FINISHED"}, f"bake: {result}: {settings.status}")
check(baked() == [f"addon_test_{i:04d}.vdb" for i in range(1, 6)], f"baked {baked()}")
with open(os.path.join(frames, "addon_test_0003.vdb"), "rb") as f:
    third = f.read()
settings.frames = 10
result = bpy.ops.sphvdb.bake(wait=True, resume=True)
check(result == {"FINISHED"}, f"resumed bake: {result}: {settings.status}")
check(baked() == [f"addon_test_{i:04d}.vdb" for i in range(1, 11)], f"baked {baked()}")
with open(os.path.join(frames, "addon_test_0003.vdb"), "rb") as f:
    check(f.read() == third, "the resumed bake rewrote frame 3")
check(bpy.ops.sphvdb.load() == {"FINISHED"}, "load failed")
vol = bpy.data.objects["addon_test_fluid"]
check(vol.type == "VOLUME" and vol.data.is_sequence and vol.data.frame_duration == 10,
      f"volume: sequence {vol.data.is_sequence}, {vol.data.frame_duration} frames")
check(vol.data.frame_start == 2, f"volume starts at scene frame {vol.data.frame_start}")
scene.frame_set(2)
depsgraph = bpy.context.evaluated_depsgraph_get()
ev = vol.evaluated_get(depsgraph)
grids = {g.name for g in ev.data.grids}
check({"density", "vel", "surface"} <= grids, f"grids {grids}")
corners = [ev.matrix_world @ __import__("mathutils").Vector(c) for c in ev.bound_box]
blo = [min(c[i] for c in corners) for i in range(3)]
bhi = [max(c[i] for c in corners) for i in range(3)]
# The volume's bounds (all its grids: the water, the tap's first layer at z = 0.7, the
# paddle's collision level set) lie in the domain (x 0..1, y 0..0.6, z 0..0.8 in Blender)
# grown by the grids' leaf nodes (8 voxels of 0.025 m); unturned (y-up) they would reach
# down to z = -0.8 and no higher than z = 0.2.
inside = all(blo[i] > lim for i, lim in enumerate((-0.21, -0.21, -0.21))) and \
    all(bhi[i] < lim for i, lim in enumerate((1.21, 0.81, 1.01)))
check(inside, f"volume bounds {blo}..{bhi} are not in the domain")
check(bhi[2] > 0.6, f"volume bounds {blo}..{bhi}: not turned to z-up")
# One Cycles frame: the water (the density attribute of the add-on's material) shows where
# the fluid is and nowhere else. A camera looks down the Blender -y axis at the domain.
check(domain.hide_render and fluid.hide_render,
      "load did not hide the domain box and the initial fluid from renders")
paddle.hide_render = True
bpy.ops.object.camera_add(location=(0.5, -2.0, 0.4), rotation=(math.pi / 2, 0.0, 0.0))
scene.camera = bpy.context.active_object
scene.camera.data.lens = 35
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 4
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = 80, 60
scene.render.film_transparent = True
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_mode = "RGBA"
scene.frame_set(2)
image = os.path.join(work, "render.png")
scene.render.filepath = image
bpy.ops.render.render(write_still=True)
img = bpy.data.images.load(image)
w, h = img.size
px = list(img.pixels)
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector


def alphaAt(world):
    c = world_to_camera_view(scene, scene.camera, Vector(world))
    x, y = min(w - 1, max(0, int(c.x * w))), min(h - 1, max(0, int(c.y * h)))
    return px[4 * (y * w + x) + 3]


water = alphaAt((0.2, 0.3, 0.15))   # inside the Water cube (x 0.05..0.35, z 0..0.4)
empty = alphaAt((0.85, 0.3, 0.6))   # high on the far side: air
print(f"render: alpha {water:.3f} in the water, {empty:.3f} in the air")
check(water > 0.5, f"render: alpha {water} where the water is")
check(empty < 0.05, f"render: alpha {empty} where there is no water")

# Load with the meshes: sph_surface meshes the frames, one object a frame shows at its frame.
settings.load_meshes = True
check(bpy.ops.sphvdb.load() == {"FINISHED"}, f"load with meshes: {settings.status}")
meshes = bpy.data.collections["addon_test_meshes"].objects
check(len(meshes) == 10, f"{len(meshes)} meshes loaded")
scene.frame_set(4)
shown = [o.name for o in meshes if not o.hide_render]
check(shown == ["addon_test_0003"], f"meshes shown at scene frame 4: {shown}")
m = next(o for o in meshes if o.name == "addon_test_0003")
zs = [v.co.z for v in m.data.vertices]
check(min(zs) > -0.05 and max(zs) < 0.8 and max(zs) > 0.25, f"mesh 3 spans z {min(zs)}..{max(zs)}")
check(bpy.ops.sphvdb.free() == {"FINISHED"}, "free failed")
check(not os.path.exists(frames), "free left the frames")
check("addon_test_fluid" not in bpy.data.objects, "free left the volume object")
check("addon_test_meshes" not in bpy.data.collections and not any(o.get("sphvdb_loaded") for o in bpy.data.objects),
      "free left the meshes")
check(not os.path.exists(os.path.join(cache, "meshes")), "free left the mesh files")

# Broken setups: a report, nothing baked. An operator that reports an error raises
# RuntimeError with the report when called from Python.
def bakeError():
    try:
        result = bpy.ops.sphvdb.bake(wait=True)
    except RuntimeError as e:
        return str(e)
    fail(f"the bake did not fail: {result}")


def noFrames():
    return not os.path.exists(frames) or not any(n.endswith(".vdb") for n in os.listdir(frames))


fluid.location = (5.0, 0.3, 0.2)
msg = bakeError()
print("fluid outside the domain:", msg)
check("fluidBlocks/0" in msg and "container" in msg, f"fluid outside: {msg!r}")
check(noFrames(), "a failed bake wrote frames")
fluid.location = (0.2, 0.3, 0.2)

bpy.ops.object.select_all(action="DESELECT")
paddle.select_set(True)
bpy.context.view_layer.objects.active = paddle
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
bpy.ops.mesh.delete(type="ONLY_FACE")
bpy.ops.object.mode_set(mode="OBJECT")
msg = bakeError()
print("obstacle without faces:", msg)
check("Paddle" in msg and "no faces" in msg, f"faceless obstacle: {msg!r}")
check(noFrames(), "a failed bake wrote frames")

domain.sphvdb.role = "NONE"
msg = bakeError()
print("no domain:", msg)
check("no domain" in msg, f"no domain: {msg!r}")
check(noFrames(), "a failed bake wrote frames")
print("dcc_blender: OK")
