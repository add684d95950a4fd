"""Screenshots of the add-on in Blender's real interface for docs/blender.md (ctest
dcc.blender_screenshots, under Xvfb): installs the zip, sets up the docs' scene (a domain,
a water block, a paddle and a tap), and saves each step's window as a PNG into OUT; the
last one after a bake and a load, with the rendered frame.

    xvfb-run -s "-screen 0 1280x800x24" blender -P blender_screenshots.py --
        ZIP SPH_SIM OUT WORK
(Blender with its interface: no -b, and a user config without the splash; the ctest sets
BLENDER_USER_CONFIG and BLENDER_USER_SCRIPTS to scratch folders.)"""
import math
import os
import sys

import bpy

zipPath, simPath, out, work = sys.argv[sys.argv.index("--") + 1:][:4]
os.makedirs(out, exist_ok=True)
shots = []


def fail(msg):
    print("dcc_blender: FAIL: " + msg, flush=True)
    os._exit(1)


def setup():
    bpy.ops.preferences.addon_install(filepath=zipPath, overwrite=True)
    bpy.ops.preferences.addon_enable(module="sphvdb")
    bpy.context.preferences.addons["sphvdb"].preferences.sph_sim = simPath
    scene = bpy.context.scene
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    scene.frame_start, scene.frame_end = 1, 24
    scene.render.fps = 24
    s = scene.sphvdb
    s.name, s.spacing, s.frames = "docs_tank", 0.025, 24
    s.cache_dir = os.path.join(work, "cache")

    def cube(name, loc, scale, role):
        bpy.ops.mesh.primitive_cube_add(size=1.0, location=loc)
        o = bpy.context.active_object
        o.name, o.scale = name, scale
        o.sphvdb.role = role
        return o

    global domain, water, paddle, tap
    domain = cube("Tank", (0.5, 0.25, 0.3), (1.0, 0.5, 0.6), "DOMAIN")
    water = cube("Water", (0.18, 0.25, 0.15), (0.3, 0.44, 0.3), "FLUID")
    paddle = cube("Paddle", (0.7, 0.25, 0.12), (0.04, 0.4, 0.24), "OBSTACLE")
    paddle.keyframe_insert("location", frame=1)
    paddle.location.x = 0.8
    paddle.keyframe_insert("location", frame=24)
    bpy.ops.object.empty_add(type="SINGLE_ARROW", location=(0.5, 0.25, 0.5),
                             rotation=(math.pi, 0.0, 0.0))
    tap = bpy.context.active_object
    tap.name = "Tap"
    tap.sphvdb.role = "INFLOW"
    tap.sphvdb.inflow_radius, tap.sphvdb.inflow_speed = 0.03, 1.0
    domain.display_type = "WIRE"
    bpy.ops.object.camera_add(location=(0.5, -1.6, 0.75), rotation=(math.radians(72), 0, 0))
    scene.camera = bpy.context.active_object
    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(40), 0, math.radians(30)))


def select(obj):
    bpy.ops.object.select_all(action="DESELECT")
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def show(obj):
    """Selects @a obj, opens the Physics tab and frames the 3D view on the scene."""
    select(obj)
    win = bpy.context.window_manager.windows[0]
    for area in win.screen.areas:
        if area.type == "PROPERTIES":
            area.spaces[0].context = "PHYSICS"
        if area.type == "VIEW_3D":
            space = area.spaces[0]
            space.shading.type = "SOLID"
            space.region_3d.view_location = (0.5, 0.25, 0.3)
            space.region_3d.view_distance = 2.2


def shoot(name):
    win = bpy.context.window_manager.windows[0]
    path = os.path.join(out, name)
    with bpy.context.temp_override(window=win, screen=win.screen, area=win.screen.areas[0]):
        bpy.ops.screen.screenshot(filepath=path)
    if not os.path.isfile(path) or os.path.getsize(path) < 20000:
        fail(f"{path}: no screenshot")
    shots.append(path)


steps = []


def step(f):
    steps.append(f)
    return f
# A step returns False to be called again a second later (polling), anything else when done.


