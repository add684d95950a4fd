"""Blender scene -> sphvdb scene file (docs/scene-format.md).

Blender is Z-up, sphvdb's scenes are Y-up (gravity -y): a Blender point (x, y, z) is the
scene point (x, z, -y), and the frames sph_sim writes are turned back by +90 degrees about X
when they are loaded. Meshes are written as OBJ files beside the scene, in scene
coordinates, so that sph_sim reads exactly what Blender shows; sph_sim checks everything
else and its message is what the user sees."""

import json
import math
import os

import bpy
from mathutils import Matrix, Vector

# Blender (x, y, z) -> scene (x, z, -y), and back.
TO_SCENE = Matrix(((1, 0, 0, 0), (0, 0, 1, 0), (0, -1, 0, 0), (0, 0, 0, 1)))
TO_BLENDER = TO_SCENE.inverted()

ROLES = [
    ("NONE", "None", "Not part of the simulation"),
    ("DOMAIN", "Domain", "The container: the simulation box, its bounds"),
    ("FLUID", "Fluid", "The initial fluid: the inside of this mesh"),
    ("OBSTACLE", "Obstacle", "A solid the fluid flows around; its keyframed motion is used"),
    ("INFLOW", "Inflow", "A disc nozzle at the object, pouring along its local Z axis (the "
     "arrow of a Single Arrow empty)"),
    ("OUTFLOW", "Outflow", "Fluid entering this object's bounds leaves the simulation"),
]


class SetupError(Exception):
    """A Blender setup that cannot become a scene; the message names the object."""


def vec(v):
    return [round(float(c), 6) for c in v]


def worldBounds(obj):
    """The object's bounding box in scene coordinates (min, max)."""
    m = TO_SCENE @ obj.matrix_world
    pts = [m @ Vector(c) for c in obj.bound_box]
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    return vec(lo), vec(hi)