@step
def domainStep():
    show(domain)


@step
def domainShot():
    shoot("blender_domain.png")
    show(water)


@step
def fluidShot():
    shoot("blender_fluid.png")
    show(tap)


def modalBake(resume):
    """Bake as a user does: the modal operator, sph_sim in the background, the progress in
    the panel and the status bar while Blender keeps running these timers."""
    win = bpy.context.window_manager.windows[0]
    with bpy.context.temp_override(window=win, screen=win.screen):
        if bpy.ops.sphvdb.bake(resume=resume) != {"RUNNING_MODAL"}:
            fail("the bake did not run in the background: " + bpy.context.scene.sphvdb.status)


def framesBaked():
    folder = os.path.join(work, "cache", "frames")
    return sorted(n for n in os.listdir(folder) if n.endswith(".vdb")) if os.path.isdir(folder) else []


waited = {"ticks": 0, "shot": False, "cancelledAt": 0}


def tick(what):
    waited["ticks"] += 1
    if waited["ticks"] > 300:
        fail(f"{what} did not happen in 300 s: " + bpy.context.scene.sphvdb.status)
    if bpy.context.scene.sphvdb.status.startswith("failed"):
        fail("bake: " + bpy.context.scene.sphvdb.status)


def shootWhileBaking():
    """The screenshot of the panel's progress, at the first poll of either bake (before the
    cancel, or after the resume) that finds it between 20% and 90%: with frames written in
    well under a second each, the resumed bake alone can pass from its start to its end
    between two polls."""
    if not waited["shot"] and 20.0 <= bpy.context.scene.sphvdb.progress <= 90.0:
        shoot("blender_baking.png")
        waited["shot"] = True


@step
def inflowShot():
    shoot("blender_inflow.png")
    show(domain)
    modalBake(resume=False)
    return True


@step
def cancelOnceStarted():
    """Esc (simulated: blender --enable-event-simulate) once a few frames are written."""
    tick("the first frames")
    shootWhileBaking()
    if bpy.context.scene.sphvdb.progress < 10.0:
        return False
    bpy.context.window_manager.windows[0].event_simulate(type="ESC", value="PRESS")
    return True


@step
def cancelled():
    tick("the cancel")
    settings = bpy.context.scene.sphvdb
    if not settings.status.startswith("cancelled"):
        return False
    n = len(framesBaked())
    if not 0 < n < 24:
        fail(f"cancelled with {n} frames baked")
    waited["cancelledAt"] = n
    modalBake(resume=True)
    return True


@step
def resumed():
    """Until the resumed bake has finished; a screenshot while it runs."""
    tick("the resumed bake")
    settings = bpy.context.scene.sphvdb
    shootWhileBaking()
    if not settings.status.startswith("baked"):
        return False
    if framesBaked() != [f"docs_tank_{i:04d}.vdb" for i in range(1, 25)]:
        fail(f"after resuming: {framesBaked()}")
    print(f"dcc_blender: cancelled after {waited['cancelledAt']} frames, resumed to 24", flush=True)
    return True


@step
def bakeDone():
    if not waited["shot"]:
        fail("no screenshot while baking (no poll of either bake found its progress between 20% and 90%)")
    if bpy.ops.sphvdb.load() != {"FINISHED"}:
        fail("load")
    scene = bpy.context.scene
    scene.frame_set(24)
    paddle.hide_render = False
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 480, 270
    scene.render.filepath = os.path.join(out, "blender_render.png")
    bpy.ops.render.render(write_still=True)
    shots.append(scene.render.filepath)
    show(domain)


@step
def loadedShot():
    shoot("blender_loaded.png")
    print("dcc_blender: screenshots " + " ".join(shots), flush=True)
    print("dcc_blender: OK", flush=True)
    bpy.ops.wm.quit_blender()


def runSteps():
    try:
        if steps[0]() is not False:
            steps.pop(0)
    except Exception as e:  # noqa: BLE001 - any failure ends the test
        fail(f"{type(e).__name__}: {e}")
    return 1.0 if steps else None


setup()
bpy.app.timers.register(runSteps, first_interval=2.0)