def writeObj(obj, matrix, path):
    """The evaluated mesh of @a obj, its vertices mapped by @a matrix, as an OBJ file."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        if len(mesh.polygons) == 0:
            raise SetupError(f"object {obj.name!r}: its mesh has no faces")
        with open(path, "w") as f:
            f.write(f"# {obj.name} from Blender, scene coordinates (y up), metres\n")
            for v in mesh.vertices:
                p = matrix @ v.co
                f.write("v %.6f %.6f %.6f\n" % (p[0], p[1], p[2]))
            for poly in mesh.polygons:
                f.write("f " + " ".join(str(i + 1) for i in poly.vertices) + "\n")
    finally:
        evaluated.to_mesh_clear()


def axisAngle(rotation):
    """A 3x3 rotation -> [x, y, z, degrees]."""
    q = rotation.to_quaternion()
    axis, angle = q.to_axis_angle()
    if abs(angle) < 1e-9:
        return [0.0, 1.0, 0.0, 0.0]
    return vec(axis) + [round(math.degrees(angle), 6)]


def obstacleMotion(obj, scene, frames):
    """Keyframes of the object's rigid motion relative to its pose at the first frame, in
    scene coordinates with the pivot at the origin, one a frame over the scene's frame range
    (or the bake's, if longer: a bake resumed with more frames keeps the same keys); None
    when it does not move."""
    start = scene.frame_start
    frames = max(frames, scene.frame_end - start)
    fps = scene.render.fps / scene.render.fps_base
    current = scene.frame_current
    poses = []
    try:
        for f in range(start, start + frames + 1):
            scene.frame_set(f)
            poses.append(TO_SCENE @ obj.matrix_world.copy() @ TO_BLENDER)
    finally:
        scene.frame_set(current)
    first = poses[0].inverted()
    times, translations, rotations = [], [], []
    moves = False
    for k, pose in enumerate(poses):
        d = pose @ first
        loc, rot, scale = d.decompose()
        if any(abs(s - 1.0) > 1e-4 for s in scale):
            raise SetupError(f"object {obj.name!r}: its scale changes over the frames; "
                             "obstacles move rigidly (animate location and rotation only)")
        times.append(round(k / fps, 6))
        translations.append(vec(loc))
        rotations.append(axisAngle(rot.to_matrix()))
        moves = moves or loc.length > 1e-6 or rot.angle > 1e-6
    if not moves:
        return None
    return {"type": "keyframes", "times": times, "translations": translations,
            "rotations": rotations, "pivot": [0.0, 0.0, 0.0]}


def sceneName(settings):
    """The scene's name, the stem of the cache's files."""
    return settings.name or "sphvdb"


def sceneDict(context, folder):
    """The scene file's contents for the Blender scene at its first frame (where the
    simulation starts); mesh files go into @a folder."""
    scene = context.scene
    current = scene.frame_current
    scene.frame_set(scene.frame_start)
    try:
        return sceneAtStart(context, folder)
    finally:
        scene.frame_set(current)


def sceneAtStart(context, folder):
    scene = context.scene
    settings = scene.sphvdb
    objects = [o for o in scene.objects if o.sphvdb.role != "NONE"]
    domains = [o for o in objects if o.sphvdb.role == "DOMAIN"]
    if not domains:
        raise SetupError("no domain: mark one object as the Domain (Physics properties, "
                         "sphvdb) to set the simulation box")
    if len(domains) > 1:
        raise SetupError("more than one domain: " + ", ".join(repr(o.name) for o in domains))
    domain = domains[0]
    lo, hi = worldBounds(domain)
    fps = scene.render.fps / scene.render.fps_base
    frames = settings.frames
    out = {
        "name": sceneName(settings),
        "description": f"Exported from Blender ({bpy.data.filepath or 'unsaved file'})",
        "particles": {"spacing": settings.spacing},
        "container": {"min": lo, "max": hi},
        "fluid": {"viscosity": settings.viscosity, "densityEquation": settings.density},
        "time": {"fps": round(fps, 6), "frames": frames},
        "output": {"surfaceKernel": settings.surface},
        "fluidBlocks": [],
    }
    if settings.surface_tension > 0:
        out["fluid"]["surfaceTension"] = {"model": "akinci2013",
                                        "coefficient": settings.surface_tension}
    os.makedirs(folder, exist_ok=True)
    obstacles, sources, sinks = [], [], []
    for obj in sorted(objects, key=lambda o: o.name):
        role = obj.sphvdb.role
        if role in ("FLUID", "OBSTACLE"):
            if obj.type != "MESH":
                raise SetupError(f"object {obj.name!r}: a {role.lower()} must be a mesh, "
                                 f"not {obj.type.lower()}")
            path = os.path.join(folder, f"{bpy.path.clean_name(obj.name)}.obj")
            writeObj(obj, TO_SCENE @ obj.matrix_world, path)
            entry = {"shape": "mesh", "file": os.path.basename(path)}
            if role == "FLUID":
                out["fluidBlocks"].append(entry)
            else:
                motion = obstacleMotion(obj, scene, frames)
                if motion:
                    entry["motion"] = motion
                obstacles.append(entry)
        elif role == "INFLOW":
            pose = TO_SCENE @ obj.matrix_world
            center = pose.to_translation()
            direction = (pose.to_3x3() @ Vector((0.0, 0.0, 1.0))).normalized()
            radius = max(obj.sphvdb.inflow_radius, 0.0)
            sources.append({"shape": "disc", "center": vec(center), "direction": vec(direction),
                            "radius": round(radius, 6), "speed": obj.sphvdb.inflow_speed})
        elif role == "OUTFLOW":
            slo, shi = worldBounds(obj)
            sinks.append({"shape": "box", "min": slo, "max": shi})
    if obstacles:
        out["obstacles"] = obstacles
    if sources:
        out["sources"] = sources
    if sinks:
        out["sinks"] = sinks
    if not out["fluidBlocks"]:
        del out["fluidBlocks"]
    return out


def writeScene(context, folder):
    """Writes folder/<name>.json (and the mesh files); returns its path."""
    data = sceneDict(context, folder)
    path = os.path.join(folder, data["name"] + ".json")
    with open(path, "w") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
    return path
